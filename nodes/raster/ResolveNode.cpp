// framebuffer of samples → framebuffer: supersampling's resolve.
#include "nodes/raster/ResolveNode.h"

#include "core/raster/Resolve.h"

namespace rf::nodes {

void registerResolve(Registry& registry) {
    NodeDecl d;
    d.type = "filter.resolve";
    d.brief = "framebuffer → framebuffer: the camera's supersample × supersample samples per "
              "pixel filtered into one (box or tent), anti-aliasing by supersampling";
    d.inputs = {inPort("framebuffer", "framebuffer", "drawn at the camera's sample resolution"),
                inPort("camera", "camera", "its supersample: samples per pixel along each axis")};
    d.outputs = {outPort("framebuffer", "framebuffer",
                         "width × height pixels: colour filtered; depth and id of the sample at "
                         "(N/2, N/2) of each pixel")};
    d.params = {ParamDecl::choiceOf("filter", ResolveFilter::Box,
                                    "box: the mean of the pixel's samples; tent: weights "
                                    "(1 − |dx|)(1 − |dy|) over one pixel around its centre")};
    d.execute = [](NodeContext& ctx) {
        auto fb = ctx.input<Framebuffer>("framebuffer");
        auto camera = ctx.input<Camera>("camera");
        if (fb->width != camera->width || fb->height != camera->height)
            throw InputError("the framebuffer is " + std::to_string(fb->width) + "x" +
                             std::to_string(fb->height) + ", the camera's samples " +
                             std::to_string(camera->width) + "x" + std::to_string(camera->height));
        ctx.count("samples_per_pixel", double(camera->supersample) * camera->supersample);
        if (camera->supersample == 1) { // one sample per pixel: nothing to filter
            ctx.setOutput("framebuffer", fb);
            return;
        }
        ctx.setOutput("framebuffer", std::make_shared<Framebuffer>(resolveSamples(
                                         *fb, camera->supersample,
                                         ctx.choice<ResolveFilter>("filter"), ctx.threads())));
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
