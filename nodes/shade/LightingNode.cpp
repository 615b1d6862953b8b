// world → world: I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q], per face, per vertex or per pixel.
#include "nodes/shade/LightingNode.h"

#include "core/shade/Lighting.h"
#include "nodes/Common.h"

namespace rf::nodes {

namespace {
void countLighting(NodeContext& ctx, const LightingCounters& counters) {
    ctx.count("evaluations", double(counters.evaluations));
    ctx.count("diffuse_terms", double(counters.diffuseTerms));
    ctx.count("specular_terms", double(counters.specularTerms));
    ctx.count("overflows", double(counters.overflows));
}
} // namespace

void registerLighting(Registry& registry) {
    NodeDecl d;
    d.type = "shade.lighting";
    d.brief = "world → world: I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q] per RGB channel, "
              "R = 2N(N·L) − L; flat, Gouraud or Phong (per-pixel) shading";
    d.inputs = {inPort("mesh", "mesh@world", "the mesh to light (normals computed if missing)"),
                inPort("lights", "lights", "ambient and light sources"),
                inPort("camera", "camera", "the viewer (V = eye − p)")};
    d.outputs = {outPort("mesh", "mesh@world",
                         "lit mesh: face colours, vertex colours or "
                         "per-pixel lighting data")};
    d.params = {
        ParamDecl::choiceOf("shading", ShadingMode::Gouraud,
                            "flat: per face; gouraud: per vertex, colours interpolated; phong: "
                            "normals interpolated, lit per pixel"),
        ParamDecl::choiceOf("model", ReflectionModel::Phong,
                            "specular term (R·V)^q or Blinn's (N·H)^q"),
        ParamDecl::boolean("clamp", true, "clamp colours to [0, 1] (OpenGL's rule)"),
        ParamDecl::boolean("mark_overflow", false, "paint colours that exceeded 1 magenta"),
        precisionParam(),
    };
    // Planner rule: with ambient light only, I = Ia·ka does not depend on normals, and for
    // flat or per-pixel shading it is one value per face: Phong becomes one evaluation per face.
    d.shortcut = [](const NodeContext& ctx,
                    const std::vector<Consumer>&) -> std::optional<Shortcut> {
        if (!ctx.input<LightSet>("lights")->lights.empty())
            return std::nullopt;
        const bool phong = ctx.choice<ShadingMode>("shading") == ShadingMode::Phong;
        return Shortcut{
            std::string("no lights but ambient: colour = Ia·ka, no normals, no diffuse or "
                        "specular terms") +
                (phong ? "; one evaluation per face, not per pixel" : ""),
            [](NodeContext& run) {
                auto lights = run.input<LightSet>("lights");
                const bool gouraud = run.choice<ShadingMode>("shading") == ShadingMode::Gouraud;
                LightingCounters counters;
                Mesh out = shadeMesh(
                    *run.input<Mesh>("mesh"), *lights, run.input<Camera>("camera")->eye,
                    gouraud ? ShadingMode::Gouraud : ShadingMode::Flat, ReflectionModel::Phong,
                    run.boolean("clamp"), run.boolean("mark_overflow"), run.precision(), counters,
                    run.threads());
                countLighting(run, counters);
                run.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
            }};
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto lights = ctx.input<LightSet>("lights");
        auto camera = ctx.input<Camera>("camera");
        const ShadingMode mode = ctx.choice<ShadingMode>("shading");
        const ReflectionModel model = ctx.choice<ReflectionModel>("model");
        LightingCounters counters;
        Mesh out =
            shadeMesh(*mesh, *lights, camera->eye, mode, model, ctx.boolean("clamp"),
                      ctx.boolean("mark_overflow"), ctx.precision(), counters, ctx.threads());
        countLighting(ctx, counters);
        bool anyKs = false, anyKd = false;
        for (auto& m : mesh->materials) {
            anyKs |= m.ks != Vec3(0.0);
            anyKd |= m.kd != Vec3(0.0) || !mesh->colors.empty();
        }
        if (!anyKs)
            ctx.note("every material has ks = 0: no specular term evaluated");
        if (!anyKd)
            ctx.note("every material has kd = 0: no diffuse term evaluated");
        if (mode == ShadingMode::Flat)
            ctx.note("flat shading: one lighting evaluation per face, not per vertex");
        if (mode == ShadingMode::Phong)
            ctx.note("per-pixel lighting: evaluated by the visibility stage");
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = ExactCounterpart{"", Json{{"precision", "float64"}, {"shading", "phong"}}};
    registry.add(std::move(d));
}

} // namespace rf::nodes
