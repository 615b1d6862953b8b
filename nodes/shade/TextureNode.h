// framebuffer + screen → framebuffer: texture mapping after visibility, from the G-buffer.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerTexture(Registry& registry);
}
