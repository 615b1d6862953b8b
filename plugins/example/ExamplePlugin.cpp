// Two nodes of a complete plugin: their declarations, execute functions, and the one exported
// registration function.
// - example.tint, framebuffer → framebuffer: multiplies every colour by an RGB tint.
// - example.cel, per-pixel work after visibility: cel (toon) shading from the G-buffer, the
//   diffuse term quantized into a few flat bands and a hard-edged highlight.
#include "core/engine/Registry.h"
#include "core/shade/Deferred.h"

#include <algorithm>
#include <cmath>

namespace {

// The cel colour of a surface point: ka·Ia + Σ Ip·kd·band(N·L), band(x) = ⌈x·bands⌉ / bands, plus
// Ip·ks where Blinn's (N·H)^q passes one half; clamped to [0, 1].
rf::Vec3 celColor(const rf::Material& m, const rf::PixelLighting& pixel, rf::Vec3 p, rf::Vec3 n,
                  int bands) {
    rf::Vec3 color = pixel.lights.ambient * m.ka;
    if (glm::length(n) > 0.0)
        n = glm::normalize(n);
    const rf::Vec3 toEye = pixel.eye - p;
    const rf::Vec3 v = glm::length(toEye) > 0.0 ? glm::normalize(toEye) : n;
    for (const rf::Light& light : pixel.lights.lights) {
        rf::Vec3 l = light.type == rf::LightType::Point ? light.position - p : -light.direction;
        if (!(glm::length(l) > 0.0))
            continue;
        l = glm::normalize(l);
        const double nDotL = glm::dot(n, l);
        if (!(nDotL > 0.0))
            continue;
        color += light.intensity * m.kd * (std::ceil(nDotL * bands) / bands);
        const rf::Vec3 h = l + v;
        if (glm::length(h) > 0.0 &&
            std::pow(std::max(0.0, glm::dot(n, glm::normalize(h))), m.shininess) > 0.5)
            color += light.intensity * m.ks;
    }
    return glm::clamp(color, rf::Vec3(0.0), rf::Vec3(1.0));
}

void registerNodes(rf::Registry& registry) {
    rf::NodeDecl d;
    d.type = "example.tint";
    d.brief = "framebuffer → framebuffer: colour multiplied by an RGB tint";
    d.inputs = {rf::inPort("framebuffer", "framebuffer", "the image to tint")};
    d.outputs = {rf::outPort("framebuffer", "framebuffer", "the tinted image")};
    d.params = {rf::ParamDecl::vec3("tint", rf::Vec3(1.0, 0.8, 0.6), "RGB multiplier, each >= 0")};
    d.checkParams = [](const rf::Json& params) {
        std::vector<std::string> problems;
        for (auto& c : params["tint"])
            if (c.get<double>() < 0)
                problems.push_back("param \"tint\": components must be >= 0");
        return problems;
    };
    d.execute = [](rf::NodeContext& ctx) {
        auto in = ctx.input<rf::Framebuffer>("framebuffer");
        auto out = std::make_shared<rf::Framebuffer>(*in);
        rf::Vec3f tint(ctx.vec3("tint"));
        for (auto& c : out->color)
            c *= tint;
        ctx.count("pixels", double(out->color.size()));
        ctx.setOutput("framebuffer", out);
    };
    registry.add(std::move(d));

    rf::NodeDecl cel;
    cel.type = "example.cel";
    cel.brief = "framebuffer + screen → framebuffer: cel shading per pixel from the G-buffer "
                "(bands of N·L, a hard highlight)";
    cel.inputs = {
        rf::inPort("framebuffer", "framebuffer",
                   "drawn with a G-buffer (visibility.zbuffer with \"gbuffer\": true)"),
        rf::inPort("mesh", "mesh@screen",
                   "the mesh the visibility drew, lit with shading \"phong\" (its normals, "
                   "positions and lights per pixel)")};
    cel.outputs = {rf::outPort("framebuffer", "framebuffer", "the cel-shaded image")};
    cel.params = {rf::ParamDecl::integer("bands", 3, "flat tones of the diffuse term, ≥ 1")
                      .atLeast(1)
                      .atMost(64)};
    cel.execute = [](rf::NodeContext& ctx) {
        auto in = ctx.input<rf::Framebuffer>("framebuffer");
        auto mesh = ctx.input<rf::Mesh>("mesh");
        if (!mesh->pixelLighting || mesh->shadeNormals.size() != mesh->vertexCount() ||
            mesh->shadePositions.size() != mesh->vertexCount())
            throw rf::InputError("example.cel needs the per-pixel lighting data of "
                                 "shade.lighting with \"shading\": \"phong\"");
        const int bands = int(ctx.integer("bands"));
        const rf::Mesh& m = *mesh;
        auto out = std::make_shared<rf::Framebuffer>(*in);
        rf::DeferredCounters counters;
        rf::shadeGBuffer(
            *out, m,
            [&m, bands](size_t face, double b0, double b1, double b2, bool*) {
                const uint32_t* v = &m.indices[3 * face];
                const rf::Vec3 p = b0 * m.shadePositions[v[0]] + b1 * m.shadePositions[v[1]] +
                                   b2 * m.shadePositions[v[2]];
                const rf::Vec3 n = b0 * m.shadeNormals[v[0]] + b1 * m.shadeNormals[v[1]] +
                                   b2 * m.shadeNormals[v[2]];
                return rf::Vec3f(celColor(m.materialOf(face), *m.pixelLighting, p, n, bands));
            },
            ctx.threads(), counters);
        ctx.count("shaded_pixels", double(counters.shaded));
        ctx.setOutput("framebuffer", out);
    };
    registry.add(std::move(cel));
}

} // namespace

RASTERFLOW_PLUGIN("example", registerNodes)
