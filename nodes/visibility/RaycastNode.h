// screen → framebuffer: one ray per pixel centre in double against the triangles (image precision).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerRaycast(Registry& registry);
}
