// clip → screen: perspective divide, then window-to-viewport (translate · scale · translate).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerViewportTransform(Registry& registry);
void registerViewportLines(Registry& registry);
} // namespace rf::nodes
