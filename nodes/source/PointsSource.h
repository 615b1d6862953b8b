// → points@S: explicit points with colours, in the space a param names.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerPointsSource(Registry& registry);
}
