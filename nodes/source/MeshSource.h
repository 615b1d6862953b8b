// → mesh@object: a mesh file (OBJ, OFF, PLY, STL) or a procedural shape, with a material.
#pragma once

#include "core/engine/Registry.h"

namespace rf::nodes {
void registerMeshSource(Registry& registry);
}
