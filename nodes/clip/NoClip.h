// clip space → clip space: no analytic clipping; the rasterizer scissors to the screen.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerNoClip(Registry& registry);
}
