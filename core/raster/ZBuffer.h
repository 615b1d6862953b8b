// mesh@screen → framebuffer: Catmull's z-buffer over the shared triangle kernel, with a
// choice of stored depth format and compare, back-face culling and threads owning tiles.
#pragma once

#include "core/Values.h"
#include "core/raster/DepthFormat.h"
#include "core/raster/Triangle.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace rf {

/// What a framebuffer kept from frame to frame holds where it is cleared, so that the next
/// frame cleared inside the kernel (ZBufferSettings::clearTo) does not write those pixels
/// again: per tile column (64 pixels) and pixel row, whether that row of the tile holds exactly
/// what clearPixels(background) writes. Only for a framebuffer that nothing but renderZBuffer
/// with this record has written since the record's frame (the visibility node's pool hands out
/// framebuffers no one else holds). width −1: nothing known.
/// The framebuffer planes a frame writes besides colour (and the G-buffer, which
/// ZBufferSettings::gbuffer decides). A plane left out is emptied (size 0) and stays so: for a
/// frame whose readers take only some planes (visibility.zbuffer's planner rule). Leaving out
/// a plane needs ZBufferSettings::clearTo: the frame then starts from nothing it lacks.
struct ZBufferPlanes {
    bool depth = true;
    bool primId = true;
    bool overflow = true;
    bool all() const { return depth && primId && overflow; }
    bool operator==(const ZBufferPlanes&) const = default;
};

struct ZBufferClearRecord {
    int width = -1, height = -1;
    Vec3f background{0.0f};
    bool gbuffer = false;
    ZBufferPlanes planes;
    std::vector<uint8_t> clean;
    void forget() { width = height = -1; }
};

/// @brief Defaults: 8 subpixel bits, perspective-correct, float32 depth, `less`, depth writes
/// on, no culling, one thread. Back faces are those whose screen winding differs from
/// `frontFace`.
struct ZBufferSettings {
    RasterSettings raster;
    DepthFormat format = DepthFormat::Float32;
    int decimalDigits = kDefaultDecimalDigits; ///< for DepthFormat::Decimal: 1..9
    DepthCompare compare = DepthCompare::Less;
    /// Off (glDepthMask(GL_FALSE)): a passing fragment still colours its pixel but leaves the
    /// stored depth as it was, so every later fragment is tested against the depth before it.
    bool depthWrite = true;
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    int threads = 1; ///< ≥ 1; 0 = one per hardware thread
    /// Scan and resolve several pixels at a time (AVX2, when the CPU has it); off = one pixel
    /// at a time. The bytes are the same either way; the switch is there to test and measure
    /// that.
    bool vectorScan = true;
    /// With vectorScan, the widest lanes the scan and the resolve may use: 8 (AVX-512, when
    /// the CPU has it: the scan by 8×8 blocks, the resolve's runs of up to four pixels still
    /// on four lanes) or 4 (AVX2: the scan by row spans). The same bytes.
    int lanes = 8;
    /// When set, the frame starts from `fb` cleared to this background (depth 1, id −1, no
    /// overflow, as clearFramebuffer leaves it), done inside the kernel: each pixel is written
    /// once, by the tile that owns it, instead of a clearing pass before the frame. `fb`
    /// needs only its width and height; its arrays are resized.
    std::optional<Vec3f> clearTo;
    /// With clearTo: what `fb` is known to hold from the frame before (read and updated; see
    /// ZBufferClearRecord). Null: every pixel is written.
    ZBufferClearRecord* clearRecord = nullptr;
    /// Also write the G-buffer (fb.triangle: the winning triangle of screenMesh per pixel, −1
    /// for none, with the raster settings that pixelWeights needs); off: fb.triangle is left
    /// empty.
    bool gbuffer = false;
    /// The planes written besides colour; by default all of them.
    ZBufferPlanes planes;
};

