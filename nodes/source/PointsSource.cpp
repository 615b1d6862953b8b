// → points@S: explicit points with colours, or the points of a file, in the space a param
// names.
#include "nodes/source/PointsSource.h"

#include "core/geometry/MeshIO.h"
#include "nodes/Common.h"

#include <cmath>

namespace rf::nodes {

namespace {
std::string checkPoints(const Json& v) {
    const char* shape = "expected an array of {\"at\": [x, y(, z(, w))], \"color\": [r, g, b]}";
    if (!v.is_array() || v.size() > 10000000)
        return shape;
    for (size_t i = 0; i < v.size(); ++i) {
        const Json& p = v[i];
        std::string which = "point " + std::to_string(i + 1) + ": ";
        if (!p.is_object() || !p.contains("at") || !p["at"].is_array() || p["at"].size() < 2 ||
            p["at"].size() > 4)
            return which + shape;
        for (auto& c : p["at"])
            if (!c.is_number() || !std::isfinite(c.get<double>()))
                return which + "\"at\" must hold finite numbers";
        for (auto& [key, value] : p.items())
            if (key != "at" && key != "color" && key != "label")
                return which + "unknown key \"" + key + "\" (expected at, color, label)";
        if (p.contains("color") && !checkVec3In(p["color"], 0, 1).empty())
            return which + "\"color\" must be [r, g, b] in [0, 1]";
    }
    return "";
}
} // namespace

void registerPointsSource(Registry& registry) {
    NodeDecl d;
    d.type = "source.points";
    d.brief = "→ points@S: explicit points (z defaults to 0, w to 1) or the points of a mesh "
              "file, in the space `space` names";
    PortDecl out = outPort("points", "points@any", "the points");
    out.spaceParam = "space";
    d.outputs = {out};
    d.params = {
        ParamDecl::choice("space", "screen", {"object", "world", "camera", "clip", "ndc", "screen"},
                          "the space the coordinates are written in"),
        ParamDecl::string("file", "",
                          "a file whose points are read, relative to the graph file: the "
                          "vertices OBJ 'p' elements name, or every vertex of a file without "
                          "them (a PLY point cloud, OBJ 'v' lines, OFF, STL), with their "
                          "colours; read exactly. Empty: the `points` param"),
        ParamDecl::json("points", Json::array(), "[{at, color, label}, ...]", "the points",
                        checkPoints)
            .readIf("file is empty",
                    [](const Json& p) {
                        return p["file"].get<std::string>().empty()
                                   ? ""
                                   : "only read when file is empty (the file's points are used)";
                    }),
        ParamDecl::json("color", Json::array({1.0, 1.0, 1.0}), "[r, g, b]",
                        "colour of points that give none (a file's, when it has no vertex "
                        "colours)",
                        [](const Json& v) { return checkVec3In(v, 0, 1); }),
    };
    d.execute = [](NodeContext& ctx) {
        auto points = std::make_shared<Points>();
        points->space = *parseSpace(ctx.string("space"));
        Vec3 color = toVec3(ctx.json("color"));
        if (const std::string file = ctx.string("file"); !file.empty()) {
            const Space space = points->space;
            *points = readPointsFile(ctx.resolvePath(file).string());
            points->space = space;
            if (points->colors.empty())
                points->colors.assign(points->positions.size(), color);
            ctx.count("points", double(points->positions.size()));
            ctx.setOutput("points", points);
            return;
        }
        uint32_t id = 0;
        for (auto& p : ctx.json("points")) {
            const Json& at = p["at"];
            points->positions.push_back({at[0].get<double>(), at[1].get<double>(),
                                         at.size() > 2 ? at[2].get<double>() : 0.0,
                                         at.size() > 3 ? at[3].get<double>() : 1.0});
            points->colors.push_back(p.contains("color") ? toVec3(p["color"]) : color);
            points->ids.push_back(id++);
        }
        ctx.count("points", double(points->positions.size()));
        ctx.setOutput("points", points);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
