// screen → framebuffer: Catmull's z-buffer with a choice of depth format and compare.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerZBuffer(Registry& registry);
}
