// screen → screen: segments against the window l ≤ x ≤ r, b ≤ y ≤ t (Cohen–Sutherland 2-D /
// Liang–Barsky).
#include "nodes/clip/LineClip2DNode.h"

#include "nodes/Common.h"
#include "nodes/clip/ClipCommon.h"

#include <cmath>

namespace rf::nodes {

namespace {
std::string checkWindow(const Json& v) {
    if (!v.is_array() || v.size() != 4)
        return "expected [l, r, b, t]";
    for (auto& c : v)
        if (!c.is_number() || !std::isfinite(c.get<double>()))
            return "expected [l, r, b, t] of finite numbers";
    if (!(v[0].get<double>() < v[1].get<double>()) || !(v[2].get<double>() < v[3].get<double>()))
        return "expected [l, r, b, t] with l < r and b < t";
    return "";
}
} // namespace

void registerLineClip2D(Registry& registry) {
    NodeDecl d;
    d.type = "clip.lines2d";
    d.brief = "screen → screen: segments against the window l ≤ x ≤ r, b ≤ y ≤ t; outcodes in "
              "the lecture's bit order (top, bottom, right, left)";
    d.inputs = {inPort("lines", "lines@screen", "segments in pixels")};
    d.outputs = {outPort("lines", "lines@screen", "the parts inside the window")};
    d.params = {ParamDecl::json("window", Json::array({0, 640, 0, 480}), "[l, r, b, t]",
                                "the clip window (y grows downwards on screen: \"t\" is the "
                                "larger y, the bottom row of the window)",
                                checkWindow),
                ParamDecl::choiceOf("algorithm", LineClipMethod::CohenSutherland, "line clipper"),
                precisionParam()};
    d.execute = [](NodeContext& ctx) {
        const Json& w = ctx.json("window");
        ClipWindow2D window{w[0].get<double>(), w[1].get<double>(), w[2].get<double>(),
                            w[3].get<double>()};
        const auto method = ctx.choice<LineClipMethod>("algorithm");
        ClipCounters counters;
        Lines out =
            clipLines2D(*ctx.input<Lines>("lines"), window, method, ctx.precision(), counters);
        countClip(ctx, counters);
        ctx.setOutput("lines", std::make_shared<Lines>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
