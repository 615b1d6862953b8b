// screen → framebuffer: one ray per pixel centre cast by Intel Embree 3, the industrial
// counterpart of visibility.raycast. A plugin of its own because it links Embree (STYLE.md 12).
#include "core/engine/Registry.h"
#include "core/raster/SurfaceShader.h"
#include "nodes/visibility/VisibilityCommon.h"
#include "plugins/embree/EmbreeRaycast.h"

namespace {

using namespace rf;

void registerNodes(Registry& registry) {
    NodeDecl d;
    d.type = "visibility.embree";
    d.brief = "screen → framebuffer: per pixel centre, the nearest triangle Intel Embree 3 finds "
              "along the ray (float geometry), the same planes as visibility.raycast";
    d.inputs = nodes::visibilityInputs();
    d.outputs = {
        outPort("framebuffer", "framebuffer", "colour, depth (unquantized) and primitive id")};
    d.params = {
        nodes::cullBackfacesParam(),
        nodes::backgroundParam(),
        ParamDecl::choice("build_quality", "medium", {"low", "medium", "high"},
                          "Embree's BVH builder: low (Morton codes), medium (binned SAH), high "
                          "(spatial splits)"),
        ParamDecl::boolean("packets", false,
                           "cast 4×4 pixels per call (rtcIntersect16) instead of one ray per "
                           "call (rtcIntersect1)"),
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = nodes::withStandardDepth(ctx.input<Mesh>("mesh"));
        EmbreeSettings settings;
        settings.cullBackFaces = ctx.boolean("cull_backfaces");
        settings.threads = ctx.threads();
        const std::string quality = ctx.string("build_quality");
        settings.quality = quality == "low"    ? EmbreeQuality::Low
                           : quality == "high" ? EmbreeQuality::High
                                               : EmbreeQuality::Medium;
        settings.packets = ctx.boolean("packets");
        auto fb = nodes::clearedFramebuffer(ctx);
        EmbreeCounters c;
        RaycastTimes times;
        renderEmbree(*mesh, *fb, settings, surfaceShader(*mesh), c, &times);
        ctx.count("triangles_in", double(c.trianglesIn));
        ctx.count("culled", double(c.culled));
        ctx.count("degenerate", double(c.degenerate));
        ctx.count("in_scene", double(c.inScene));
        ctx.count("rays", double(c.rays));
        ctx.count("hits", double(c.hits));
        ctx.count("rederived", double(c.rederived));
        ctx.count("build_ms", times.buildMs);
        ctx.count("trace_ms", times.traceMs);
        // Rays per second of tracing; 0 when the trace was too short to time.
        ctx.count("rays_per_s",
                  times.traceMs > 0.0 ? double(c.rays) / (times.traceMs * 1e-3) : 0.0);
        ctx.setOutput("framebuffer", fb);
    };
    registry.add(std::move(d));
}

} // namespace

RASTERFLOW_PLUGIN("embree", registerNodes)
