// camera → clip: the normalizing perspective or orthographic matrix (before the divide).
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerProjectionTransform(Registry& registry);
}
