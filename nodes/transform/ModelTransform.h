// object → world: translate · rotate · scale, optionally once per instance.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerModelTransform(Registry& registry);
void registerWorldTransform(Registry& registry);
}
