// The built-in stages, registered exactly as a third-party plugin registers its nodes.
#include "nodes/Nodes.h"

namespace {
void registerBuiltins(rf::Registry& registry) {
    using namespace rf::nodes;
    registerMeshSource(registry);
    registerModelTransform(registry);
    registerWorldTransform(registry);
    registerMerge(registry);
    registerNormals(registry);
    registerCamera(registry);
    registerLights(registry);
    registerLighting(registry);
    registerViewTransform(registry);
    registerProjectionTransform(registry);
    registerViewportTransform(registry);
    registerViewportLines(registry);
    registerZBuffer(registry);
    registerPainter(registry);
    registerRaycast(registry);
    registerBsp(registry);
    registerDeferredShading(registry);
    registerTexture(registry);
    registerHomogeneousClip(registry);
    registerFrustumClip(registry);
    registerGuardBandClip(registry);
    registerNoClip(registry);
    registerLinesSource(registry);
    registerPointsSource(registry);
    registerPointClip(registry);
    registerLineClip(registry);
    registerLineClip2D(registry);
    registerLinesRaster(registry);
    registerResolve(registry);
    registerImageSink(registry);
}
} // namespace

RASTERFLOW_PLUGIN("builtin", registerBuiltins)
