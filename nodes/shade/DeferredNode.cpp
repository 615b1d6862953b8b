// framebuffer + screen → framebuffer: shading after visibility, from the G-buffer.
#include "nodes/shade/DeferredNode.h"

#include "core/raster/SurfaceShader.h"
#include "core/shade/Deferred.h"

#include <atomic>

namespace rf::nodes {

void registerDeferredShading(Registry& registry) {
    NodeDecl d;
    d.type = "shade.deferred";
    d.brief = "framebuffer + screen → framebuffer: each visible pixel coloured after visibility "
              "from its triangle and weights in the G-buffer, as the mesh's shading says "
              "(flat, Gouraud, Phong per pixel)";
    d.inputs = {inPort("framebuffer", "framebuffer",
                       "drawn with a G-buffer (visibility.zbuffer with \"gbuffer\": true)"),
                inPort("mesh", "mesh@screen", "the mesh that visibility drew (same link)")};
    d.outputs = {
        outPort("framebuffer", "framebuffer", "the same planes, colour and overflow shaded here")};
    d.execute = [](NodeContext& ctx) {
        auto in = ctx.input<Framebuffer>("framebuffer");
        auto mesh = ctx.input<Mesh>("mesh");
        auto out = std::make_shared<Framebuffer>(*in);
        std::atomic<uint64_t> evaluations{0};
        DeferredCounters counters;
        shadeGBuffer(*out, *mesh, surfaceShader(*mesh, &evaluations), ctx.threads(), counters);
        ctx.count("shaded_pixels", double(counters.shaded));
        ctx.count("empty_pixels", double(counters.empty));
        ctx.count("pixel_lighting_evaluations", double(evaluations.load()));
        ctx.setOutput("framebuffer", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
