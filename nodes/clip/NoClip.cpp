// clip space → clip space: no analytic clipping; the rasterizer scissors to the screen.
#include "nodes/clip/NoClip.h"

#include "nodes/clip/ClipCommon.h"

namespace rf::nodes {

void registerNoClip(Registry& registry) {
    NodeDecl d;
    d.type = "clip.none";
    d.brief = "clip space → clip space: pass-through; triangles are scissored to the screen "
              "while rasterizing (valid only when no vertex is behind the eye, w > 0)";
    d.inputs = {inPort("mesh", "mesh@clip", "projected triangles")};
    d.outputs = {outPort("mesh", "mesh@clip", "the same triangles")};
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        size_t behind = 0;
        for (auto& p : mesh->positions)
            behind += !(p.w > 0);
        if (behind)
            throw InputError(std::to_string(behind) + " of " + std::to_string(mesh->vertexCount()) +
                             " vertices are behind the eye (w <= 0): scissoring cannot draw "
                             "them; use clip.homogeneous, clip.frustum or clip.guardband");
        ClipCounters counters;
        counters.primitivesIn = counters.triviallyAccepted = counters.primitivesOut =
            mesh->triangleCount();
        countClip(ctx, counters);
        ctx.setOutput("mesh", mesh);
    };
    d.exact = ExactCounterpart{"clip.homogeneous"};
    registry.add(std::move(d));
}

} // namespace rf::nodes
