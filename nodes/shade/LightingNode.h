// world → world: I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q], per face, per vertex or per pixel.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerLighting(Registry& registry);
}
