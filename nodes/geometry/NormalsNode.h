// mesh@S → mesh@S: face normals (p2 − p1) × (p3 − p1), vertex normals, outward orientation.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerNormals(Registry& registry);
}
