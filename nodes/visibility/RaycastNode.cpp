// screen → framebuffer: one ray per pixel centre in double against the triangles.
#include "nodes/visibility/RaycastNode.h"

#include "core/raster/SurfaceShader.h"
#include "core/visibility/Raycast.h"
#include "nodes/visibility/VisibilityCommon.h"

namespace rf::nodes {

void registerRaycast(Registry& registry) {
    NodeDecl d;
    d.type = "visibility.raycast";
    d.brief = "screen → framebuffer: per pixel centre, the nearest triangle hit by the ray in "
              "double (image precision), over a uniform grid";
    d.inputs = visibilityInputs();
    d.outputs = {
        outPort("framebuffer", "framebuffer", "colour, depth (unquantized) and primitive id")};
    d.params = {
        cullBackfacesParam(),
        backgroundParam(),
        ParamDecl::integer("cell_size", 0, "grid cell side in pixels; 0 = automatic")
            .atLeast(0)
            .atMost(4096),
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = withStandardDepth(ctx.input<Mesh>("mesh"));
        RaycastSettings settings;
        settings.cullBackFaces = ctx.boolean("cull_backfaces");
        settings.cellSize = int(ctx.integer("cell_size"));
        settings.threads = ctx.threads();
        auto fb = clearedFramebuffer(ctx);
        RaycastCounters c;
        renderRaycast(*mesh, *fb, settings, surfaceShader(*mesh), c);
        ctx.count("triangles_in", double(c.trianglesIn));
        ctx.count("culled", double(c.culled));
        ctx.count("degenerate", double(c.degenerate));
        ctx.count("offscreen", double(c.offscreen));
        ctx.count("gridded", double(c.gridded));
        ctx.count("grid_refs", double(c.gridRefs));
        ctx.count("cell_size", double(c.cellSize));
        ctx.count("rays", double(c.rays));
        ctx.count("tests", double(c.tests));
        ctx.count("hits", double(c.hits));
        ctx.count("depth_clipped", double(c.depthClipped));
        ctx.setOutput("framebuffer", fb);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
