// mesh@S → mesh@S: face normals (p2 − p1) × (p3 − p1), vertex normals (the file's, or averaged
// with creases split), outward orientation.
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
    if (mesh.isShare())
        throw RunError("cannot orient a share of the faces: the walk needs the whole mesh (the "
                       "sort-last run should have made the whole mesh at its source)");
    return orientOutward(mesh);
}
} // namespace

void registerNormals(Registry& registry) {
    NodeDecl d;
    d.type = "geometry.normals";
    d.brief = "mesh@S → mesh@S: face normals from (p2 − p1) × (p3 − p1), vertex normals as the "
              "file gave them or the average of adjacent faces (split at creases), optional "
              "outward orientation";
    d.inputs = {inPort("mesh", "mesh@any", "a mesh in any space before clip")};
    d.outputs = {outPort("mesh", "mesh@any", "the same mesh with normals", "mesh")};
    d.params = {
        ParamDecl::choice("compute", "both", {"face", "vertex", "both"},
                          "which normals to compute"),
        ParamDecl::choiceOf("weighting", NormalWeighting::Area,
                            "vertex normal = average of the face normals around it weighted by "
                            "area, plain, or by the face's angle at the vertex (angle: the same "
                            "however polygons were triangulated)")
            .readWhen("compute", {"vertex", "both"}),
        ParamDecl::boolean("recompute", false,
                           "compute vertex normals even when the mesh file gave them (OBJ vn, "
                           "PLY nx ny nz); false keeps the file's")
            .readWhen("compute", {"vertex", "both"}),
        ParamDecl::number("crease_angle", 180.0,
                          "crease angle in degrees: a vertex whose faces bend by more than this "
                          "across an edge around it gets one copy per smooth group, each with "
                          "its group's normal (30: a cube's faces stay flat under Gouraud); 180 "
                          "never splits")
            .atLeast(0)
            .atMost(180)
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
        if (compute != "face") {
            const bool given = out->normalsGiven && out->normals.size() == out->vertexCount();
            if (given && !ctx.boolean("recompute")) {
                ctx.note("vertex normals: the mesh file's, kept (recompute: true computes them)");
            } else {
                const auto weighting = ctx.choice<NormalWeighting>("weighting");
                const size_t copies = computeCreaseNormals(*out, ctx.number("crease_angle"),
                                                           weighting, ctx.threads());
                ctx.count("crease_copies", double(copies));
                if (copies)
                    ctx.note("split vertices at creases into " + std::to_string(copies) +
                             " more copies (" + std::to_string(out->vertexCount()) + " vertices)");
            }
        }
        ctx.setOutput("mesh", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
