// Triangle kernel and visibility methods at 5k, 80k and 1.3M triangles at 1920×1080: an
// icosphere of level 4, 6 or 8 (5120, 81920, 1310720 triangles) seen in perspective, filling
// most of the frame, back faces kept (so half the triangles are hidden). One thread unless a
// case says otherwise. The z-buffer also draws the scenes the Mesa comparison uses: the level-4
// sphere with back faces culled, a 256×256 grid rotated −60° about x, and 100k small random
// triangles (≈46× overdraw), each with 1 and 2 threads.
// Counters: triangles/s and pixels/s (covered pixel centres, i.e. fragments, per second).
#include "bench/BenchSphere.h"
#include "core/geometry/Procedural.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"
#include "core/visibility/Bsp.h"
#include "core/visibility/Painter.h"
#include "core/visibility/Raycast.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>

namespace {

using namespace rf;

using bench::kHeight;
using bench::kWidth;
using bench::sphere;

// The camera of `sphere` applied to a world-space point: screen x, y, depth, w.
Vec4 toScreen(const Vec3& pWorld) {
    const double f = 1.0 / std::tan(20.0 * std::acos(-1.0) / 180.0);
    const double aspect = double(kWidth) / kHeight, n = 0.5, fa = 20.0;
    const Vec3 pc = pWorld - Vec3(0, 0, 3.0);
    const double w = -pc.z;
    const double xn = f / aspect * pc.x / w, yn = f * pc.y / w;
    const double zn = ((fa + n) / (n - fa) * pc.z + 2 * fa * n / (n - fa)) / w;
    return Vec4((xn + 1) / 2 * kWidth, (1 - yn) / 2 * kHeight, (zn + 1) / 2, w);
}

// A 256×256 grid of side 2.4 rotated −60° about x (tilted away at the top), vertex colours.
const Mesh& grid() {
    static const Mesh m = [] {
        Mesh g;
        g.space = Space::Screen;
        const int n = 256;
        const double a = -60.0 * std::acos(-1.0) / 180.0;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const double x = -1.2 + 2.4 * i / n, y = -1.2 + 2.4 * j / n;
                g.positions.push_back(toScreen(Vec3(x, y * std::cos(a), y * std::sin(a))));
                g.colors.push_back(Vec3(double(i) / n, double(j) / n, 0.5));
            }
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const uint32_t p = uint32_t(j * (n + 1) + i), q = p + 1, r = p + n + 1, t = r + 1;
                g.indices.insert(g.indices.end(), {p, r, t, p, t, q});
            }
        return g;
    }();
    return m;
}

// 100k random triangles of about 1000 pixels each at random depths: ≈46× overdraw at
// 1920×1080 in mesh order (so most fragments pass and are later overdrawn). Face colours.
const Mesh& soup() {
    static const Mesh m = [] {
        Mesh g;
        g.space = Space::Screen;
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const double r = 57.0;
        for (int k = 0; k < 100000; ++k) {
            const double cx = u(rng) * kWidth, cy = u(rng) * kHeight, z = u(rng);
            for (int v = 0; v < 3; ++v) {
                g.positions.push_back(
                    Vec4(cx + (2 * u(rng) - 1) * r, cy + (2 * u(rng) - 1) * r, z, 1.0 + z));
                g.indices.push_back(uint32_t(3 * k + v));
            }
            g.faceColors.push_back(Vec3(u(rng), u(rng), u(rng)));
        }
        return g;
    }();
    return m;
}

void report(benchmark::State& state, const Mesh& m, uint64_t fragments) {
    const double iters = double(state.iterations());
    state.counters["triangles"] = double(m.triangleCount());
    state.counters["triangles/s"] =
        benchmark::Counter(double(m.triangleCount()) * iters, benchmark::Counter::kIsRate);
    state.counters["pixels/s"] =
        benchmark::Counter(double(fragments) * iters, benchmark::Counter::kIsRate);
}

void BM_TriangleKernel(benchmark::State& state) {
    const Mesh& m = sphere(int(state.range(0)));
    const PixelRect rect = PixelRect::ofSize(kWidth, kHeight);
    RasterSettings rs;
    uint64_t fragments = 0;
    for (auto _ : state) {
        fragments = 0;
        double sink = 0;
        for (size_t f = 0; f < m.triangleCount(); ++f) {
            Vec4 v[3];
            for (int k = 0; k < 3; ++k)
                v[k] = m.positions[m.indices[3 * f + k]];
            fragments +=
                rasterTriangle(v, rect, rs, [&](int, int, double z, double b0, double, double) {
                    sink += z + b0;
                }).fragments;
        }
        benchmark::DoNotOptimize(sink);
    }
    report(state, m, fragments);
}

