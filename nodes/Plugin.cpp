// The built-in stages, registered exactly as a third-party plugin registers its nodes.
#include "nodes/Nodes.h"

namespace {
void registerBuiltins(rf::Registry& registry) {
    using namespace rf::nodes;
    registerMeshSource(registry);
    registerModelTransform(registry);
    registerMerge(registry);
    registerNormals(registry);
    registerCamera(registry);
    registerLights(registry);
    registerLighting(registry);
    registerViewTransform(registry);
    registerProjectionTransform(registry);
    registerViewportTransform(registry);
    registerZBuffer(registry);
    registerImageSink(registry);
}
} // namespace

RASTERFLOW_PLUGIN("builtin", registerBuiltins)
