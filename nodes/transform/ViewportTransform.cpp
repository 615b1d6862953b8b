// clip → screen: perspective divide, then window-to-viewport (translate · scale · translate).
#include "nodes/transform/ViewportTransform.h"

#include "core/geometry/Viewport.h"
#include "nodes/Common.h"

namespace rf::nodes {

namespace {

ParamDecl viewportRectParam() {
    return ParamDecl::json("rect", Json(), "[x, y, width, height]",
                           "the viewport inside the camera's framebuffer, in pixels from the "
                           "top-left corner (as glViewport, y from the top); null = the whole "
                           "framebuffer",
                           checkPixelRect);
}

ViewportRect viewportRect(const NodeContext& ctx, const Camera& camera) {
    const Json rect = ctx.json("rect");
    if (rect.is_null())
        return ViewportRect{0.0, 0.0, double(camera.width), double(camera.height)};
    return ViewportRect{rect[0].get<double>(), rect[1].get<double>(), rect[2].get<double>(),
                        rect[3].get<double>()};
}

} // namespace

void registerViewportTransform(Registry& registry) {
    NodeDecl d;
    d.type = "transform.viewport";
    d.brief =
        "clip → screen: divide by w, then NDC [−1, 1]² → pixels [0, W] × [0, H] (row 0 at "
        "the top), depth (z + 1)/2 (z with the camera's reversed depth: 1 near, 0 far), w kept";
    d.inputs = {inPort("mesh", "mesh@clip", "clipped geometry (w > 0 everywhere)"),
                inPort("camera", "camera", "gives the viewport size")};
    d.outputs = {outPort("mesh", "mesh@screen", "(x px, y px, depth in [0, 1], w)")};
    d.params = {precisionParam(), viewportRectParam()};
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto camera = ctx.input<Camera>("camera");
        Mesh out = viewportMesh(*mesh, viewportRect(ctx, *camera), ctx.precision(), ctx.threads());
        ctx.count("vertices", double(out.vertexCount()));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

void registerViewportLines(Registry& registry) {
    NodeDecl d;
    d.type = "transform.viewport_lines";
    d.brief = "lines@clip → lines@screen: divide by w, then NDC [−1, 1]² → pixels, as "
              "transform.viewport does for meshes (after clip.lines)";
    d.inputs = {inPort("lines", "lines@clip", "clipped segments (w > 0 at every endpoint)"),
                inPort("camera", "camera", "gives the viewport size")};
    d.outputs = {outPort("lines", "lines@screen", "(x px, y px, depth in [0, 1], w)")};
    d.params = {precisionParam(), viewportRectParam()};
    d.execute = [](NodeContext& ctx) {
        auto lines = ctx.input<Lines>("lines");
        auto camera = ctx.input<Camera>("camera");
        Lines out = viewportLines(*lines, viewportRect(ctx, *camera), ctx.precision());
        ctx.count("segments", double(out.segmentCount()));
        ctx.setOutput("lines", std::make_shared<Lines>(std::move(out)));
    };
    d.exact = float64Counterpart();
    registry.add(std::move(d));
}

} // namespace rf::nodes
