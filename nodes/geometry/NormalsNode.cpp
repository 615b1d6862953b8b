// mesh@S → mesh@S: face normals (p2 − p1) × (p3 − p1), vertex normals, outward orientation.
#include "nodes/geometry/NormalsNode.h"

#include "core/geometry/Normals.h"

namespace rf::nodes {

namespace {
/// orientOutward, noting when the mesh is outward by construction and needs no walk.
size_t orientMesh(NodeContext& ctx, Mesh& mesh) {
    if (mesh.orientedOutward()) {
        ctx.note("orientation: outward by construction (procedural shape), not walked");
        return 0;
    }
    return orientOutward(mesh);
}
} // namespace

void registerNormals(Registry& registry) {
    NodeDecl d;
    d.type = "geometry.normals";
    d.brief = "mesh@S → mesh@S: face normals from (p2 − p1) × (p3 − p1), vertex normals as the "
              "average of adjacent faces, optional outward orientation";
    d.inputs = {inPort("mesh", "mesh@any", "a mesh in any space before clip")};
    d.outputs = {outPort("mesh", "mesh@any", "the same mesh with normals", "mesh")};
    d.params = {
        ParamDecl::choice("compute", "both", {"face", "vertex", "both"},
                          "which normals to compute"),
        ParamDecl::choice("weighting", "area", {"area", "plain"},
                          "vertex normal = area-weighted or plain average of face normals")
            .readWhen("compute", {"vertex", "both"}),
        ParamDecl::boolean("orient", true,
                           "flip the winding of a closed mesh whose normals point inward"),
    };
    // Planner rule: lit only by ambient light, no consumer needs normals.
    d.shortcut = [](const NodeContext& ctx,
                    const std::vector<Consumer>& consumers) -> std::optional<Shortcut> {
        if (consumers.empty())
            return std::nullopt;
        for (auto& c : consumers) {
            auto lights = c.inputs.count("lights")
                              ? std::dynamic_pointer_cast<const LightSet>(c.inputs.at("lights"))
                              : nullptr;
            if (c.type != "shade.lighting" || !lights || !lights->lights.empty())
                return std::nullopt;
        }
        const bool orient = ctx.boolean("orient");
        return Shortcut{
            std::string("no lights but ambient downstream: colour = Ia·ka needs no normals") +
                (orient ? " (orientation still fixed)" : ""),
            [orient](NodeContext& run) {
                auto out = std::make_shared<Mesh>(*run.input<Mesh>("mesh")); // arrays shared
                if (orient)
                    run.count("faces_flipped", double(orientMesh(run, *out)));
                run.setOutput("mesh", out);
            }};
    };
    d.execute = [](NodeContext& ctx) {
        auto in = ctx.input<Mesh>("mesh");
        if (in->space == Space::Clip || in->space == Space::Ndc || in->space == Space::Screen)
            throw InputError("normals are computed before projection (got mesh@" +
                             std::string(spaceName(in->space)) + ")");
        auto out = std::make_shared<Mesh>(*in); // arrays shared; only the normals are replaced
        if (ctx.boolean("orient")) {
            size_t flipped = orientMesh(ctx, *out);
            ctx.count("faces_flipped", double(flipped));
            if (flipped)
                ctx.note("flipped the winding of " + std::to_string(flipped) +
                         " faces so normals point outward");
        }
        std::string compute = ctx.string("compute");
        if (compute != "vertex")
            computeFaceNormals(*out, ctx.threads());
        if (compute != "face")
            computeVertexNormals(*out, ctx.string("weighting") == "area", ctx.threads());
        ctx.setOutput("mesh", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
