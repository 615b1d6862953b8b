// framebuffer of samples → framebuffer: supersampling's resolve.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerResolve(Registry& registry);
}
