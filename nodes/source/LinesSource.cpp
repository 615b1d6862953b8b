// → lines@S: explicit segments with labels and colours, or the line elements of a file, in the
// space a param names.
#include "nodes/source/LinesSource.h"

#include "core/geometry/MeshIO.h"
#include "nodes/Common.h"

#include <cmath>

namespace rf::nodes {

namespace {

bool isPoint(const Json& v) {
    if (!v.is_array() || v.size() < 2 || v.size() > 4)
        return false;
    for (auto& c : v)
        if (!c.is_number() || !std::isfinite(c.get<double>()))
            return false;
    return true;
}

std::string checkSegments(const Json& v) {
    const char* shape = "expected an array of {\"from\": [x, y(, z(, w))], \"to\": [...], "
                        "\"label\": text, \"color\": [r, g, b]}";
    if (!v.is_array() || v.size() > 10000000)
        return shape;
    for (size_t i = 0; i < v.size(); ++i) {
        const Json& s = v[i];
        std::string which = "segment " + std::to_string(i + 1) + ": ";
        if (!s.is_object())
            return which + shape;
        for (auto& [key, value] : s.items())
            if (key != "from" && key != "to" && key != "label" && key != "color")
                return which + "unknown key \"" + key + "\" (expected from, to, label, color)";
        if (!s.contains("from") || !isPoint(s["from"]) || !s.contains("to") || !isPoint(s["to"]))
            return which + "\"from\" and \"to\" must be [x, y], [x, y, z] or [x, y, z, w] of "
                           "finite numbers";
        if (s.contains("label") && !s["label"].is_string())
            return which + "\"label\" must be a string";
        if (s.contains("color") && !checkVec3In(s["color"], 0, 1).empty())
            return which + "\"color\" must be [r, g, b] in [0, 1]";
    }
    return "";
}

Vec4 toPoint(const Json& v) {
    return {v[0].get<double>(), v[1].get<double>(), v.size() > 2 ? v[2].get<double>() : 0.0,
            v.size() > 3 ? v[3].get<double>() : 1.0};
}

} // namespace

void registerLinesSource(Registry& registry) {
    NodeDecl d;
    d.type = "source.lines";
    d.brief = "→ lines@S: explicit segments (z defaults to 0, w to 1) or the line elements of an "
              "OBJ/PLY file, in the space `space` names";
    PortDecl out = outPort("lines", "lines@any", "the segments");
    out.spaceParam = "space";
    d.outputs = {out};
    d.params = {
        ParamDecl::choice("space", "screen", {"object", "world", "camera", "clip", "ndc", "screen"},
                          "the space the coordinates are written in"),
        ParamDecl::string("file", "",
                          "a file whose line elements are the segments, relative to the graph "
                          "file: OBJ 'l' polylines (consecutive vertices make segments), PLY "
                          "'edge' elements; read exactly. Empty: the `segments` param"),
        ParamDecl::json("segments", Json::array(), "[{from, to, label, color}, ...]",
                        "the segments", checkSegments)
            .readIf("file is empty",
                    [](const Json& p) {
                        return p["file"].get<std::string>().empty()
                                   ? ""
                                   : "only read when file is empty (the file's segments are used)";
                    }),
        ParamDecl::json("color", Json::array({1.0, 1.0, 1.0}), "[r, g, b]",
                        "colour of segments that give none (every segment of a file)",
                        [](const Json& v) { return checkVec3In(v, 0, 1); }),
    };
    d.execute = [](NodeContext& ctx) {
        auto lines = std::make_shared<Lines>();
        lines->space = *parseSpace(ctx.string("space"));
        Vec3 color = toVec3(ctx.json("color"));
        if (const std::string file = ctx.string("file"); !file.empty()) {
            const Space space = lines->space;
            *lines = readLinesFile(ctx.resolvePath(file).string());
            lines->space = space;
            lines->colors.assign(lines->segmentCount(), color);
            ctx.count("segments", double(lines->segmentCount()));
            ctx.setOutput("lines", lines);
            return;
        }
        uint32_t id = 0;
        for (auto& s : ctx.json("segments")) {
            lines->points.push_back(toPoint(s["from"]));
            lines->points.push_back(toPoint(s["to"]));
            lines->colors.push_back(s.contains("color") ? toVec3(s["color"]) : color);
            lines->labels.push_back(s.contains("label") ? s["label"].get<std::string>() : "");
            lines->ids.push_back(id++);
        }
        ctx.count("segments", double(lines->segmentCount()));
        ctx.setOutput("lines", lines);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