/// What renderZBuffer did. Every triangle is in exactly one of culled, degenerate, offscreen,
/// rasterized; every fragment is depth-clipped or depth-tested.
struct ZBufferCounters {
    uint64_t trianglesIn = 0;
    uint64_t culled = 0;       ///< back faces removed (cullBackFaces)
    uint64_t degenerate = 0;   ///< zero area after snapping to the subpixel grid
    uint64_t offscreen = 0;    ///< bounding box misses the framebuffer/scissor rect
    uint64_t rasterized = 0;   ///< scanned
    uint64_t fragments = 0;    ///< covered pixel centres inside the rect
    uint64_t depthClipped = 0; ///< fragments with depth outside [0,1] (unclipped near/far)
    uint64_t depthTests = 0;
    uint64_t depthPassed = 0;
    uint64_t overdraw = 0; ///< passed fragments over a pixel already written by this call
    uint64_t shaded = 0;   ///< pixels shaded: one per pixel written (deferred shading)
    ZBufferCounters& operator+=(const ZBufferCounters& o);
    bool operator==(const ZBufferCounters&) const = default;
};

/// Colour of a visible fragment of mesh triangle `face` with (perspective-correct) weights
/// b0, b1, b2 of its vertices; sets *overflow when lighting exceeded 1 before clamping
/// (it is false on entry). Called only for fragments that pass the depth test, concurrently
/// from several threads when threads > 1, so it must not mutate shared state.
using FragmentShader =
    std::function<Vec3f(size_t face, double b0, double b1, double b2, bool* overflow)>;

/// faceColors[face] when the mesh has face colours, else Σ b_i · colors[v_i] when it has
/// vertex colours, else white. Keeps a reference to `mesh`. Throws InputError when a colour
/// array's size does not match the mesh.
FragmentShader defaultFragmentShader(const Mesh& mesh);

/// How the z-buffer colours a visible pixel. The kinds the kernel knows (white, face colours,
/// vertex colours interpolated with the weights) run without a call per pixel; Custom calls
/// `custom` once per visible pixel. Face and vertex colours keep a reference to `mesh`.
struct SurfaceShading {
    enum class Kind { White, FaceColors, VertexColors, Custom };
    Kind kind = Kind::White;
    const Mesh* mesh = nullptr;
    FragmentShader custom;
};

/// The kind defaultFragmentShader picks, with the same checks (same InputError messages).
SurfaceShading defaultSurfaceShading(const Mesh& mesh);

/// Draws the triangles of `screenMesh` (positions: x, y pixels, z depth in [0,1], w clip w)
/// into `fb` in mesh order: a fragment is kept when depthPasses(format, compare, encoded
/// depth, stored depth) holds. Each pixel some fragment passed gets, from the last such
/// fragment: colour = shade(...) with that fragment's weights, depth = the decoded stored
/// value, primId = faceIds[face] (the face index when faceIds is empty), overflow = the
/// shader's flag; shading runs once per such pixel, after visibility is resolved (deferred),
/// so the shader is not called for fragments that are later overdrawn. The depth buffer
/// starts from fb.depth (encoded in `format`), so a cleared framebuffer (depth 1) starts at
/// the far plane; with settings.clearTo it starts cleared. Triangles are set up once, binned into
/// screen tiles in mesh order; each tile is owned by one thread, so the result is the same bytes
/// for every thread count. A mesh with DepthRange::Reversed (depth z/w: 1 near, 0 far) is
/// stored as it is (float32: float(z/w), with its relative precision), the buffer starts at
/// encoded depth 0 and the stored test is mirrored(compare), so `compare` keeps its meaning in
/// depth terms (less: the nearer fragment wins); fb.depth still holds 0 near, 1 far
/// (1 − the decoded value) and the framebuffer's depth 1 maps to stored 0. `counters` is
/// overwritten. Throws InputError for bad indices, faceIds of
/// the wrong size, non-finite or out-of-range vertices, w ≤ 0, or a framebuffer whose arrays do not
/// match its size.
void renderZBuffer(const Mesh& screenMesh, Framebuffer& fb, const ZBufferSettings& settings,
                   const SurfaceShading& shading, ZBufferCounters& counters);

