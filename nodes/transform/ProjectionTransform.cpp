// camera → clip: the normalizing perspective or orthographic matrix (before the divide).
#include "nodes/transform/ProjectionTransform.h"

#include "core/geometry/Transform.h"
#include "nodes/Common.h"

namespace rf::nodes {

void registerProjectionTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.projection";
    d.brief = "camera → clip: p_clip = clipFromCamera · p_camera; the view volume becomes "
              "−w ≤ x, y, z ≤ w";
    d.inputs = {inPort("mesh", "mesh@camera", "the scene in camera coordinates"),
                inPort("camera", "camera", "the camera (its projection)")};
    d.outputs = {outPort("mesh", "mesh@clip", "homogeneous clip coordinates, w kept")};
    d.params = {precisionParam()};
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto camera = ctx.input<Camera>("camera");
        auto out = std::make_shared<Mesh>(*mesh); // shares every array but the positions
        out->space = Space::Clip;
        out->positions = transformPoints(mesh->positions, camera->clipFromCamera, ctx.precision(),
                                         ctx.threads());
        out->outwardMark = {};
        ctx.count("vertices", double(out->vertexCount()));
        ctx.setOutput("mesh", out);
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
