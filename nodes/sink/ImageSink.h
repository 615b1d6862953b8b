// framebuffer or image → PNG file: colour, depth, primitive id or overflow plane.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerImageSink(Registry& registry);
}
