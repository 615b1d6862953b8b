// object → world: translate · rotate · scale about a pivot, optionally once per instance,
// after centring and fitting the model; world → world: the same for a placed group.
#include "nodes/transform/ModelTransform.h"

#include "core/geometry/Bounds.h"
#include "core/geometry/Transform.h"
#include "nodes/Common.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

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

Mat4 translation(const Vec3& t) { return glm::translate(Mat4(1.0), t); }

/// T · P · R · S · P⁻¹: scale and rotate about `pivot`, then translate.
Mat4 placement(const NodeContext& ctx) {
    const Vec3 pivot = ctx.vec3("pivot");
    return translation(pivot) *
           modelMatrix(ctx.vec3("translate"), ctx.vec3("rotate_deg"), ctx.vec3("scale")) *
           translation(-pivot);
}

std::vector<std::string> checkScale(const Json& p) {
    std::vector<std::string> problems;
    for (auto& c : p["scale"])
        if (c.get<double>() == 0)
            problems.push_back(
                "param \"scale\": components must not be 0 (the mesh would be flat)");
    return problems;
}

std::vector<ParamDecl> placementParams(const char* frame) {
    return {
        ParamDecl::vec3("translate", Vec3(0.0), "translation"),
        ParamDecl::vec3("rotate_deg", Vec3(0.0), "rotation about x, then y, then z, in degrees"),
        ParamDecl::vec3("scale", Vec3(1.0), "scale per axis (non-uniform allowed, not 0)"),
        ParamDecl::vec3("pivot", Vec3(0.0),
                        std::string("the point rotation and scale keep fixed, in ") + frame),
    };
}

/// M = T · P · R · S · P⁻¹ · F · C, once per instance, applied to `mesh`.
void placeMesh(NodeContext& ctx, const Mesh& mesh) {
    // C and F: from the model's own bounding box.
    Mat4 framing(1.0);
    const bool center = ctx.boolean("center");
    const double fit = ctx.number("fit");
    if (center || fit > 0) {
        const Bounds b = boundsOf(mesh);
        if (b.empty())
            throw InputError("center/fit: the mesh has no finite vertex");
        if (center)
            framing = translation(-b.centre());
        if (fit > 0) {
            const double extent = b.largestExtent();
            if (!(extent > 0))
                throw InputError("fit: the mesh's bounding box has no extent (one point)");
            framing = glm::scale(Mat4(1.0), Vec3(fit / extent)) * framing;
        }
        ctx.note("bbox " + boundsText(b) + " in object space");
    }
    const Mat4 worldFromGroup = placement(ctx);
    std::vector<Mat4> worldFromObject;
    for (auto& instance : ctx.json("instances"))
        worldFromObject.push_back(worldFromGroup *
                                  modelMatrix(member(instance, "translate", Vec3(0.0)),
                                              member(instance, "rotate_deg", Vec3(0.0)),
                                              member(instance, "scale", Vec3(1.0))) *
                                  framing);
    if (worldFromObject.empty())
        worldFromObject.push_back(worldFromGroup * framing);
    Mesh out = instanceMesh(mesh, worldFromObject, Space::World, ctx.precision(), ctx.threads());
    ctx.count("instances", double(worldFromObject.size()));
    ctx.count("vertices", double(out.vertexCount()));
    ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
}

/// Which of the model's normals every consumer computes anew from the positions, so that
/// transforming them is wasted: geometry.normals computing vertex normals (unless it keeps
/// the ones a file gave) or face normals. Nothing when another node or a probe reads the mesh.
struct Recomputed {
    bool vertex = false, face = false;
};
Recomputed recomputedDownstream(const Mesh& in, const std::vector<Consumer>& consumers) {
    Recomputed r{!consumers.empty(), !consumers.empty()};
    for (const Consumer& c : consumers) {
        if (c.type != "geometry.normals")
            return {};
        const std::string compute = c.params.value("compute", "both");
        const bool keepsGiven = in.normalsGiven && !c.params.value("recompute", false);
        r.vertex = r.vertex && compute != "face" && !keepsGiven;
        r.face = r.face && compute != "vertex";
    }
    return r;
}

} // namespace

void registerModelTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.model";
    d.brief = "object → world: M = T · P · Rz · Ry · Rx · S · P⁻¹ · F · C (centre the model, fit "
              "it to a size, scale, then rotate x, y, z about the pivot, then translate); "
              "normals by the inverse transpose";
    d.inputs = {inPort("mesh", "mesh@object", "the mesh in its own coordinates")};
    d.outputs = {outPort("mesh", "mesh@world", "the placed mesh (all instances)")};
    d.params = placementParams("the model's coordinates after center and fit");
    d.params.push_back(ParamDecl::boolean(
        "center", false,
        "first move the model so the centre of its bounding box is at the origin (C)"));
    d.params.push_back(
        ParamDecl::number("fit", 0.0,
                          "then scale it uniformly so its largest bounding-box extent is this "
                          "size (F); 0 = keep its size")
            .atLeast(0));
    d.params.push_back(ParamDecl::json("instances", Json::array(),
                                       "[{translate, rotate_deg, scale}, ...]",
                                       "copies of the mesh, each placed by its own T·R·S and "
                                       "then by this node's; empty = one copy",
                                       checkInstances));
    d.params.push_back(precisionParam());
    d.checkParams = checkScale;
    d.execute = [](NodeContext& ctx) { placeMesh(ctx, *ctx.input<Mesh>("mesh")); };
    // Planner rule: normals that the next stage computes anew from the positions are not
    // transformed (the model's own normals, a procedural shape's, are replaced there).
    d.shortcut = [](const NodeContext& ctx,
                    const std::vector<Consumer>& consumers) -> std::optional<Shortcut> {
        const Mesh& in = *ctx.input<Mesh>("mesh");
        const Recomputed r = recomputedDownstream(in, consumers);
        const bool vertex = r.vertex && !in.normals.empty();
        const bool face = r.face && !in.faceNormals.empty();
        if (!vertex && !face)
            return std::nullopt;
        const std::string which = vertex && face ? "vertex and face normals"
                                  : vertex       ? "vertex normals"
                                                 : "face normals";
        return Shortcut{which + " not transformed: geometry.normals computes them anew",
                        [vertex, face](NodeContext& run) {
                            Mesh stripped = *run.input<Mesh>("mesh"); // arrays shared
                            if (vertex)
                                stripped.normals.clear();
                            if (face)
                                stripped.faceNormals.clear();
                            placeMesh(run, stripped);
                        }};
    };
    d.exact = float64Counterpart();
    d.estimateSize = [](const Json& p, const SizeEstimate& in, const std::filesystem::path&) {
        SizeEstimate out = in;
        const double copies = std::max<double>(1, double(p["instances"].size()));
        out.vertices *= copies;
        out.triangles *= copies;
        return out;
    };
    registry.add(std::move(d));
}

void registerWorldTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.world";
    d.brief = "world → world: M = T · P · Rz · Ry · Rx · S · P⁻¹ on meshes already placed (a "
              "group of instances, a merged scene), so transforms compose without "
              "hand-multiplied matrices";
    d.inputs = {inPort("mesh", "mesh@world", "the placed mesh")};
    d.outputs = {outPort("mesh", "mesh@world", "the mesh moved as a whole")};
    d.params = placementParams("world space");
    d.params.push_back(precisionParam());
    d.checkParams = checkScale;
    d.execute = [](NodeContext& ctx) {
        auto in = ctx.input<Mesh>("mesh");
        const Mat4 m = placement(ctx);
        Mesh out = instanceMesh(*in, std::span<const Mat4>(&m, 1), Space::World, ctx.precision(),
                                ctx.threads());
        ctx.count("vertices", double(out.vertexCount()));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
