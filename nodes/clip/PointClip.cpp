// points@S → points@S: keep the points with l ≤ x ≤ r, b ≤ y ≤ t, or inside the 3-D volume.
#include "nodes/clip/PointClip.h"

#include "core/clip/Outcode.h"
#include "nodes/Common.h"

#include <cmath>

namespace rf::nodes {

namespace {
std::string checkBounds(const Json& v) {
    if (!v.is_array() || (v.size() != 4 && v.size() != 6))
        return "expected [l, r, b, t] (window) or [l, r, b, t, n, f] (box)";
    for (auto& c : v)
        if (!c.is_number() || !std::isfinite(c.get<double>()))
            return "expected finite numbers";
    return "";
}
} // namespace

void registerPointClip(Registry& registry) {
    NodeDecl d;
    d.type = "clip.points";
    d.brief = "points@S → points@S: keep the points with l ≤ x ≤ r, b ≤ y ≤ t (window), inside "
              "a box, or inside −w ≤ x,y,z ≤ w (clip volume)";
    d.inputs = {inPort("points", "points@any", "the points")};
    d.outputs = {outPort("points", "points@any", "the points inside", "points")};
    d.params = {
        ParamDecl::choice("region", "window", {"window", "box", "volume"},
                          "window: x, y against [l, r, b, t]; box: x, y, z against "
                          "[l, r, b, t, n, f]; volume: the homogeneous clip volume"),
        ParamDecl::json("bounds", Json::array({0, 640, 0, 480}), "[l, r, b, t(, n, f)]",
                        "the window or box", checkBounds)
            .readWhen("region", {"window", "box"}),
        ParamDecl::json("color", nullptr, "null | [r, g, b]",
                        "colour given to the points kept (null keeps theirs)",
                        [](const Json& v) { return v.is_null() ? "" : checkVec3In(v, 0, 1); }),
    };
    d.checkParams = [](const Json& p) {
        std::vector<std::string> problems;
        size_t n = p["bounds"].size();
        if (p["region"] == "window" && n != 4)
            problems.push_back("param \"bounds\": a window is [l, r, b, t]");
        if (p["region"] == "box" && n != 6)
            problems.push_back("param \"bounds\": a box is [l, r, b, t, n, f]");
        return problems;
    };
    d.execute = [](NodeContext& ctx) {
        auto in = ctx.input<Points>("points");
        const std::string region = ctx.string("region");
        if (region == "volume" && in->space != Space::Clip)
            throw InputError("region \"volume\" needs points@clip, got points@" +
                             std::string(spaceName(in->space)));
        const Json& b = ctx.json("bounds");
        auto at = [&](size_t i) { return b[i].get<double>(); };
        auto out = std::make_shared<Points>();
        out->space = in->space;
        for (size_t i = 0; i < in->positions.size(); ++i) {
            const Vec4& p = in->positions[i];
            if (!isFinite(p))
                throw InputError("point " + std::to_string(i + 1) + " is not finite");
            bool inside =
                region == "window" ? insideWindow(Vec2(p), ClipWindow2D{at(0), at(1), at(2), at(3)})
                : region == "box"
                    ? insideBox(Vec3(p), ClipBox3D{at(0), at(1), at(2), at(3), at(4), at(5)})
                    : insideClipVolume(p);
            if (!inside)
                continue;
            out->positions.push_back(p);
            if (!ctx.json("color").is_null())
                out->colors.push_back(toVec3(ctx.json("color")));
            else if (!in->colors.empty())
                out->colors.push_back(in->colors[i]);
            out->ids.push_back(in->ids.empty() ? uint32_t(i) : in->ids[i]);
        }
        ctx.count("primitives_in", double(in->positions.size()));
        ctx.count("primitives_out", double(out->positions.size()));
        ctx.setOutput("points", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
