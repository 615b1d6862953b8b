// clip space → clip space: Sutherland–Hodgman against the six planes −w ≤ x,y,z ≤ w.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerHomogeneousClip(Registry& registry);
}
