// clip space → clip space: near, far and a guard band |x|, |y| ≤ g·w; the rest is scissored.
#include "nodes/clip/GuardBandClip.h"

#include "nodes/Common.h"
#include "nodes/clip/ClipCommon.h"

namespace rf::nodes {

void registerGuardBandClip(Registry& registry) {
    NodeDecl d;
    d.type = "clip.guardband";
    d.brief = "clip space → clip space: cut only at near, far and |x|, |y| ≤ g·w; the rasterizer "
              "scissors what lies between the screen and the band";
    d.inputs = {inPort("mesh", "mesh@clip", "projected triangles")};
    d.outputs = {outPort("mesh", "mesh@clip", "triangles inside the guard band, face ids kept")};
    d.params = {ParamDecl::number("guard_band", 4.0,
                                  "band half-width in units of the screen "
                                  "half-width (g)")
                    .atLeast(1)
                    .atMost(1e6),
                precisionParam()};
    d.shortcut = [](const NodeContext& ctx, const std::vector<Consumer>&) {
        return clipShortcut(classifyClipSpace(*ctx.input<Mesh>("mesh")));
    };
    d.execute = [](NodeContext& ctx) {
        ClipCounters counters;
        Mesh out = clipMeshHomogeneous(*ctx.input<Mesh>("mesh"), ClipMethod::GuardBand,
                                       ctx.number("guard_band"), ctx.precision(), counters);
        countClip(ctx, counters);
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart("clip.homogeneous");
    registry.add(std::move(d));
}

} // namespace rf::nodes
