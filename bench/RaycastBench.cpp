// Ray casting at 1920×1080: visibility.raycast's BVH (build + trace, reported apart) against the
// uniform-grid ray caster it replaced, kept here as the baseline, and (when built with Embree)
// visibility.embree's kernel in Embree's default configuration (medium build, rtcIntersect1)
// and its fastest (low-quality build, 4×4 packets), on icosphere levels 6 and 8 (81920 and
// 1310720 triangles, the camera of VisibilityBench, back faces kept) and on 2000 large
// overlapping triangles (about 100 under each pixel), at 1 and 2 threads. Each BVH case first
// checks that the BVH and the grid give the same bytes. One framebuffer per case, reused.
#include "bench/BenchSphere.h"
#include "core/geometry/Procedural.h"
#include "core/raster/Tiles.h"
#include "core/visibility/Raycast.h"
#include "core/visibility/ScreenTriangles.h"

#if RF_WITH_EMBREE
#include "plugins/embree/EmbreeRaycast.h"
#endif

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <numeric>
#include <random>

namespace {

using namespace rf;

using bench::kHeight;
using bench::kWidth;
using bench::sphere;

// 2000 triangles of side about 600 px spread over the frame at random depths and w: about 100
// cover each pixel.
const Mesh& largeOverlapping() {
    static const Mesh m = [] {
        Mesh s;
        s.space = Space::Screen;
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> ux(-300, kWidth), uy(-300, kHeight);
        std::uniform_real_distribution<double> side(300, 900), z(0.05, 0.95), w(1, 10);
        for (uint32_t i = 0; i < 2000; ++i) {
            const double x = ux(rng), y = uy(rng), a = side(rng), b = side(rng);
            const double d = z(rng), ww = w(rng);
            s.positions.push_back(Vec4(x, y, d, ww));
            s.positions.push_back(Vec4(x + a, y + 0.2 * b, d, ww));
            s.positions.push_back(Vec4(x + 0.3 * a, y + b, d, ww));
            s.indices.insert(s.indices.end(), {3 * i, 3 * i + 1, 3 * i + 2});
            s.colors.insert(s.colors.end(), {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
        }
        return s;
    }();
    return m;
}

// The uniform-grid ray caster visibility.raycast had before its BVH: triangles binned into
// cells about the mean bounding-box side, each pixel testing every triangle of its cell.
namespace grid {

// A triangle ready for ray tests, vertices reordered to positive doubled area (y down) when
// `swapped`. Edge i runs from vertex i+1 to i+2 and is stored with its endpoints in canonical
// order: E_i(p) = s_i·(dx_i (p_y − ay_i) − dy_i (p_x − ax_i)).
struct RayTriangle {
    double ax[3], ay[3], dx[3], dy[3], s[3];
    double z[3], invW[3];
    PixelRect bounds; // pixels whose centres lie in the bounding box (unclamped in brute force)
    uint32_t face = 0;
    bool swapped = false;
    bool constZ = false; // the three depths are equal
    bool constW = false; // the three w are equal
};

bool lexLess(const Vec4& a, const Vec4& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// False when the doubled area is zero or not finite.
bool prepare(const Vec4 in[3], uint32_t face, RayTriangle& t, double& area2) {
    Vec4 v[3] = {in[0], in[1], in[2]};
    area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    if (!(area2 != 0.0) || !std::isfinite(area2))
        return false;
    t.face = face;
    t.swapped = area2 < 0.0;
    if (t.swapped)
        std::swap(v[1], v[2]);
    for (int i = 0; i < 3; ++i) {
        const Vec4& a = v[(i + 1) % 3];
        const Vec4& b = v[(i + 2) % 3];
        const bool flip = lexLess(b, a);
        const Vec4& c0 = flip ? b : a;
        const Vec4& c1 = flip ? a : b;
        t.ax[i] = c0.x;
        t.ay[i] = c0.y;
        t.dx[i] = c1.x - c0.x;
        t.dy[i] = c1.y - c0.y;
        t.s[i] = flip ? -1.0 : 1.0;
        t.z[i] = v[i].z;
        t.invW[i] = 1.0 / v[i].w;
    }
    t.constZ = t.z[0] == t.z[1] && t.z[1] == t.z[2];
    t.constW = t.invW[0] == t.invW[1] && t.invW[1] == t.invW[2];
    const double x0 = std::min({v[0].x, v[1].x, v[2].x}), x1 = std::max({v[0].x, v[1].x, v[2].x});
    const double y0 = std::min({v[0].y, v[1].y, v[2].y}), y1 = std::max({v[0].y, v[1].y, v[2].y});
    // Pixel p is a candidate when its centre p + ½ lies in [min, max]; clamp before int.
    const auto lo = [](double m) { return std::ceil(std::clamp(m - 0.5, -1e9, 1e9)); };
    const auto hi = [](double m) { return std::floor(std::clamp(m - 0.5, -1e9, 1e9)) + 1.0; };
    t.bounds = {int(lo(x0)), int(lo(y0)), int(hi(x1)), int(hi(y1))};
    return true;
}

// Screen-linear weights λ (of the oriented vertices) when the centre is in the closed
// triangle: a point on an edge or a vertex is inside (watertight: the same edge is evaluated
// to exactly opposite values from both sides, so no point between two triangles is missed,
// and a point on the mesh's outer boundary is hit).
inline bool inside(const RayTriangle& t, double px, double py, double e[3]) {
    for (int i = 0; i < 3; ++i) {
        e[i] = t.s[i] * (t.dx[i] * (py - t.ay[i]) - t.dy[i] * (px - t.ax[i]));
        if (!(e[i] >= 0.0))
            return false;
    }
    return true;
}

// The hit of ray (px, py) with t, if it is inside and its depth is in [0,1].
// Returns 0 miss, 1 hit, 2 covered but depth outside [0,1].
inline int hitOf(const RayTriangle& t, double px, double py, RayHit& h) {
    double e[3];
    if (!inside(t, px, py, e))
        return 0;
    const double sum = e[0] + e[1] + e[2];
    if (!(sum > 0.0) || !std::isfinite(sum))
        return 0;
    const double l0 = e[0] / sum, l1 = e[1] / sum, l2 = e[2] / sum;
    // A value equal at the three vertices is taken as is, so a constant depth or w (an
    // orthographic camera) compares exactly rather than through the rounding of Σ λ_i = 1.
    const double depth = t.constZ ? t.z[0] : l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2];
    if (!(depth >= 0.0 && depth <= 1.0))
        return 2;
    // 1/w is affine in screen space; perspective-correct b_i = (λ_i / w_i) / Σ λ_j / w_j.
    const double q0 = l0 * t.invW[0], q1 = l1 * t.invW[1], q2 = l2 * t.invW[2];
    const double invW = t.constW ? t.invW[0] : q0 + q1 + q2;
    h.hit = true;
    h.face = t.face;
    h.depth = depth;
    h.invW = invW;
    const double sumQ = q0 + q1 + q2;
    h.b[0] = q0 / sumQ;
    h.b[1] = (t.swapped ? q2 : q1) / sumQ;
    h.b[2] = (t.swapped ? q1 : q2) / sumQ;
    return 1;
}

// Nearer: larger 1/w, then smaller depth; equal: keep the earlier (lower face index).
inline bool nearer(const RayHit& a, const RayHit& b) {
    return a.invW > b.invW || (a.invW == b.invW && a.depth < b.depth);
}

void renderRaycast(const Mesh& mesh, Framebuffer& fb, int threads, const FragmentShader& shade) {
    const PixelRect rect = beginScreenDraw("raycast", mesh, fb, shade);
    std::vector<RayTriangle> tris;
    tris.reserve(mesh.triangleCount());
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        RayTriangle t;
        double area2;
        if (!prepare(v, uint32_t(f), t, area2))
            continue;
        t.bounds = t.bounds.intersect(rect);
        if (!t.bounds.empty())
            tris.push_back(t);
    }
    if (rect.empty())
        return;
    // Uniform grid: cell side about the mean bounding-box side, at least 2 px.
    double side = 0.0;
    for (const RayTriangle& t : tris)
        side += std::max(t.bounds.width(), t.bounds.height());
    const int cell =
        tris.empty() ? 64 : std::clamp(int(std::ceil(side / double(tris.size()))), 2, 256);
    const int gx = (rect.width() + cell - 1) / cell, gy = (rect.height() + cell - 1) / cell;
    std::vector<uint64_t> start(size_t(gx) * size_t(gy) + 1, 0);
    for (const RayTriangle& t : tris)
        for (int cy = t.bounds.y0 / cell; cy <= (t.bounds.y1 - 1) / cell; ++cy)
            for (int cx = t.bounds.x0 / cell; cx <= (t.bounds.x1 - 1) / cell; ++cx)
                ++start[size_t(cy) * size_t(gx) + size_t(cx) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<uint32_t> cellTris(start.back());
    {
        std::vector<uint64_t> fill(start.begin(), start.end() - 1);
        for (uint32_t k = 0; k < tris.size(); ++k) {
            const RayTriangle& t = tris[k];
            for (int cy = t.bounds.y0 / cell; cy <= (t.bounds.y1 - 1) / cell; ++cy)
                for (int cx = t.bounds.x0 / cell; cx <= (t.bounds.x1 - 1) / cell; ++cx)
                    cellTris[fill[size_t(cy) * size_t(gx) + size_t(cx)]++] = k;
        }
    }
    const int bandCount = threads == 1 ? 1 : std::min(rect.height(), threads * 8);
    const int rows = (rect.height() + bandCount - 1) / bandCount;
    const std::vector<PixelRect> bands = horizontalBands(rect, rows);
    runBands(bands.size(), threads, [&](size_t bi) {
        const PixelRect& band = bands[bi];
        for (int y = band.y0; y < band.y1; ++y) {
            const size_t rowCell = size_t(y / cell) * size_t(gx);
            for (int x = band.x0; x < band.x1; ++x) {
                const size_t ci = rowCell + size_t(x / cell);
                const double px = x + 0.5, py = y + 0.5;
                RayHit best;
                for (uint64_t k = start[ci]; k < start[ci + 1]; ++k) {
                    const RayTriangle& t = tris[cellTris[k]];
                    if (!t.bounds.contains(x, y))
                        continue;
                    RayHit h;
                    if (hitOf(t, px, py, h) == 1 && (!best.hit || nearer(h, best)))
                        best = h;
                }
                if (!best.hit)
                    continue;
                const size_t i = fb.index(x, y);
                bool overflow = false;
                fb.color[i] = shade(best.face, best.b[0], best.b[1], best.b[2], &overflow);
                fb.depth[i] = best.depth;
                fb.primId[i] = primIdOf(mesh, best.face);
                fb.overflow[i] = overflow ? 1 : 0;
            }
        }
    });
}

} // namespace grid

const Mesh& scene(int id) { return id == 0 ? largeOverlapping() : sphere(id); }

bool sameBytes(const Framebuffer& a, const Framebuffer& b) {
    return std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Vec3f)) == 0 &&
           std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(double)) == 0 &&
           a.primId == b.primId && a.overflow == b.overflow;
}

