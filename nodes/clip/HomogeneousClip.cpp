// clip space → clip space: Sutherland–Hodgman against the six planes −w ≤ x,y,z ≤ w.
#include "nodes/clip/HomogeneousClip.h"

#include "nodes/Common.h"
#include "nodes/clip/ClipCommon.h"

namespace rf::nodes {

void registerHomogeneousClip(Registry& registry) {
    NodeDecl d;
    d.type = "clip.homogeneous";
    d.brief = "clip space → clip space: Sutherland–Hodgman against the six planes −w ≤ x,y,z ≤ w "
              "(0 ≤ z ≤ w with the camera's reversed depth, and w ≥ ε), before the divide; every "
              "attribute interpolated";
    d.inputs = {inPort("mesh", "mesh@clip", "projected triangles")};
    d.outputs = {outPort("mesh", "mesh@clip", "triangles inside the view volume, face ids kept")};
    d.params = {precisionParam()};
    d.shortcut = [](const NodeContext& ctx, const std::vector<Consumer>&) {
        return clipShortcut(classifyClipSpace(*ctx.input<Mesh>("mesh")));
    };
    d.execute = [](NodeContext& ctx) {
        ClipCounters counters;
        Mesh out = clipMeshHomogeneous(*ctx.input<Mesh>("mesh"), ClipMethod::SutherlandHodgman, 1.0,
                                       ctx.precision(), counters);
        countClip(ctx, counters);
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
