// world → camera: the look-at change of basis to u, v, n with the eye at the origin.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerViewTransform(Registry& registry);
}