// Once per scene and thread count: the BVH's frame equals the grid's byte for byte.
bool checked(int id, int threads) {
    static std::map<std::pair<int, int>, bool> done;
    const auto key = std::make_pair(id, threads);
    if (auto it = done.find(key); it != done.end())
        return it->second;
    const Mesh& m = scene(id);
    const FragmentShader shade = defaultFragmentShader(m);
    Framebuffer a(kWidth, kHeight), b(kWidth, kHeight);
    grid::renderRaycast(m, a, threads, shade);
    RaycastSettings s;
    s.threads = threads;
    RaycastCounters c;
    renderRaycast(m, b, s, shade, c);
    return done[key] = sameBytes(a, b);
}

// Args: scene (0 = large overlapping triangles, 6 or 8 = icosphere level), threads.
void BM_RaycastBvh(benchmark::State& state) {
    const int id = int(state.range(0)), threads = int(state.range(1));
    if (!checked(id, threads)) {
        state.SkipWithError("the BVH and the grid give different bytes");
        return;
    }
    const Mesh& m = scene(id);
    const FragmentShader shade = defaultFragmentShader(m);
    Framebuffer fb(kWidth, kHeight);
    RaycastSettings s;
    s.threads = threads;
    RaycastCounters c;
    RaycastTimes t;
    double buildMs = 0, traceMs = 0;
    for (auto _ : state) {
        renderRaycast(m, fb, s, shade, c, &t);
        buildMs += t.buildMs;
        traceMs += t.traceMs;
        benchmark::DoNotOptimize(fb.primId.data());
    }
    const double n = double(state.iterations());
    state.counters["build_ms"] = buildMs / n;
    state.counters["trace_ms"] = traceMs / n;
    state.counters["rays/s"] = traceMs > 0 ? double(c.rays) * n / (traceMs * 1e-3) : 0.0;
    state.counters["triangles"] = double(m.triangleCount());
    state.counters["nodes"] = double(c.nodes);
    state.counters["tests/ray"] = double(c.tests) / double(c.rays);
}

