// object → world: translate · rotate · scale, optionally once per instance.
#include "nodes/transform/ModelTransform.h"

#include "core/geometry/Transform.h"
#include "nodes/Common.h"

namespace rf::nodes {

namespace {

std::string checkVec3(const Json& v) {
    return checkVec3In(v, -1e300, 1e300).empty() ? "" : "expected [x, y, z] of finite numbers";
}

/// An instance is {"translate": [..], "rotate_deg": [..], "scale": [..]}, each optional.
std::string checkInstances(const Json& v) {
    if (!v.is_array())
        return "expected an array of {translate, rotate_deg, scale} objects";
    if (v.size() > 100000)
        return "expected at most 100000 instances";
    for (auto& instance : v) {
        if (!instance.is_object())
            return "expected an array of {translate, rotate_deg, scale} objects";
        for (auto& [key, value] : instance.items()) {
            if (key != "translate" && key != "rotate_deg" && key != "scale")
                return "unknown instance key \"" + key +
                       "\" (expected translate, rotate_deg, scale)";
            if (!checkVec3(value).empty())
                return "instance \"" + key + "\": expected [x, y, z] of finite numbers";
        }
    }
    return "";
}

Vec3 member(const Json& instance, const char* key, Vec3 fallback) {
    return instance.contains(key) ? toVec3(instance[key]) : fallback;
}

} // namespace

void registerModelTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.model";
    d.brief = "object → world: M = T · Rz · Ry · Rx · S (scale, then rotate x, y, z, then "
              "translate); normals by the inverse transpose";
    d.inputs = {inPort("mesh", "mesh@object", "the mesh in its own coordinates")};
    d.outputs = {outPort("mesh", "mesh@world", "the placed mesh (all instances)")};
    d.params = {
        ParamDecl::vec3("translate", Vec3(0.0), "translation"),
        ParamDecl::vec3("rotate_deg", Vec3(0.0), "rotation about x, then y, then z, in degrees"),
        ParamDecl::vec3("scale", Vec3(1.0), "scale per axis (non-uniform allowed, not 0)"),
        ParamDecl::json("instances", Json::array(), "[{translate, rotate_deg, scale}, ...]",
                        "copies of the mesh, each placed by its own T·R·S and then by this "
                        "node's; empty = one copy",
                        checkInstances),
        precisionParam(),
    };
    d.checkParams = [](const Json& p) {
        std::vector<std::string> problems;
        for (auto& c : p["scale"])
            if (c.get<double>() == 0)
                problems.push_back(
                    "param \"scale\": components must not be 0 (the mesh would be flat)");
        return problems;
    };
    d.execute = [](NodeContext& ctx) {
        auto in = ctx.input<Mesh>("mesh");
        Mat4 worldFromGroup =
            modelMatrix(ctx.vec3("translate"), ctx.vec3("rotate_deg"), ctx.vec3("scale"));
        std::vector<Mat4> worldFromObject;
        for (auto& instance : ctx.json("instances"))
            worldFromObject.push_back(worldFromGroup *
                                      modelMatrix(member(instance, "translate", Vec3(0.0)),
                                                  member(instance, "rotate_deg", Vec3(0.0)),
                                                  member(instance, "scale", Vec3(1.0))));
        if (worldFromObject.empty())
            worldFromObject.push_back(worldFromGroup);
        Mesh out = instanceMesh(*in, worldFromObject, Space::World, ctx.precision(), ctx.threads());
        ctx.count("instances", double(worldFromObject.size()));
        ctx.count("vertices", double(out.vertexCount()));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
