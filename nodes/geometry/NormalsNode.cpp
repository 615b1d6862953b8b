// mesh@S → mesh@S: face normals (p2 − p1) × (p3 − p1), vertex normals, outward orientation.
#include "nodes/geometry/NormalsNode.h"

#include "core/geometry/Normals.h"

namespace rf::nodes {

void registerNormals(Registry& registry) {
    NodeDecl d;
    d.type = "geometry.normals";
    d.brief = "mesh@S → mesh@S: face normals from (p2 − p1) × (p3 − p1), vertex normals as the "
              "average of adjacent faces, optional outward orientation";
    d.inputs = {inPort("mesh", "mesh@any", "a mesh in any space before clip")};
    d.outputs = {outPort("mesh", "mesh@any", "the same mesh with normals", "mesh")};
    d.params = {
        ParamDecl::choice("compute", "both", {"face", "vertex", "both"}, "which normals to compute"),
        ParamDecl::choice("weighting", "area", {"area", "plain"},
                          "vertex normal = area-weighted or plain average of face normals"),
        ParamDecl::boolean("orient", true,
                           "flip the winding of a closed mesh whose normals point inward"),
    };
    d.execute = [](NodeContext& ctx) {
        auto in = ctx.input<Mesh>("mesh");
        if (in->space == Space::Clip || in->space == Space::Ndc || in->space == Space::Screen)
            throw InputError("normals are computed before projection (got mesh@" +
                             std::string(spaceName(in->space)) + ")");
        auto out = std::make_shared<Mesh>(*in);
        if (ctx.boolean("orient")) {
            size_t flipped = orientOutward(*out);
            ctx.count("faces_flipped", double(flipped));
            if (flipped)
                ctx.note("flipped the winding of " + std::to_string(flipped) +
                         " faces so normals point outward");
        }
        std::string compute = ctx.string("compute");
        if (compute != "vertex")
            computeFaceNormals(*out);
        if (compute != "face")
            computeVertexNormals(*out, ctx.string("weighting") == "area");
        ctx.setOutput("mesh", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