void BM_RaycastGrid(benchmark::State& state) {
    const int id = int(state.range(0)), threads = int(state.range(1));
    const Mesh& m = scene(id);
    const FragmentShader shade = defaultFragmentShader(m);
    Framebuffer fb(kWidth, kHeight);
    for (auto _ : state) {
        grid::renderRaycast(m, fb, threads, shade);
        benchmark::DoNotOptimize(fb.primId.data());
    }
}

#if RF_WITH_EMBREE
// Args: scene, threads, and 0 = Embree's default (medium build, one ray per call) or 1 = its
// fastest here (low-quality build, 4×4 packets).
void BM_RaycastEmbree(benchmark::State& state) {
    const int id = int(state.range(0)), threads = int(state.range(1));
    const Mesh& m = scene(id);
    const FragmentShader shade = defaultFragmentShader(m);
    Framebuffer fb(kWidth, kHeight);
    EmbreeSettings s;
    s.threads = threads;
    s.quality = state.range(2) ? EmbreeQuality::Low : EmbreeQuality::Medium;
    s.packets = state.range(2) != 0;
    EmbreeCounters c;
    RaycastTimes t;
    double buildMs = 0, traceMs = 0;
    for (auto _ : state) {
        renderEmbree(m, fb, s, shade, c, &t);
        buildMs += t.buildMs;
        traceMs += t.traceMs;
        benchmark::DoNotOptimize(fb.primId.data());
    }
    const double n = double(state.iterations());
    state.counters["build_ms"] = buildMs / n;
    state.counters["trace_ms"] = traceMs / n;
    state.counters["rays/s"] = traceMs > 0 ? double(c.rays) * n / (traceMs * 1e-3) : 0.0;
}
#endif

// The ray casters alternate per scene and thread count, so each group is measured under the
// same load.
const bool kRegistered = [] {
    for (int id : {6, 8, 0})
        for (int threads : {1, 2}) {
#if RF_WITH_EMBREE
            for (int config : {0, 1})
                benchmark::RegisterBenchmark(config ? "BM_RaycastEmbreePackets"
                                                    : "BM_RaycastEmbreeDefault",
                                             BM_RaycastEmbree)
                    ->Args({id, threads, config})
                    ->ArgNames({"scene", "threads", "packets"})
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
#endif
            for (auto [name, fn] : {std::pair{"BM_RaycastGrid", &BM_RaycastGrid},
                                    std::pair{"BM_RaycastBvh", &BM_RaycastBvh}})
                benchmark::RegisterBenchmark(name, fn)
                    ->Args({id, threads})
                    ->ArgNames({"scene", "threads"})
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
        }
    return true;
}();

} // namespace
