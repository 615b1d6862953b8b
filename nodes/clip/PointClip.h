// points@S → points@S: keep the points with l ≤ x ≤ r, b ≤ y ≤ t, or inside the 3-D volume.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerPointClip(Registry& registry);
}
