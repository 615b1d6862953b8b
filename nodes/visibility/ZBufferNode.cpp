// screen → framebuffer: Catmull's z-buffer with a choice of depth format and compare.
#include "nodes/visibility/ZBufferNode.h"

#include "core/raster/SamplePattern.h"
#include "core/raster/SurfaceShader.h"
#include "core/raster/ZBuffer.h"
#include "nodes/visibility/VisibilityCommon.h"

namespace rf::nodes {

namespace {

// Whether the frame is drawn pass by pass (a rotated sample grid), which writes every plane.
bool drawnInPasses(const NodeContext& ctx) {
    auto camera = ctx.input<Camera>("camera");
    return camera->supersample > 1 && camera->samplePattern == SamplePattern::Rotated;
}

// One frame: the params' z-buffer into a framebuffer of the pool, writing `planes` besides
// colour.
void drawFrame(NodeContext& ctx, ZBufferWorkspacePool& workspaces, FramebufferPool& framebuffers,
               const ZBufferPlanes& planes) {
    auto mesh = ctx.input<Mesh>("mesh");
    ZBufferSettings settings;
    settings.format = *parseDepthFormat(ctx.string("depth_format"));
    if (settings.format == DepthFormat::Decimal)
        settings.decimalDigits = int(ctx.integer("decimal_digits"));
    settings.compare = *parseDepthCompare(ctx.string("compare"));
    settings.depthWrite = ctx.boolean("depth_write");
    settings.raster = rasterSettings(ctx);
    if (const Json scissor = ctx.json("scissor"); !scissor.is_null()) {
        const int x = scissor[0].get<int>(), y = scissor[1].get<int>();
        settings.raster.scissor =
            PixelRect{x, y, x + scissor[2].get<int>(), y + scissor[3].get<int>()};
    }
    settings.cullBackFaces = ctx.boolean("cull_backfaces");
    settings.gbuffer = ctx.boolean("gbuffer");
    settings.threads = ctx.threads();
    settings.planes = planes;
    const FramebufferPool::Lease lease = framebuffers.uncleared(ctx);
    const std::shared_ptr<Framebuffer>& fb = lease.fb;
    settings.clearTo = Vec3f(toVec3(ctx.json("background")));
    ZBufferCounters counters;
    std::atomic<uint64_t> pixelLighting{0};
    const ZBufferWorkspacePool::Lease workspace = workspaces.acquire();
    // Unshaded: the kernel's white kind, no colour work per pixel.
    const bool shade = !settings.gbuffer || ctx.boolean("shade");
    const SurfaceShading shading = shade ? surfaceShading(*mesh, &pixelLighting) : SurfaceShading{};
    if (drawnInPasses(ctx)) {
        auto camera = ctx.input<Camera>("camera");
        // The G-buffer's weights (pixelWeights) are those of the ordered sample positions.
        if (settings.gbuffer)
            throw InputError("the G-buffer is kept on the ordered sample grid only: "
                             "gbuffer needs the camera's sample_pattern ordered");
        SamplePassCounters passes;
        if (lease.record)
            lease.record->forget(); // drawn pass by pass, without the record
        renderZBufferSamples(*mesh, *fb, camera->supersample, camera->samplePattern, settings,
                             shading, counters, &passes);
        ctx.count("sample_passes", double(passes.passes));
        // Every pass takes every triangle: triangles_in counts them once; what becomes of
        // each (culled, degenerate, offscreen, rasterized: each pass snaps it anew) and
        // the fragment counters are summed over the passes.
        if (passes.passes > 1) {
            counters.trianglesIn /= uint64_t(passes.passes);
            ctx.note("rotated grid: culled, degenerate, offscreen, rasterized and the "
                     "fragment counters are summed over the " +
                     std::to_string(passes.passes) + " sample passes");
        }
    } else {
        settings.clearRecord = lease.record;
        renderZBuffer(*mesh, *fb, settings, shading, counters, *workspace);
    }
    ctx.count("pixel_lighting_evaluations", double(pixelLighting.load()));
    if (settings.cullBackFaces)
        ctx.note("back-face culling: " + std::to_string(counters.culled) +
                 " triangles dropped before rasterization");
    ctx.count("triangles_in", double(counters.trianglesIn));
    ctx.count("culled", double(counters.culled));
    ctx.count("degenerate", double(counters.degenerate));
    ctx.count("offscreen", double(counters.offscreen));
    ctx.count("rasterized", double(counters.rasterized));
    ctx.count("fragments", double(counters.fragments));
    ctx.count("depth_clipped", double(counters.depthClipped));
    ctx.count("depth_tests", double(counters.depthTests));
    ctx.count("depth_passed", double(counters.depthPassed));
    ctx.count("overdraw", double(counters.overdraw));
    ctx.count("shaded_pixels", double(counters.shaded));
    ctx.setOutput("framebuffer", fb);
}

// The planes besides colour that the framebuffer's readers read: sink.image those its
// `buffer` and `raw` write (the depth picture is stretched over the pixels an id marks);
// any other node, a probe or the caller reads all of them.
ZBufferPlanes planesRead(const std::vector<Consumer>& consumers) {
    if (consumers.empty())
        return ZBufferPlanes{};
    ZBufferPlanes read{false, false, false};
    for (const Consumer& c : consumers) {
        if (c.type != "sink.image" || c.port != "image")
            return ZBufferPlanes{};
        const std::string buffer = c.params.at("buffer").get<std::string>();
        if (buffer == "depth" || c.params.at("raw").get<bool>())
            read.depth = read.primId = true;
        if (buffer == "id")
            read.primId = true;
        else if (buffer == "overflow")
            read.overflow = true;
        else if (buffer != "color" && buffer != "depth")
            return ZBufferPlanes{};
    }
    return read;
}

} // namespace

void registerZBuffer(Registry& registry) {
    NodeDecl d;
    d.type = "visibility.zbuffer";
    d.brief = "screen → framebuffer: per pixel keep the nearest fragment (z-buffer), edge "
              "functions in fixed point, top-left rule";
    d.inputs = visibilityInputs();
    d.outputs = {outPort("framebuffer", "framebuffer", "colour, depth and primitive id")};
    d.params = {
        ParamDecl::choice("depth_format", "float32",
                          {"unorm16", "unorm24", "float32", "float32_reversed", "decimal"},
                          "how depth is stored (float32_reversed: 1 − z in float, compare "
                          "greater; decimal: rounded to decimal_digits digits, as in the "
                          "lecture); for reversed-Z precision far away use float32 with the "
                          "camera's depth_range reversed"),
        ParamDecl::integer("decimal_digits", kDefaultDecimalDigits,
                           "digits of the decimal depth format: 0.89485 stores as 0.895 with 3")
            .atLeast(1)
            .atMost(kMaxDecimalDigits)
            .readWhen("depth_format", {"decimal"}),
        ParamDecl::choice(
            "compare", "less",
            {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"},
            "depth test, in depth terms (less: the nearer fragment wins), as "
            "glDepthFunc; with the camera's reversed depth_range the buffer holds z/w (1 near), "
            "is cleared to 0 and the stored test is the mirrored one (less → greater, lequal → "
            "gequal), so the same value keeps the nearer fragment"),
        ParamDecl::boolean("depth_write", true,
                           "a passing fragment stores its depth (off: as glDepthMask(GL_FALSE), "
                           "later fragments test against the depth before it)"),
        subpixelBitsParam(),
        perspectiveCorrectParam(),
        fillRuleParam(),
        cullBackfacesParam(),
        backgroundParam(),
        ParamDecl::boolean("gbuffer", false,
                           "also keep the G-buffer: per pixel the triangle that won it, so a "
                           "shade.* node after visibility (shade.deferred, a plugin's) can "
                           "shade from it"),
        ParamDecl::boolean("shade", true,
                           "colour the pixels it draws; off: depth, id and the G-buffer only, "
                           "the colour plane white where a triangle won (background elsewhere), "
                           "for a node after it that colours every such pixel itself "
                           "(filter.resolve's per_pixel shading, shade.deferred)")
            .readIf("gbuffer is true",
                    [](const Json& p) {
                        return p["gbuffer"].get<bool>() ? ""
                                                        : "only read when gbuffer is true (no "
                                                          "node after it could colour the pixels)";
                    }),
        ParamDecl::json("scissor", Json(), "[x, y, width, height]",
                        "only pixels inside this rectangle are drawn (as glScissor, y from the "
                        "top); null = the whole framebuffer",
                        checkPixelRect),
    };
    // Setups and bins keep their memory from run to run (one workspace per concurrent run).
    auto workspaces = std::make_shared<ZBufferWorkspacePool>();
    auto framebuffers = std::make_shared<FramebufferPool>();
    d.execute = [workspaces, framebuffers](NodeContext& ctx) {
        drawFrame(ctx, *workspaces, *framebuffers, ZBufferPlanes{});
    };
    // Planner rule: the planes besides colour that nothing after the visibility reads are not
    // written (the z-buffer itself is the tiles' own; these are its copies for the readers).
    d.shortcut = [workspaces,
                  framebuffers](const NodeContext& ctx,
                                const std::vector<Consumer>& consumers) -> std::optional<Shortcut> {
        const ZBufferPlanes read = planesRead(consumers);
        if (read.all() || drawnInPasses(ctx))
            return std::nullopt;
        std::string left;
        for (const auto& [in, name] :
             {std::pair{read.depth, "depth"}, std::pair{read.primId, "primitive id"},
              std::pair{read.overflow, "overflow"}})
            if (!in)
                left += (left.empty() ? "" : ", ") + std::string(name);
        return Shortcut{"planes not written: nothing after the visibility reads " + left,
                        [workspaces, framebuffers, read](NodeContext& run) {
                            drawFrame(run, *workspaces, *framebuffers, read);
                        }};
    };
    // With a G-buffer (a shade.* node reads it) the reference stays a z-buffer, at its most
    // exact settings: ray casting keeps no G-buffer.
    d.exact = ExactCounterpart{
        "visibility.raycast",
        Json{{"depth_format", "float32"}, {"subpixel_bits", 16}, {"perspective_correct", true}},
        "gbuffer"};
    registry.add(std::move(d));
}

} // namespace rf::nodes
