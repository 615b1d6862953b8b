// world → camera: the look-at change of basis to u, v, n with the eye at the origin.
#include "nodes/transform/ViewTransform.h"

#include "core/geometry/Transform.h"
#include "nodes/Common.h"

#include <set>

namespace rf::nodes {

namespace {

/// Whether anything after the view may read the mesh's normals. The projection, the clippers
/// of triangles and the viewport carry them on (so what follows them counts); the z-buffer,
/// the painter and the ray caster draw from positions, colours and the world-space shading
/// normals only. Any other node, a probe, or a graph too branched to follow reads them.
bool normalsRead(const std::vector<Consumer>& consumers) {
    static const std::set<std::string> carriers = {"transform.projection", "clip.homogeneous",
                                                   "clip.guardband",       "clip.none",
                                                   "clip.frustum",         "transform.viewport"};
    static const std::set<std::string> ignorers = {"visibility.zbuffer", "visibility.painter",
                                                   "visibility.raycast"};
    for (const Consumer& c : consumers) {
        if (ignorers.count(c.type))
            continue;
        if (!carriers.count(c.type) || !c.downstreamKnown || normalsRead(c.downstream))
            return true;
    }
    return false;
}

void viewMesh(NodeContext& ctx, const Mesh& mesh) {
    auto camera = ctx.input<Camera>("camera");
    Mesh out =
        transformMesh(mesh, camera->cameraFromWorld, Space::Camera, ctx.precision(), ctx.threads());
    ctx.count("vertices", double(out.vertexCount()));
    ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
}

} // namespace

void registerViewTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.view";
    d.brief = "world → camera: p_camera = [u v n]ᵀ · (p − eye); the camera looks down −z";
    d.inputs = {inPort("mesh", "mesh@world", "the scene"),
                inPort("camera", "camera", "the camera")};
    d.outputs = {outPort("mesh", "mesh@camera", "the scene in camera coordinates")};
    d.params = {precisionParam()};
    d.execute = [](NodeContext& ctx) { viewMesh(ctx, *ctx.input<Mesh>("mesh")); };
    // Planner rule: camera-space normals that nothing after the view reads are not made.
    d.shortcut = [](const NodeContext& ctx,
                    const std::vector<Consumer>& consumers) -> std::optional<Shortcut> {
        const Mesh& in = *ctx.input<Mesh>("mesh");
        if ((in.normals.empty() && in.faceNormals.empty()) || normalsRead(consumers))
            return std::nullopt;
        return Shortcut{"normals not transformed: nothing after the view reads them",
                        [](NodeContext& run) {
                            Mesh stripped = *run.input<Mesh>("mesh"); // arrays shared
                            stripped.normals.clear();
                            stripped.faceNormals.clear();
                            viewMesh(run, stripped);
                        }};
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
