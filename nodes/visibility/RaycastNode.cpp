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
              "double (image precision), over a bounding volume hierarchy traced front to back";
    d.inputs = visibilityInputs();
    d.outputs = {
        outPort("framebuffer", "framebuffer", "colour, depth (unquantized) and primitive id")};
    d.params = {
        cullBackfacesParam(),
        backgroundParam(),
        ParamDecl::integer("leaf_size", 8, "most triangles in a leaf of the hierarchy")
            .atLeast(1)
            .atMost(kMaxRaycastLeafSize),
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = withStandardDepth(ctx.input<Mesh>("mesh"));
        RaycastSettings settings;
        settings.cullBackFaces = ctx.boolean("cull_backfaces");
        settings.leafSize = int(ctx.integer("leaf_size"));
        settings.threads = ctx.threads();
        auto fb = clearedFramebuffer(ctx);
        RaycastCounters c;
        RaycastTimes times;
        renderRaycast(*mesh, *fb, settings, surfaceShader(*mesh), c, &times);
        ctx.count("triangles_in", double(c.trianglesIn));
        ctx.count("culled", double(c.culled));
        ctx.count("degenerate", double(c.degenerate));
        ctx.count("offscreen", double(c.offscreen));
        ctx.count("in_bvh", double(c.inBvh));
        ctx.count("nodes", double(c.nodes));
        ctx.count("leaves", double(c.leaves));
        ctx.count("bvh_depth", double(c.bvhDepth));
        ctx.count("rays", double(c.rays));
        ctx.count("node_visits", double(c.nodeVisits));
        ctx.count("tests", double(c.tests));
        ctx.count("hits", double(c.hits));
        ctx.count("depth_clipped", double(c.depthClipped));
        ctx.count("build_ms", times.buildMs);
        ctx.count("trace_ms", times.traceMs);
        // Rays per second of tracing; 0 when the trace was too short to time.
        ctx.count("rays_per_s",
                  times.traceMs > 0.0 ? double(c.rays) / (times.traceMs * 1e-3) : 0.0);
        ctx.setOutput("framebuffer", fb);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
