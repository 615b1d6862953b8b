// screen → framebuffer: a BSP tree in screen space with splitting, painted back to front.
#include "nodes/visibility/BspNode.h"

#include "core/raster/SurfaceShader.h"
#include "core/visibility/Bsp.h"
#include "nodes/Common.h"

namespace rf::nodes {

void registerBsp(Registry& registry) {
    NodeDecl d;
    d.type = "visibility.bsp";
    d.brief = "screen → framebuffer: BSP tree over the triangles in (x, y, depth), splitting "
              "the ones a plane cuts, painted back to front (exact, cycles included)";
    d.inputs = {inPort("mesh", "mesh@screen", "triangles in pixels with depth and w"),
                inPort("camera", "camera", "gives the framebuffer size")};
    d.outputs = {outPort("framebuffer", "framebuffer",
                         "colour, depth (of the last painted piece) and primitive id")};
    d.params = {
        ParamDecl::integer("subpixel_bits", 8, "vertex snapping: 2^-bits pixel").atLeast(0).atMost(16),
        ParamDecl::boolean("perspective_correct", true,
                           "interpolate attributes perspective-correctly (off shows the artefact)"),
        ParamDecl::boolean("cull_backfaces", false, "drop triangles wound clockwise on screen"),
        ParamDecl::json("background", Json::array({0.06, 0.06, 0.08}), "[r, g, b]",
                        "colour of pixels no triangle covers",
                        [](const Json& v) { return checkVec3In(v, 0, 1); }),
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = ctx.input<Mesh>("mesh");
        auto camera = ctx.input<Camera>("camera");
        BspSettings settings;
        settings.raster.subpixelBits = int(ctx.integer("subpixel_bits"));
        settings.raster.perspectiveCorrect = ctx.boolean("perspective_correct");
        settings.cullBackFaces = ctx.boolean("cull_backfaces");
        settings.threads = ctx.threads();
        auto fb = std::make_shared<Framebuffer>(camera->width, camera->height,
                                                Vec3f(toVec3(ctx.json("background"))));
        BspCounters c;
        renderBsp(*mesh, *fb, settings, surfaceShader(*mesh), c);
        ctx.count("triangles_in", double(c.trianglesIn));
        ctx.count("culled", double(c.culled));
        ctx.count("degenerate", double(c.degenerate));
        ctx.count("offscreen", double(c.offscreen));
        ctx.count("in_tree", double(c.inTree));
        ctx.count("nodes", double(c.nodes));
        ctx.count("splits", double(c.splits));
        ctx.count("pieces", double(c.pieces));
        ctx.count("triangles_drawn", double(c.drawn));
        ctx.count("max_depth", double(c.maxDepth));
        ctx.count("fragments", double(c.fragments));
        ctx.count("depth_clipped", double(c.depthClipped));
        ctx.count("overdraw", double(c.overdraw));
        ctx.setOutput("framebuffer", fb);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
