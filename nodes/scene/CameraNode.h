// → camera: eye/target/up basis u, v, n; perspective (fovy or d) or orthographic; viewport.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerCamera(Registry& registry);
}
