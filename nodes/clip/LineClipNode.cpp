// clip space → clip space: segments against −w ≤ x,y,z ≤ w (Cohen–Sutherland 3-D / Liang–Barsky).
#include "nodes/clip/LineClipNode.h"

#include "nodes/Common.h"
#include "nodes/clip/ClipCommon.h"

namespace rf::nodes {

void registerLineClip(Registry& registry) {
    NodeDecl d;
    d.type = "clip.lines";
    d.brief = "clip space → clip space: segments against the six planes −w ≤ x,y,z ≤ w with six "
              "outcodes (Cohen–Sutherland 3-D) or parametrically (Liang–Barsky)";
    d.inputs = {inPort("lines", "lines@clip", "projected segments")};
    d.outputs = {outPort("lines", "lines@clip", "the visible parts")};
    d.params = {ParamDecl::choiceOf("algorithm", LineClipMethod::CohenSutherland, "line clipper"),
                precisionParam()};
    d.execute = [](NodeContext& ctx) {
        ClipCounters counters;
        const auto method = ctx.choice<LineClipMethod>("algorithm");
        Lines out =
            clipLinesHomogeneous(*ctx.input<Lines>("lines"), method, ctx.precision(), counters);
        countClip(ctx, counters);
        ctx.setOutput("lines", std::make_shared<Lines>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
