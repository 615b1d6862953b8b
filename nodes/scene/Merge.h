// world → world: several meshes concatenated into one batch (face ids kept unique).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerMerge(Registry& registry);
}
