// framebuffer + screen → framebuffer: shading after visibility, from the G-buffer.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerDeferredShading(Registry& registry);
}
