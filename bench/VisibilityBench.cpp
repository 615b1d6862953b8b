// Triangle kernel and visibility methods at 5k, 80k and 1.3M triangles at 1920×1080: an
// icosphere of level 4, 6 or 8 (5120, 81920, 1310720 triangles) seen in perspective, filling
// most of the frame, back faces kept (so half the triangles are hidden). One thread.
// Counters: triangles/s and pixels/s (covered pixel centres, i.e. fragments, per second).
#include "core/geometry/Procedural.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"
#include "core/visibility/Bsp.h"
#include "core/visibility/Painter.h"
#include "core/visibility/Raycast.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

namespace {

using namespace rf;

constexpr int kWidth = 1920, kHeight = 1080;

// The sphere of `level` in screen space (camera at z = 3 looking down −z, fovy 40°, near 0.5,
// far 20), built once per level.
const Mesh& sphere(int level) {
    static std::map<int, Mesh> cache;
    auto it = cache.find(level);
    if (it != cache.end())
        return it->second;
    const Mesh object = makeIcosphere(level, 1.0);
    Mesh m;
    m.space = Space::Screen;
    const double f = 1.0 / std::tan(20.0 * std::acos(-1.0) / 180.0);
    const double aspect = double(kWidth) / kHeight, n = 0.5, fa = 20.0;
    for (const Vec4& p : object.positions) {
        const Vec3 pc = Vec3(p) - Vec3(0, 0, 3.0);
        const double w = -pc.z;
        const double xn = f / aspect * pc.x / w, yn = f * pc.y / w;
        const double zn = ((fa + n) / (n - fa) * pc.z + 2 * fa * n / (n - fa)) / w;
        m.positions.push_back(Vec4((xn + 1) / 2 * kWidth, (1 - yn) / 2 * kHeight, (zn + 1) / 2, w));
        m.colors.push_back(Vec3(0.5) + 0.5 * Vec3(p));
    }
    m.indices = object.indices;
    return cache.emplace(level, std::move(m)).first->second;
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
            fragments += rasterTriangle(v, rect, rs, [&](int, int, double z, double b0, double,
                                                         double) { sink += z + b0; })
                             .fragments;
        }
        benchmark::DoNotOptimize(sink);
    }
    report(state, m, fragments);
}

void BM_ZBuffer(benchmark::State& state) {
    const Mesh& m = sphere(int(state.range(0)));
    const FragmentShader shade = defaultFragmentShader(m);
    ZBufferCounters c;
    for (auto _ : state) {
        Framebuffer fb(kWidth, kHeight);
        renderZBuffer(m, fb, {}, shade, c);
        benchmark::DoNotOptimize(fb.primId.data());
    }
    report(state, m, c.fragments);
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
BENCHMARK(BM_ZBuffer)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Painter)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Raycast)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMillisecond);
// A convex mesh makes the BSP a chain (each plane has every other triangle on one side):
// O(n²) classifications. 80k triangles take about 40 s; 1.3M would take 256 times that, so
// BSP is measured at 5k and 80k only.
BENCHMARK(BM_Bsp)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

} // namespace
