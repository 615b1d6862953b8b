// camera space → camera space: Sutherland–Hodgman against the six planes of the view frustum.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerFrustumClip(Registry& registry);
}
