// clip space → clip space: segments against −w ≤ x,y,z ≤ w (Cohen–Sutherland 3-D / Liang–Barsky).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerLineClip(Registry& registry);
}