/// The interpolation weights of the caller's vertices 0, 1, 2 of triangle `face` of
/// `screenMesh` at pixel (px, py), exactly as renderZBuffer computes them for that pixel's
/// colour when the triangle wins it (the unsnapped triangle's weights at the pixel centre,
/// perspective-corrected with 1/w when `perspective`; the weights of the triangle snapped with
/// `subpixelBits` when the unsnapped one has no area). With a G-buffer: pixelWeights(mesh,
/// fb.triangle[i], x, y, fb.gbufferSubpixelBits, fb.gbufferPerspective, b). Throws InputError
/// for a face or vertex index out of range.
void pixelWeights(const Mesh& screenMesh, size_t face, int px, int py, int subpixelBits,
                  bool perspective, double b[3]);

/// pixelWeights at many pixels: what depends only on the triangle (1/w, the unsnapped edges)
/// is kept while the same triangle of the same mesh and settings comes again, and the weights
/// are pixelWeights' own (the same arithmetic). reset() before the mesh may have changed.
class PixelWeightsCache {
public:
    void at(const Mesh& screenMesh, size_t face, int px, int py, int subpixelBits, bool perspective,
            double b[3]);
    void reset() { mesh_ = nullptr; }

private:
    const Mesh* mesh_ = nullptr;
    size_t face_ = 0;
    int bits_ = 0;
    bool perspective_ = false;
    bool usable_ = false;
    double invW_[3] = {1, 1, 1};
    UnsnappedWeights unsnapped_;
};

/// Memory renderZBuffer keeps from one frame to the next (triangle setups, tile bins), so a
/// frame does not pay for fresh pages. One frame at a time: not shared by concurrent calls.
class ZBufferWorkspace {
public:
    ZBufferWorkspace();
    ~ZBufferWorkspace();
    ZBufferWorkspace(const ZBufferWorkspace&) = delete;
    ZBufferWorkspace& operator=(const ZBufferWorkspace&) = delete;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Workspaces handed out one per concurrent frame and returned when the lease ends; safe to
/// use from several threads. A node keeps one pool for all its runs.
class ZBufferWorkspacePool {
public:
    class Lease {
    public:
        Lease() = default;
        Lease(Lease&& o) noexcept : pool_(o.pool_), workspace_(std::move(o.workspace_)) {}
        Lease& operator=(Lease&&) = delete;
        ~Lease();
        ZBufferWorkspace& operator*() const { return *workspace_; }

    private:
        friend class ZBufferWorkspacePool;
        ZBufferWorkspacePool* pool_ = nullptr;
        std::unique_ptr<ZBufferWorkspace> workspace_;
    };
    Lease acquire();

private:
    std::mutex mutex_;
    std::vector<std::unique_ptr<ZBufferWorkspace>> free_;
};

/// Fills every pixel of `fb` with `background`, depth 1 (far), id −1 and no overflow, rows
/// split across `threads` workers (0 = one per hardware thread): a framebuffer reused from
/// an earlier frame is cleared at memory speed, without allocating.
void clearFramebuffer(Framebuffer& fb, Vec3f background, int threads);

/// The same, reusing `workspace`'s memory.
void renderZBuffer(const Mesh& screenMesh, Framebuffer& fb, const ZBufferSettings& settings,
                   const SurfaceShading& shading, ZBufferCounters& counters,
                   ZBufferWorkspace& workspace);
/// The same with a custom shader (SurfaceShading::Kind::Custom).
void renderZBuffer(const Mesh& screenMesh, Framebuffer& fb, const ZBufferSettings& settings,
                   const FragmentShader& shade, ZBufferCounters& counters);

} // namespace rf
