// framebuffer of samples → framebuffer: supersampling's resolve, or multisampling's.
#include "nodes/raster/ResolveNode.h"

#include "core/raster/Multisample.h"
#include "core/raster/Resolve.h"
#include "core/raster/SurfaceShader.h"

#include <atomic>

namespace rf::nodes {

void registerResolve(Registry& registry) {
    NodeDecl d;
    d.type = "filter.resolve";
    d.brief = "framebuffer → framebuffer: the camera's supersample × supersample samples per "
              "pixel filtered into one (box or tent), anti-aliasing by supersampling or, with "
              "shading per_pixel, by multisampling";
    d.inputs = {inPort("framebuffer", "framebuffer", "drawn at the camera's sample resolution"),
                inPort("camera", "camera", "its supersample: samples per pixel along each axis"),
                optionalIn("mesh", "mesh@screen",
                           "the mesh the visibility drew (same link), for shading per_pixel")};
    d.outputs = {
        outPort("framebuffer", "framebuffer",
                "width × height pixels: colour filtered (or multisampled); depth and id of the "
                "sample at (N/2, N/2) of each pixel")};
    d.params = {ParamDecl::choiceOf("filter", ResolveFilter::Box,
                                    "box: the mean of the pixel's samples; tent: weights "
                                    "(1 − |dx|)(1 − |dy|) over one pixel around its centre"),
                ParamDecl::choice(
                    "shading", "per_sample", {"per_sample", "per_pixel"},
                    "per_sample: the samples' colours filtered (supersampling); per_pixel: "
                    "multisampling, coverage from the samples' G-buffer (visibility.zbuffer "
                    "with gbuffer true) and each distinct triangle of a pixel shaded once, at "
                    "the pixel centre (the centroid of its samples when the centre is outside "
                    "it), weighted by the filter's weight of its samples")
                    .readWhenConnected("mesh")};
    d.execute = [](NodeContext& ctx) {
        auto fb = ctx.input<Framebuffer>("framebuffer");
        auto camera = ctx.input<Camera>("camera");
        if (fb->width != camera->width || fb->height != camera->height)
            throw InputError("the framebuffer is " + std::to_string(fb->width) + "x" +
                             std::to_string(fb->height) + ", the camera's samples " +
                             std::to_string(camera->width) + "x" + std::to_string(camera->height));
        ctx.count("samples_per_pixel", double(camera->supersample) * camera->supersample);
        if (ctx.hasInput("mesh") && ctx.string("shading") == "per_pixel") {
            auto mesh = ctx.input<Mesh>("mesh");
            std::atomic<uint64_t> lighting{0};
            MultisampleCounters counters;
            auto out = std::make_shared<Framebuffer>(resolveMultisamples(
                *fb, *mesh, camera->supersample, ctx.choice<ResolveFilter>("filter"),
                surfaceShader(*mesh, &lighting), ctx.threads(), counters));
            ctx.count("samples", double(counters.samples));
            ctx.count("covered_samples", double(counters.covered));
            ctx.count("shaded_evaluations", double(counters.evaluations));
            ctx.count("pixel_lighting_evaluations", double(lighting.load()));
            ctx.setOutput("framebuffer", out);
            return;
        }
        if (camera->supersample == 1) { // one sample per pixel: nothing to filter
            ctx.setOutput("framebuffer", fb);
            return;
        }
        ctx.setOutput("framebuffer",
                      std::make_shared<Framebuffer>(resolveSamples(
                          *fb, camera->supersample, ctx.choice<ResolveFilter>("filter"),
                          ctx.threads(), camera->samplePattern)));
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
