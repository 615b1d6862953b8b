// screen → screen: segments against the window l ≤ x ≤ r, b ≤ y ≤ t (Cohen–Sutherland 2-D /
// Liang–Barsky).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerLineClip2D(Registry& registry);
}
