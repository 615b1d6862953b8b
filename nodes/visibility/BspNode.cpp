// screen → framebuffer: a BSP tree in screen space with splitting, painted back to front.
#include "nodes/visibility/BspNode.h"

#include "core/raster/SurfaceShader.h"
#include "core/visibility/Bsp.h"
#include "nodes/visibility/VisibilityCommon.h"

#include <iostream>

namespace rf::nodes {

void registerBsp(Registry& registry) {
    NodeDecl d;
    d.type = "visibility.bsp";
    d.brief = "screen → framebuffer: BSP tree over the triangles in (x, y, depth), splitting "
              "the ones a plane cuts, painted back to front (exact, cycles included)";
    d.inputs = visibilityInputs();
    d.outputs = {outPort("framebuffer", "framebuffer",
                         "colour, depth (of the last painted piece) and primitive id")};
    d.params = {
        subpixelBitsParam(),
        perspectiveCorrectParam(),
        fillRuleParam(),
        cullBackfacesParam(),
        backgroundParam(),
        ParamDecl::choiceOf("splitter", BspSplitter::First,
                            "the plane each list is split by: first (its first piece's, in mesh "
                            "order) or fewest_cuts (of 8 pieces spread over the list, the one "
                            "whose plane cuts the fewest of 64 pieces spread over it: fewer "
                            "splits on scattered triangles, more searching)"),
        ParamDecl::number("max_estimated_seconds", 60.0,
                          "refuse, before building, a tree estimated to take longer than this "
                          "(from the triangle count and two sample trees: 15 ns a plane test, "
                          "8 µs a node; a convex mesh of n triangles is a chain, n²/2 tests); "
                          "warn on stderr above a sixth of it; 0: no limit")
            .atLeast(0),
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = withStandardDepth(ctx.input<Mesh>("mesh"));
        BspSettings settings;
        settings.raster = rasterSettings(ctx);
        settings.cullBackFaces = ctx.boolean("cull_backfaces");
        settings.splitter = ctx.choice<BspSplitter>("splitter");
        settings.threads = ctx.threads();
        settings.maxSeconds = ctx.number("max_estimated_seconds");
        settings.warnSeconds = settings.maxSeconds / 6;
        settings.warn = [&ctx](const std::string& message) {
            std::cerr << "warning: node \"" << ctx.nodeId() << "\" (" << ctx.decl().type
                      << "): " << message << "\n";
            ctx.note(message);
        };
        auto fb = clearedFramebuffer(ctx);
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
        ctx.count("plane_tests", double(c.planeTests));
        if (c.estimatedSeconds > 0) {
            ctx.count("estimated_plane_tests", c.estimatedPlaneTests);
            ctx.count("estimated_nodes", c.estimatedNodes);
            ctx.count("estimated_s", c.estimatedSeconds);
        }
        ctx.count("fragments", double(c.fragments));
        ctx.count("depth_clipped", double(c.depthClipped));
        ctx.count("overdraw", double(c.overdraw));
        ctx.setOutput("framebuffer", fb);
    };
    d.exact = ExactCounterpart{"visibility.raycast"};
    registry.add(std::move(d));
}

} // namespace rf::nodes