// renderZBuffer into a framebuffer and workspace kept from frame to frame (and case to case),
// cleared as it draws, as the node's pools keep them.
void zbufferCase(benchmark::State& state, const Mesh& m, int threads, bool cull,
                 bool vectorScan = true) {
    const auto shade = defaultSurfaceShading(m);
    ZBufferSettings s;
    s.threads = threads;
    s.cullBackFaces = cull;
    s.vectorScan = vectorScan;
    ZBufferCounters c;
    s.clearTo = Vec3f(0.0f);
    static ZBufferWorkspace workspace;
    static Framebuffer fb(kWidth, kHeight);
    for (auto _ : state) {
        renderZBuffer(m, fb, s, shade, c, workspace);
        benchmark::DoNotOptimize(fb.primId.data());
    }
    report(state, m, c.fragments);
    state.counters["overdraw/px"] = double(c.depthTests) / (double(kWidth) * kHeight);
}

void BM_ZBuffer(benchmark::State& state) {
    zbufferCase(state, sphere(int(state.range(0))), int(state.range(1)), false);
}
void BM_ZBufferCulled(benchmark::State& state) {
    zbufferCase(state, sphere(int(state.range(0))), int(state.range(1)), true);
}
void BM_ZBufferGrid(benchmark::State& state) {
    zbufferCase(state, grid(), int(state.range(0)), false);
}
void BM_ZBufferSoup(benchmark::State& state) {
    zbufferCase(state, soup(), int(state.range(0)), false);
}
// The same with the per-pixel loop instead of the four-pixel spans (same bytes).
void BM_ZBufferSoupPerPixel(benchmark::State& state) {
    zbufferCase(state, soup(), int(state.range(0)), false, false);
}

// Creating and clearing the 1920×1080 framebuffer alone: the fixed cost every frame pays.
void BM_FramebufferClear(benchmark::State& state) {
    for (auto _ : state) {
        Framebuffer fb(kWidth, kHeight);
        benchmark::DoNotOptimize(fb.primId.data());
    }
}

void BM_Painter(benchmark::State& state) {
    const Mesh& m = sphere(int(state.range(0)));
    const FragmentShader shade = defaultFragmentShader(m);
    PainterCounters c;
    for (auto _ : state) {
        Framebuffer fb(kWidth, kHeight);
        renderPainter(m, fb, {}, shade, c);
        benchmark::DoNotOptimize(fb.primId.data());
    }
    report(state, m, c.fragments);
    state.counters["pair_tests"] = double(c.pairTests);
    state.counters["capped"] = c.capped ? 1 : 0;
}

void BM_Raycast(benchmark::State& state) {
    const Mesh& m = sphere(int(state.range(0)));
    const FragmentShader shade = defaultFragmentShader(m);
    RaycastCounters c;
    for (auto _ : state) {
        Framebuffer fb(kWidth, kHeight);
        renderRaycast(m, fb, {}, shade, c);
        benchmark::DoNotOptimize(fb.primId.data());
    }
    // Pixels here are rays cast (every pixel of the frame), the unit of ray casting's work.
    report(state, m, c.rays);
    state.counters["tests/ray"] = double(c.tests) / double(c.rays);
}

void BM_Bsp(benchmark::State& state) {
    const Mesh& m = sphere(int(state.range(0)));
    const FragmentShader shade = defaultFragmentShader(m);
    BspCounters c;
    for (auto _ : state) {
        Framebuffer fb(kWidth, kHeight);
        renderBsp(m, fb, {}, shade, c);
        benchmark::DoNotOptimize(fb.primId.data());
    }
    report(state, m, c.fragments);
    state.counters["splits"] = double(c.splits);
    state.counters["depth"] = double(c.maxDepth);
}

// Levels 4, 6, 8: 5120, 81920 and 1310720 triangles.
BENCHMARK(BM_TriangleKernel)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZBuffer)
    ->ArgsProduct({{4, 6, 8}, {1, 2}})
    ->ArgNames({"level", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ZBufferCulled)
    ->ArgsProduct({{4, 6, 8}, {1, 2}})
    ->ArgNames({"level", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ZBufferGrid)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ZBufferSoup)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ZBufferSoupPerPixel)
    ->ArgName("threads")
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_FramebufferClear)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Painter)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Raycast)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
// A convex mesh makes the BSP a chain (each plane has every other triangle on one side):
// O(n²) classifications. 80k triangles take about 40 s; 1.3M would take 256 times that, so
// BSP is measured at 5k and 80k only.
BENCHMARK(BM_Bsp)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

} // namespace
