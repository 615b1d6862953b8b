// → lights: ambient Ia and point / directional lights with RGB intensity.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerLights(Registry& registry);
}
