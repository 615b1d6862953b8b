// clip space → clip space: near, far and a guard band |x|, |y| ≤ g·w; the rest is scissored.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerGuardBandClip(Registry& registry);
}
