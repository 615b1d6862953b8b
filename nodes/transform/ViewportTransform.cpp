// clip → screen: perspective divide, then window-to-viewport (translate · scale · translate).
#include "nodes/transform/ViewportTransform.h"

#include "core/geometry/Viewport.h"
#include "nodes/Common.h"

namespace rf::nodes {

void registerViewportTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.viewport";
    d.brief = "clip → screen: divide by w, then NDC [−1, 1]² → pixels [0, W] × [0, H] (row 0 at "
              "the top), depth (z + 1)/2, w kept";
    d.inputs = {inPort("mesh", "mesh@clip", "clipped geometry (w > 0 everywhere)"),
                inPort("camera", "camera", "gives the viewport size")};
    d.outputs = {outPort("mesh", "mesh@screen", "(x px, y px, depth in [0, 1], w)")};
    d.params = {precisionParam(),
                ParamDecl::json("rect", Json(), "[x, y, width, height]",
                                "the viewport inside the camera's framebuffer, in pixels from the "
                                "top-left corner (as glViewport, y from the top); null = the "
                                "whole framebuffer",
                                checkPixelRect)};
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto camera = ctx.input<Camera>("camera");
        const Json rect = ctx.json("rect");
        Mesh out =
            rect.is_null()
                ? viewportMesh(*mesh, camera->width, camera->height, ctx.precision(),
                               ctx.threads())
                : viewportMesh(*mesh,
                               ViewportRect{rect[0].get<double>(), rect[1].get<double>(),
                                            rect[2].get<double>(), rect[3].get<double>()},
                               ctx.precision(), ctx.threads());
        ctx.count("vertices", double(out.vertexCount()));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
