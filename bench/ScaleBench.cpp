// The painter's algorithm and the BSP tree against triangle count at 1920×1080, one thread:
// icosphere levels 5–8 (20,480 to 1,310,720 triangles, the camera of VisibilityBench, back
// faces kept) and random soups of 10k, 100k and 1M triangles sized so that about 4 cover each
// pixel, each tilted in depth by about its own size (so planes cut neighbours and pairs
// pierce). The painter reports its sort, overlap analysis and draw times and the analysis's
// counters; the BSP its build and draw times, node count, splits and plane tests beside the
// estimate it makes before building. A BSP case the estimate puts over max_plane_tests is
// refused as the node refuses it, and reported with the estimate instead of a time.
#include "bench/BenchSphere.h"
#include "core/Error.h"
#include "core/visibility/Bsp.h"
#include "core/visibility/Painter.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>
#include <string>

namespace {

using namespace rf;

using bench::kHeight;
using bench::kWidth;

// n random triangles of side s with n·s²/2 = 4·W·H (about 4 under each pixel), centre depth
// uniform in [0.1, 0.9], each vertex's depth off the centre's by up to s / H (a tilt of about
// 45° if depth spanned the frame's height). Vertex colours.
const Mesh& soup(int n) {
    static std::map<int, Mesh> cache;
    if (auto it = cache.find(n); it != cache.end())
        return it->second;
    Mesh m;
    m.space = Space::Screen;
    std::mt19937 rng{uint32_t(n)};
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double s = std::sqrt(8.0 * kWidth * kHeight / n), tilt = s / kHeight;
    for (int k = 0; k < n; ++k) {
        const double cx = u(rng) * kWidth, cy = u(rng) * kHeight, z = 0.1 + 0.8 * u(rng);
        const double a = 2 * std::acos(-1.0) * u(rng);
        for (int v = 0; v < 3; ++v) {
            // Corners at angles a, a + 120°, a + 240° on a circle of radius s / √3.
            const double t = a + v * 2.0 * std::acos(-1.0) / 3.0, r = s / std::sqrt(3.0);
            const double d = z + tilt * (2 * u(rng) - 1);
            m.positions.push_back(Vec4(cx + r * std::cos(t), cy + r * std::sin(t), d, 1.0 + d));
            m.colors.push_back(Vec3(u(rng), u(rng), u(rng)));
            m.indices.push_back(uint32_t(3 * k + v));
        }
    }
    return cache.emplace(n, std::move(m)).first->second;
}

// Scene ids: 5..8 an icosphere level, 10, 100, 1000 a soup of that many thousand triangles.
const Mesh& scene(int id) { return id <= 8 ? bench::sphere(id) : soup(id * 1000); }

std::string label(int id) {
    return id <= 8 ? "icosphere level " + std::to_string(id) : "soup " + std::to_string(id) + "k";
}

void BM_PainterScale(benchmark::State& state) {
    const int id = int(state.range(0));
    const Mesh& m = scene(id);
    const FragmentShader shade = defaultFragmentShader(m);
    PainterCounters c;
    PainterTimes t, sum;
    Framebuffer fb(kWidth, kHeight);
    for (auto _ : state) {
        renderPainter(m, fb, {}, shade, c, &t);
        sum.sortMs += t.sortMs;
        sum.analysisMs += t.analysisMs;
        sum.drawMs += t.drawMs;
        benchmark::DoNotOptimize(fb.primId.data());
    }
    const double n = double(state.iterations());
    state.SetLabel(label(id));
    state.counters["triangles"] = double(m.triangleCount());
    state.counters["sort_ms"] = sum.sortMs / n;
    state.counters["analysis_ms"] = sum.analysisMs / n;
    state.counters["draw_ms"] = sum.drawMs / n;
    state.counters["candidate_pairs"] = double(c.candidatePairs);
    state.counters["pair_tests"] = double(c.pairTests);
    state.counters["overlapping"] = double(c.overlappingPairs);
    state.counters["depth_overlap"] = double(c.depthOverlapPairs);
    state.counters["ambiguous"] = double(c.ambiguousPairs);
    state.counters["cyclic"] = double(c.cyclicOverlaps());
    state.counters["capped"] = c.capped ? 1 : 0;
}

// range(1): the splitter, 0 first, 1 fewest_cuts.
void BM_BspScale(benchmark::State& state) {
    const int id = int(state.range(0));
    const Mesh& m = scene(id);
    const FragmentShader shade = defaultFragmentShader(m);
    BspSettings settings;
    settings.splitter = state.range(1) ? BspSplitter::FewestCuts : BspSplitter::First;
    state.SetLabel(label(id) + (state.range(1) ? " fewest_cuts" : " first"));
    BspCounters c;
    BspTimes t, sum;
    Framebuffer fb(kWidth, kHeight);
    for (auto _ : state) {
        try {
            renderBsp(m, fb, settings, shade, c, &t);
        } catch (const InputError& e) {
            state.SkipWithError(e.what());
            break;
        }
        sum.buildMs += t.buildMs;
        sum.drawMs += t.drawMs;
        benchmark::DoNotOptimize(fb.primId.data());
    }
    const double n = double(state.iterations());
    state.counters["triangles"] = double(m.triangleCount());
    state.counters["build_ms"] = n > 0 ? sum.buildMs / n : 0;
    state.counters["draw_ms"] = n > 0 ? sum.drawMs / n : 0;
    state.counters["nodes"] = double(c.nodes);
    state.counters["splits"] = double(c.splits);
    state.counters["pieces"] = double(c.pieces);
    state.counters["depth"] = double(c.maxDepth);
    state.counters["plane_tests"] = double(c.planeTests);
    state.counters["estimate"] = c.estimatedPlaneTests;
    state.counters["ns/test"] = c.planeTests > 0 ? sum.buildMs / n * 1e6 / double(c.planeTests) : 0;
}

// The estimate alone, for the sizes the BSP is refused at.
void BM_BspScaleEstimate(benchmark::State& state) {
    const int id = int(state.range(0));
    const Mesh& m = scene(id);
    std::vector<uint32_t> faces(m.triangleCount());
    for (uint32_t f = 0; f < faces.size(); ++f)
        faces[f] = f;
    BspEstimate e;
    for (auto _ : state)
        e = estimateBsp(m, faces);
    state.SetLabel(label(id));
    state.counters["triangles"] = double(m.triangleCount());
    state.counters["estimate"] = e.planeTests;
    state.counters["nodes"] = e.nodes;
    state.counters["exponent"] = e.exponent;
}

BENCHMARK(BM_PainterScale)
    ->ArgName("scene")
    ->Arg(5)
    ->Arg(6)
    ->Arg(7)
    ->Arg(8)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);
// Level 6 is a chain of 81,920 nodes (about 40 s) whatever the splitter; levels 7 and 8 are
// refused by the estimate. The soups with both splitters.
BENCHMARK(BM_BspScale)
    ->ArgNames({"scene", "fewest_cuts"})
    ->Args({5, 0})
    ->Args({6, 0})
    ->Args({7, 0})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Args({100, 0})
    ->Args({100, 1})
    ->Args({1000, 0})
    ->Args({1000, 1})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BspScaleEstimate)
    ->ArgName("scene")
    ->Arg(5)
    ->Arg(6)
    ->Arg(7)
    ->Arg(8)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond);

} // namespace
