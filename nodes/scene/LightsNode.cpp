// → lights: ambient Ia and point / directional lights with RGB intensity.
#include "nodes/scene/LightsNode.h"

#include "nodes/Common.h"

namespace rf::nodes {

namespace {

std::string checkLights(const Json& v) {
    const char* shape =
        "expected an array of {\"type\": \"point\"|\"directional\", \"position\" or "
        "\"direction\": [x, y, z], \"intensity\": [r, g, b]}";
    if (!v.is_array() || v.size() > 1024)
        return shape;
    for (size_t i = 0; i < v.size(); ++i) {
        const Json& light = v[i];
        std::string which = "light " + std::to_string(i + 1) + ": ";
        if (!light.is_object() || !light.contains("type") ||
            (light["type"] != "point" && light["type"] != "directional"))
            return which + "\"type\" must be \"point\" or \"directional\"";
        bool point = light["type"] == "point";
        const char* where = point ? "position" : "direction";
        for (auto& [key, value] : light.items()) {
            if (key != "type" && key != "intensity" && key != where)
                return which + "unknown key \"" + key + "\" for a " +
                       light["type"].get<std::string>() + " light";
        }
        if (!light.contains(where) || !checkVec3In(light[where], -1e300, 1e300).empty())
            return which + "\"" + where + "\" must be [x, y, z]";
        if (!point && toVec3(light[where]) == Vec3(0.0))
            return which + "\"direction\" must not be zero";
        if (light.contains("intensity") && !checkVec3In(light["intensity"], 0, 1e6).empty())
            return which + "\"intensity\" must be [r, g, b] with each >= 0";
    }
    return "";
}

} // namespace

void registerLights(Registry& registry) {
    NodeDecl d;
    d.type = "scene.lights";
    d.brief = "→ lights: ambient Ia plus point and directional lights, RGB intensities";
    d.outputs = {outPort("lights", "lights", "the light set")};
    d.params = {
        ParamDecl::json("ambient", Json::array({0.2, 0.2, 0.2}), "[r, g, b]",
                        "ambient intensity Ia",
                        [](const Json& v) { return checkVec3In(v, 0, 1e6); }),
        ParamDecl::json("lights",
                        Json::array({{{"type", "point"},
                                      {"position", {4.0, 6.0, 8.0}},
                                      {"intensity", {1.0, 1.0, 1.0}}}}),
                        "[{type, position|direction, intensity}, ...]",
                        "point lights at a world position, directional lights shining along a "
                        "direction; intensity defaults to [1, 1, 1]",
                        checkLights),
    };
    d.execute = [](NodeContext& ctx) {
        auto set = std::make_shared<LightSet>();
        set->ambient = toVec3(ctx.json("ambient"));
        for (auto& light : ctx.json("lights")) {
            Light l;
            l.type = light["type"] == "point" ? LightType::Point : LightType::Directional;
            if (l.type == LightType::Point)
                l.position = toVec3(light["position"]);
            else
                l.direction = glm::normalize(toVec3(light["direction"]));
            l.intensity = light.contains("intensity") ? toVec3(light["intensity"]) : Vec3(1.0);
            set->lights.push_back(l);
        }
        ctx.count("lights", double(set->lights.size()));
        ctx.setOutput("lights", set);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
