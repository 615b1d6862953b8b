// camera → clip: the normalizing perspective or orthographic matrix (before the divide), z exact
// at the near and far planes.
#include "nodes/transform/ProjectionTransform.h"

#include "core/geometry/CameraMath.h"
#include "nodes/Common.h"

namespace rf::nodes {

void registerProjectionTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.projection";
    d.brief = "camera → clip: p_clip = clipFromCamera · p_camera, z computed so the near and far "
              "planes land exactly on z = −w and z = w; the view volume becomes −w ≤ x, y, z ≤ w "
              "(0 ≤ z ≤ w, near at z = w, with the camera's reversed depth)";
    d.inputs = {inPort("mesh", "mesh@camera", "the scene in camera coordinates"),
                inPort("camera", "camera", "the camera (its projection)")};
    d.outputs = {outPort("mesh", "mesh@clip", "homogeneous clip coordinates, w kept")};
    d.params = {precisionParam()};
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto camera = ctx.input<Camera>("camera");
        auto out = std::make_shared<Mesh>(*mesh); // shares every array but the positions
        out->space = Space::Clip;
        out->positions = projectToClip(mesh->positions, *camera, ctx.precision(), ctx.threads());
        out->depthRange = camera->depth;
        out->outwardMark = {};
        ctx.count("vertices", double(out->vertexCount()));
        ctx.setOutput("mesh", out);
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
