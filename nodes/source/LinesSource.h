// → lines@S: explicit segments with labels and colours, in the space a param names.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerLinesSource(Registry& registry);
}
