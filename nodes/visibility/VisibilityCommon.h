// What every visibility stage shares: its ports (so --swap between them always fits), the
// params that mean the same in each, and the cleared framebuffer it draws into.
#pragma once

#include "core/engine/Node.h"
#include "core/geometry/Viewport.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"
#include "nodes/Common.h"

#include <mutex>

namespace rf::nodes {

inline std::vector<PortDecl> visibilityInputs() {
    return {inPort("mesh", "mesh@screen", "triangles in pixels with depth and w"),
            inPort("camera", "camera", "gives the framebuffer size")};
}

inline ParamDecl subpixelBitsParam() {
    return ParamDecl::integer("subpixel_bits", 8, "vertex snapping: 2^-bits pixel")
        .atLeast(0)
        .atMost(16);
}
inline ParamDecl perspectiveCorrectParam() {
    return ParamDecl::boolean("perspective_correct", true,
                              "interpolate attributes perspective-correctly (off shows the "
                              "artefact)");
}
inline ParamDecl fillRuleParam() {
    return ParamDecl::choice("fill_rule", "top_left", {"top_left", "opengl"},
                             "owner of a pixel centre exactly on an edge: top_left (the "
                             "triangle below a horizontal edge, in image rows, as Direct3D) or "
                             "opengl (top-left with y up, as Mesa's llvmpipe: the triangle "
                             "above); left edges either way");
}
inline ParamDecl cullBackfacesParam() {
    return ParamDecl::boolean("cull_backfaces", false, "drop triangles wound clockwise on screen");
}
inline ParamDecl backgroundParam() {
    return ParamDecl::json("background", Json::array({0.06, 0.06, 0.08}), "[r, g, b]",
                           "colour of pixels no triangle covers",
                           [](const Json& v) { return checkVec3In(v, 0, 1); });
}

/// The mesh with standard screen depth (standardDepthMesh), for the stages that order by depth
/// and have no reversed buffer (painter, raycast, BSP); their framebuffer depth is then the
/// z-buffer's, so --swap compares like with like.
inline std::shared_ptr<const Mesh> withStandardDepth(std::shared_ptr<const Mesh> mesh) {
    if (mesh->depthRange != DepthRange::Reversed)
        return mesh;
    return std::make_shared<Mesh>(standardDepthMesh(*mesh));
}

/// The subpixel_bits, perspective_correct and fill_rule params as kernel settings.
inline RasterSettings rasterSettings(const NodeContext& ctx) {
    RasterSettings settings;
    settings.subpixelBits = int(ctx.integer("subpixel_bits"));
    settings.perspectiveCorrect = ctx.boolean("perspective_correct");
    settings.fillRule = ctx.string("fill_rule") == "opengl" ? FillRule::OpenGL : FillRule::TopLeft;
    return settings;
}

/// A framebuffer of the camera's size, cleared to the background param.
/// Throws InputError for the camera's rotated sample grid, which only visibility.zbuffer draws.
inline std::shared_ptr<Framebuffer> clearedFramebuffer(const NodeContext& ctx) {
    auto camera = ctx.input<Camera>("camera");
    if (camera->supersample > 1 && camera->samplePattern == SamplePattern::Rotated)
        throw InputError("the camera's rotated sample grid is drawn by visibility.zbuffer only "
                         "(sample_pattern ordered for this stage)");
    return std::make_shared<Framebuffer>(camera->width, camera->height,
                                         Vec3f(toVec3(ctx.json("background"))));
}

/// Framebuffers a node hands out run after run. One that only the pool still holds (nothing
/// downstream kept the earlier frame) is cleared and reused, so a frame pays neither the
/// allocation nor the first-touch page faults of 25 bytes per pixel; otherwise a new one is
/// made (the pool keeps at most kKeep). Safe from several threads.
class FramebufferPool {
public:
    static constexpr size_t kKeep = 2;
    /// A framebuffer and, when the pool keeps it, the record of what it holds where it is
    /// cleared (ZBufferClearRecord): only the holder of `fb` uses it, and only renderZBuffer
    /// may write `fb` while the record is kept (null: a framebuffer the pool does not keep).
    struct Lease {
        std::shared_ptr<Framebuffer> fb;
        ZBufferClearRecord* record = nullptr;
    };
    std::shared_ptr<Framebuffer> cleared(const NodeContext& ctx) { return get(ctx, true).fb; }
    /// The same without clearing a reused framebuffer: for a kernel that clears as it draws
    /// (ZBufferSettings::clearTo), so the frame pays one pass over its pixels, not two; with
    /// the record, the next frame skips the rows that stayed cleared. A new framebuffer comes
    /// with its size only: the kernel makes the planes it writes.
    Lease uncleared(const NodeContext& ctx) { return get(ctx, false); }

private:
    struct Kept {
        std::shared_ptr<Framebuffer> fb;
        std::unique_ptr<ZBufferClearRecord> record;
    };
    Lease get(const NodeContext& ctx, bool clear) {
        auto camera = ctx.input<Camera>("camera");
        const Vec3f background(toVec3(ctx.json("background")));
        Lease lease;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            for (const Kept& kept : kept_)
                // use_count 1: the pool's is the only reference, and only the pool (under
                // this lock) hands out new ones.
                if (kept.fb.use_count() == 1 && kept.fb->width == camera->width &&
                    kept.fb->height == camera->height) {
                    lease = {kept.fb, kept.record.get()};
                    break;
                }
            if (!lease.fb) {
                if (clear) {
                    lease.fb =
                        std::make_shared<Framebuffer>(camera->width, camera->height, background);
                } else { // the kernel sizes and clears the planes it writes
                    lease.fb = std::make_shared<Framebuffer>();
                    lease.fb->width = camera->width;
                    lease.fb->height = camera->height;
                }
                if (kept_.size() < kKeep) {
                    kept_.push_back({lease.fb, std::make_unique<ZBufferClearRecord>()});
                    lease.record = kept_.back().record.get();
                }
                return lease;
            }
        }
        if (clear) {
            // Drawn by another kernel: the record would no longer describe it.
            lease.record->forget();
            lease.record = nullptr;
            clearFramebuffer(*lease.fb, background, ctx.threads());
        }
        return lease;
    }

    std::mutex mutex_;
    std::vector<Kept> kept_;
};

} // namespace rf::nodes
