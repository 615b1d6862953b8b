// world → camera: the look-at change of basis to u, v, n with the eye at the origin.
#include "nodes/transform/ViewTransform.h"

#include "core/geometry/Transform.h"
#include "nodes/Common.h"

namespace rf::nodes {

void registerViewTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.view";
    d.brief = "world → camera: p_camera = [u v n]ᵀ · (p − eye); the camera looks down −z";
    d.inputs = {inPort("mesh", "mesh@world", "the scene"),
                inPort("camera", "camera", "the camera")};
    d.outputs = {outPort("mesh", "mesh@camera", "the scene in camera coordinates")};
    d.params = {precisionParam()};
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto camera = ctx.input<Camera>("camera");
        Mesh out = transformMesh(*mesh, camera->cameraFromWorld, Space::Camera, ctx.precision(),
                                 ctx.threads());
        ctx.count("vertices", double(out.vertexCount()));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
