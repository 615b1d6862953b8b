// screen → framebuffer: a BSP tree in screen space with splitting, painted back to front (object
// precision).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerBsp(Registry& registry);
}
