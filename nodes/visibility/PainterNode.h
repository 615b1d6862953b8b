// screen → framebuffer: the painter's algorithm, depth sort far to near with no depth test.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerPainter(Registry& registry);
}
