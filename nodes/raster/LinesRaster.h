// screen → framebuffer: segments drawn one pixel per major-axis step, DDA or Bresenham.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerLinesRaster(Registry& registry);
}
