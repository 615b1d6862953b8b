// camera space → camera space: Sutherland–Hodgman against the six planes of the view frustum.
#include "nodes/clip/FrustumClip.h"

#include "nodes/Common.h"
#include "nodes/clip/ClipCommon.h"

namespace rf::nodes {

namespace {
/// The camera's view volume as six camera-space planes. An infinite far plane (perspective only)
/// is put at 2^1000, beyond any distance whose projection is finite in float64.
Frustum frustumOf(const Camera& c) {
    if (c.projection == ProjectionKind::Orthographic)
        return makeOrthographicFrustum(c.left, c.right, c.bottom, c.top, c.near, c.far);
    const double far = c.infiniteFar ? 0x1p1000 : c.far;
    if (c.d > 0) {
        // The window lies on the plane z = −d; scaled to the near plane it is the same pyramid.
        double s = c.near / c.d;
        return makeWindowFrustum(c.left * s, c.right * s, c.bottom * s, c.top * s, c.near, far);
    }
    return makeWindowFrustum(c.left, c.right, c.bottom, c.top, c.near, far);
}
} // namespace

void registerFrustumClip(Registry& registry) {
    NodeDecl d;
    d.type = "clip.frustum";
    d.brief = "camera space → camera space: Sutherland–Hodgman against the six frustum planes "
              "(near, far, left, right, bottom, top)";
    d.inputs = {inPort("mesh", "mesh@camera", "triangles in camera space"),
                inPort("camera", "camera", "gives the frustum")};
    d.outputs = {outPort("mesh", "mesh@camera", "triangles inside the frustum, face ids kept")};
    d.params = {precisionParam()};
    d.shortcut = [](const NodeContext& ctx, const std::vector<Consumer>&) {
        return clipShortcut(
            classifyFrustum(*ctx.input<Mesh>("mesh"), frustumOf(*ctx.input<Camera>("camera"))));
    };
    d.execute = [](NodeContext& ctx) {
        ClipCounters counters;
        Mesh out =
            clipMeshFrustum(*ctx.input<Mesh>("mesh"), frustumOf(*ctx.input<Camera>("camera")),
                            ctx.precision(), counters);
        countClip(ctx, counters);
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
