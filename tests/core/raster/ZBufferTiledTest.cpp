// Tiled z-buffer against the per-band reference scan (one setupTriangle + rasterTriangle per
// triangle and band, shading every passing fragment): the same framebuffer bytes and counters
// on randomized scenes — slivers, huge and offscreen triangles, the wide 128-bit path, shared
// edges, existing depth, scissor, culling, every depth format and compare, every shading
// kind — and the same bytes for 1, 2 and 4 threads.
#include "core/raster/ZBuffer.h"

#include "ZBufferReference.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>

namespace rf {
namespace {

enum class SceneKind { Soup, Overdraw, Slivers, Huge, SharedEdges, Sphere, Grid, DenseSphere };

const char* sceneName(SceneKind k) {
    switch (k) {
    case SceneKind::Soup: return "soup";
    case SceneKind::Overdraw: return "overdraw";
    case SceneKind::Slivers: return "slivers";
    case SceneKind::Huge: return "huge";
    case SceneKind::SharedEdges: return "shared_edges";
    case SceneKind::Sphere: return "sphere";
    case SceneKind::Grid: return "grid";
    case SceneKind::DenseSphere: return "dense_sphere";
    }
    return "?";
}

// A screen-space scene of `kind` for a w × h framebuffer, with vertex and face colours.
Mesh makeScene(SceneKind kind, int w, int h, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Mesh m;
    m.space = Space::Screen;
    auto vertex = [&](double x, double y, double z, double wc) {
        m.positions.push_back(Vec4(x, y, z, wc));
        m.colors.push_back(Vec3(u(rng), u(rng), u(rng)));
        return uint32_t(m.positions.size() - 1);
    };
    auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
        m.indices.insert(m.indices.end(), {a, b, c});
    };
    switch (kind) {
    case SceneKind::Soup:
        for (int i = 0; i < 300; ++i) {
            const double cx = (u(rng) * 1.4 - 0.2) * w, cy = (u(rng) * 1.4 - 0.2) * h;
            const double r = u(rng) < 0.1 ? 0.8 * w : 2 + u(rng) * 20;
            uint32_t v[3];
            for (uint32_t& k : v)
                k = vertex(cx + (u(rng) - 0.5) * 2 * r, cy + (u(rng) - 0.5) * 2 * r,
                           u(rng) * 1.2 - 0.1, 0.5 + u(rng) * 3);
            tri(v[0], v[1], v[2]);
        }
        break;
    case SceneKind::Overdraw:
        // Many layers of triangles inside the depth range: blocks where nothing can pass.
        for (int i = 0; i < 400; ++i) {
            const double cx = u(rng) * w, cy = u(rng) * h, r = 10 + u(rng) * 40;
            const double z = 0.05 + 0.9 * u(rng), slope = (u(rng) - 0.5) * 0.04;
            uint32_t v[3];
            for (uint32_t& k : v)
                k = vertex(cx + (u(rng) - 0.5) * 2 * r, cy + (u(rng) - 0.5) * 2 * r,
                           z + slope * (u(rng) - 0.5), 1 + z);
            tri(v[0], v[1], v[2]);
        }
        break;
    case SceneKind::Slivers:
        for (int i = 0; i < 200; ++i) {
            const double x0 = u(rng) * w, y0 = u(rng) * h;
            const double x1 = u(rng) * w, y1 = u(rng) * h;
            const double t = u(rng), off = (u(rng) - 0.5) * 0.02;
            const uint32_t a = vertex(x0, y0, u(rng), 1 + u(rng));
            const uint32_t b = vertex(x1, y1, u(rng), 1 + u(rng));
            const uint32_t c =
                vertex(x0 + t * (x1 - x0) + off, y0 + t * (y1 - y0) - off, u(rng), 1 + u(rng));
            tri(a, b, c);
        }
        break;
    case SceneKind::Huge:
        // Beyond rasterFastLimit(8) ≈ 2.1e6 px: the 128-bit edge functions; some miss the rect.
        for (int i = 0; i < 40; ++i) {
            const double big = u(rng) < 0.5 ? 3e6 : 4e8;
            uint32_t v[3];
            for (uint32_t& k : v)
                k = vertex((u(rng) - 0.5) * 2 * big, (u(rng) - 0.5) * 2 * big, u(rng),
                           0.5 + u(rng));
            tri(v[0], v[1], v[2]);
            const uint32_t a = vertex(u(rng) * w, u(rng) * h, u(rng), 1.0);
            const uint32_t b = vertex(-5e6, u(rng) * h, u(rng), 2.0);
            const uint32_t c = vertex(u(rng) * w, 7e6, u(rng), 1.5);
            tri(a, b, c);
        }
        break;
    case SceneKind::SharedEdges: {
        // A fan and a lattice whose vertices sit on pixel centres and half pixels: edges
        // through centres, where the top-left rule decides.
        const int n = 9;
        std::vector<uint32_t> grid;
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                grid.push_back(vertex(0.5 + i * (w - 1.0) / n, 0.5 + j * (h - 1.0) / n,
                                      0.2 + 0.6 * u(rng), 1 + u(rng)));
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const uint32_t a = grid[size_t(j * (n + 1) + i)], b = a + 1;
                const uint32_t c = a + uint32_t(n + 1), d = c + 1;
                tri(a, c, d);
                tri(a, d, b);
            }
        const uint32_t centre = vertex(w / 2.0, h / 2.0, 0.1, 1.0);
        for (int k = 0; k < 24; ++k) {
            const double a0 = k * 2 * std::acos(-1.0) / 24, a1 = (k + 1) * 2 * std::acos(-1.0) / 24;
            const uint32_t p = vertex(w / 2.0 + std::round(30 * std::cos(a0)) + 0.5,
                                      h / 2.0 + std::round(30 * std::sin(a0)), 0.15, 1.0);
            const uint32_t q = vertex(w / 2.0 + std::round(30 * std::cos(a1)) + 0.5,
                                      h / 2.0 + std::round(30 * std::sin(a1)), 0.15, 1.0);
            tri(centre, p, q);
        }
        break;
    }
    case SceneKind::Sphere:
    case SceneKind::DenseSphere: {
        // The dense one has so many setups per band of tiles that each tile is resolved
        // right after it is drawn.
        const Mesh s = makeIcosphere(kind == SceneKind::DenseSphere ? 6 : 3, 1.0);
        for (const Vec4& p : s.positions) {
            const double wc = 3.0 - p.z;
            vertex(w / 2.0 + 0.45 * h * p.x / wc * 3, h / 2.0 - 0.45 * h * p.y / wc * 3,
                   0.5 + 0.2 * p.z, wc);
        }
        m.indices = s.indices;
        break;
    }
    case SceneKind::Grid: {
        // A 24 × 24 grid rotated −60° about x, in perspective.
        const int n = 24;
        const double c = std::cos(-60.0 * std::acos(-1.0) / 180),
                     sn = std::sin(-60.0 * std::acos(-1.0) / 180);
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const double x = -1 + 2.0 * i / n, y0 = -1 + 2.0 * j / n;
                const double y = y0 * c, z = y0 * sn;
                const double wc = 2.5 - z;
                vertex(w / 2.0 + 0.8 * w * x / wc, h / 2.0 - 0.8 * h * y / wc, 0.3 + 0.2 * z, wc);
            }
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1;
                const uint32_t cc = a + uint32_t(n + 1), d = cc + 1;
                tri(a, cc, d);
                tri(a, d, b);
            }
        break;
    }
    }
    for (size_t f = 0; f < m.triangleCount(); ++f)
        m.faceColors.push_back(Vec3(u(rng), u(rng), u(rng)));
    if (seed % 2 == 0)
        for (size_t f = 0; f < m.triangleCount(); ++f)
            m.faceIds.push_back(uint32_t(1000 + 3 * f));
    return m;
}

// A framebuffer with a background and, in a few places, depth already written (including
// values encodeDepth clamps: −0, beyond 1, NaN).
Framebuffer startFramebuffer(int w, int h, uint32_t seed, bool depthField = false) {
    Framebuffer fb(w, h, Vec3f(0.1f, 0.2f, 0.3f));
    // For the tests other than less/lequal a cleared (far) buffer passes almost nothing: start
    // from depths across [0.2, 0.8] instead.
    if (depthField)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                fb.depth[fb.index(x, y)] = 0.5 + 0.3 * std::sin(0.05 * x + 0.08 * y);
    std::mt19937 rng(seed * 7 + 1);
    std::uniform_int_distribution<size_t> pick(0, fb.depth.size() - 1);
    const double special[] = {0.25, 0.5, 0.75, -0.0, 2.0, std::nan(""), 0.0, 1e-9};
    for (int k = 0; k < 200; ++k)
        fb.depth[pick(rng)] = special[k % 8];
    return fb;
}

// A custom shader whose colour and overflow depend on the face and every weight.
Vec3f customShade(size_t face, double b0, double b1, double b2, bool* overflow) {
    *overflow = b0 > 0.5;
    return Vec3f(float(b0), float(b1 * 0.5 + 0.25 * double(face % 3)), float(b2));
}

void expectSameBytes(const Framebuffer& a, const Framebuffer& b, const std::string& what) {
    ASSERT_EQ(a.color.size(), b.color.size()) << what;
    EXPECT_EQ(std::memcmp(a.color.data(), b.color.data(), a.color.size() * sizeof(Vec3f)), 0)
        << what << ": colour";
    EXPECT_EQ(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(double)), 0)
        << what << ": depth";
    EXPECT_EQ(a.primId, b.primId) << what << ": ids";
    EXPECT_EQ(a.overflow, b.overflow) << what << ": overflow";
}

void expectSameCounters(const ZBufferCounters& a, const ZBufferCounters& b,
                        const std::string& what) {
    EXPECT_EQ(a.trianglesIn, b.trianglesIn) << what;
    EXPECT_EQ(a.culled, b.culled) << what;
    EXPECT_EQ(a.degenerate, b.degenerate) << what;
    EXPECT_EQ(a.offscreen, b.offscreen) << what;
    EXPECT_EQ(a.rasterized, b.rasterized) << what;
    EXPECT_EQ(a.fragments, b.fragments) << what;
    EXPECT_EQ(a.depthClipped, b.depthClipped) << what;
    EXPECT_EQ(a.depthTests, b.depthTests) << what;
    EXPECT_EQ(a.depthPassed, b.depthPassed) << what;
    EXPECT_EQ(a.overdraw, b.overdraw) << what;
}

struct Variant {
    DepthFormat format;
    DepthCompare compare;
    bool depthWrite = true;
};

class ZBufferTiled : public ::testing::TestWithParam<Variant> {};

TEST_P(ZBufferTiled, SameBytesAndCountersAsTheReferenceScan) {
    const Variant v = GetParam();
    const int w = 203, h = 141; // several 64-pixel tiles, partial ones at the right and bottom
    uint32_t seed = 1;
    uint64_t totalPassed = 0, totalFailed = 0;
    for (SceneKind kind :
         {SceneKind::Soup, SceneKind::Overdraw, SceneKind::Slivers, SceneKind::Huge,
          SceneKind::SharedEdges, SceneKind::Sphere, SceneKind::Grid}) {
        for (int option = 0; option < 4; ++option, ++seed) {
            Mesh m = makeScene(kind, w, h, seed);
            // Vertex colours, then face colours, then white, then the custom shader.
            if (option == 0)
                m.faceColors.clear();
            if (option == 2) {
                m.faceColors.clear();
                m.colors.clear();
            }
            if (option == 1) {
                // Polygon offset on every other triangle, pushed back or pulled forward.
                Material back, front;
                back.offsetFactor = 1.5;
                back.offsetUnits = 3.0;
                front.offsetFactor = -0.5;
                front.offsetUnits = -40.0;
                m.materials = {Material{}, back, front};
                m.faceMaterials.resize(m.triangleCount());
                for (size_t f = 0; f < m.triangleCount(); ++f)
                    m.faceMaterials[f] = uint32_t(f % 3);
            }
            ZBufferSettings s;
            s.format = v.format;
            s.compare = v.compare;
            s.depthWrite = v.depthWrite;
            s.cullBackFaces = option % 2 == 1;
            s.frontFace = seed % 3 == 0 ? Winding::Clockwise : Winding::CounterClockwise;
            s.raster.subpixelBits = option == 3 ? 4 : 8;
            s.raster.perspectiveCorrect = option != 2;
            s.raster.fillRule = option == 2 ? FillRule::OpenGL : FillRule::TopLeft;
            if (option == 1)
                s.raster.scissor = PixelRect{17, 9, 190, 130};
            if (option == 2)
                s.raster.scissor = PixelRect{-20, 70, 100, 500};
            const FragmentShader refShade =
                option == 3 ? FragmentShader(customShade) : defaultFragmentShader(m);
            const SurfaceShading shading = [&] {
                if (option != 3)
                    return defaultSurfaceShading(m);
                SurfaceShading c;
                c.kind = SurfaceShading::Kind::Custom;
                c.mesh = &m;
                c.custom = customShade;
                return c;
            }();
            const bool field =
                v.compare != DepthCompare::Less && v.compare != DepthCompare::LessEqual;
            Framebuffer ref = startFramebuffer(w, h, seed, field);
            ZBufferCounters refC;
            s.threads = 1;
            testing::renderZBufferReference(m, ref, s, refShade, refC);
            totalPassed += refC.depthPassed;
            totalFailed += refC.depthTests - refC.depthPassed;
            for (int run = 0; run < 5; ++run) {
                // 1, 2, 4 threads with the widest lanes (the AVX-512 block scan and resolve),
                // 2 with four lanes (AVX2: the span scan), then 2 with the per-pixel loops.
                const int threads = run < 3 ? 1 << run : 2;
                s.vectorScan = run < 4;
                s.lanes = run == 3 ? 4 : 8;
                const std::string what = std::string(sceneName(kind)) + " option " +
                                         std::to_string(option) + ", " + std::to_string(threads) +
                                         " threads" +
                                         (!s.vectorScan  ? ", per-pixel scan"
                                          : s.lanes == 4 ? ", four lanes"
                                                         : "");
                s.threads = threads;
                Framebuffer fb = startFramebuffer(w, h, seed, field);
                ZBufferCounters c;
                renderZBuffer(m, fb, s, shading, c);
                expectSameBytes(fb, ref, what);
                expectSameCounters(c, refC, what);
                // Shading is deferred: once per pixel written, never more than passed.
                Framebuffer before = startFramebuffer(w, h, seed, field);
                uint64_t written = 0;
                for (size_t i = 0; i < fb.primId.size(); ++i)
                    written += fb.primId[i] != before.primId[i] ? 1 : 0;
                EXPECT_EQ(c.shaded, written) << what;
                EXPECT_LE(c.shaded, c.depthPassed) << what;
                // The std::function overload gives the same bytes.
                Framebuffer fb2 = startFramebuffer(w, h, seed, field);
                ZBufferCounters c2;
                renderZBuffer(m, fb2, s, refShade, c2);
                expectSameBytes(fb2, ref, what + " (FragmentShader)");
                if (::testing::Test::HasFailure())
                    return;
            }
            // Clearing inside the kernel (clearTo) gives the bytes of drawing into a new
            // framebuffer of that background, whatever the framebuffer held before.
            const Vec3f background(0.3f, 0.2f, 0.1f);
            Framebuffer clearedRef(w, h, background);
            ZBufferCounters clearedRefC;
            s.threads = 1;
            testing::renderZBufferReference(m, clearedRef, s, refShade, clearedRefC);
            for (int run = 0; run < 3; ++run) {
                s.threads = run == 0 ? 1 : 2;
                s.vectorScan = run < 2;
                s.clearTo = background;
                const std::string what = std::string(sceneName(kind)) + " option " +
                                         std::to_string(option) + ", clearTo, " +
                                         std::to_string(s.threads) + " threads" +
                                         (s.vectorScan ? "" : ", per-pixel scan");
                Framebuffer fb = startFramebuffer(w, h, seed);
                fb.overflow.assign(fb.overflow.size(), 1);
                if (run == 2) { // only the size is needed
                    fb.color.clear();
                    fb.depth.clear();
                }
                ZBufferCounters c;
                renderZBuffer(m, fb, s, shading, c);
                expectSameBytes(fb, clearedRef, what);
                expectSameCounters(c, clearedRefC, what);
                s.clearTo.reset();
                if (::testing::Test::HasFailure())
                    return;
            }
        }
    }
    // The scenes do exercise the test: fragments pass and fail, except for never and always.
    // Exact equality of a random fragment's stored depth with the buffer's is rare, so equal
    // may pass nothing and notequal fail nothing here (EqualSecondPass… covers them).
    if (v.compare == DepthCompare::Never) {
        EXPECT_EQ(totalPassed, 0u);
    } else if (v.compare != DepthCompare::Equal) {
        EXPECT_GT(totalPassed, 0u);
    }
    if (v.compare == DepthCompare::Always) {
        EXPECT_EQ(totalFailed, 0u);
    } else if (v.compare != DepthCompare::NotEqual) {
        EXPECT_GT(totalFailed, 0u);
    }
}

INSTANTIATE_TEST_SUITE_P(
    FormatsAndCompares, ZBufferTiled,
    ::testing::Values(Variant{DepthFormat::Unorm16, DepthCompare::Less},
                      Variant{DepthFormat::Unorm16, DepthCompare::LessEqual},
                      Variant{DepthFormat::Unorm24, DepthCompare::Less},
                      Variant{DepthFormat::Unorm24, DepthCompare::LessEqual},
                      Variant{DepthFormat::Float32, DepthCompare::Less},
                      Variant{DepthFormat::Float32, DepthCompare::LessEqual},
                      Variant{DepthFormat::Float32Reversed, DepthCompare::Less},
                      Variant{DepthFormat::Float32Reversed, DepthCompare::LessEqual},
                      // The other tests of glDepthFunc, and depth writes off.
                      Variant{DepthFormat::Unorm24, DepthCompare::Never},
                      Variant{DepthFormat::Unorm24, DepthCompare::Equal},
                      Variant{DepthFormat::Unorm24, DepthCompare::Greater},
                      Variant{DepthFormat::Unorm24, DepthCompare::NotEqual},
                      Variant{DepthFormat::Float32Reversed, DepthCompare::GreaterEqual},
                      Variant{DepthFormat::Float32Reversed, DepthCompare::Always},
                      Variant{DepthFormat::Float32, DepthCompare::Greater},
                      Variant{DepthFormat::Unorm16, DepthCompare::Equal},
                      Variant{DepthFormat::Unorm24, DepthCompare::Less, false},
                      Variant{DepthFormat::Float32Reversed, DepthCompare::LessEqual, false},
                      Variant{DepthFormat::Float32, DepthCompare::Always, false},
                      // The lecture's decimal depth (three digits by default).
                      Variant{DepthFormat::Decimal, DepthCompare::Less},
                      Variant{DepthFormat::Decimal, DepthCompare::LessEqual}),
    [](const ::testing::TestParamInfo<Variant>& p) {
        return std::string(depthFormatName(p.param.format)) + "_" +
               depthCompareName(p.param.compare) + (p.param.depthWrite ? "" : "_nowrite");
    });

// The classic second pass: draw with less, then draw the same mesh again with equal and depth
// writes off in another colour: exactly the pixels the first pass left visible are recoloured
// (the same fragments give the same stored depth), the depth plane is untouched, and no
// hidden fragment shows through.
TEST(ZBufferTiledCompare, EqualSecondPassRecoloursExactlyTheVisibleSurface) {
    const int w = 203, h = 141;
    for (DepthFormat format : {DepthFormat::Unorm24, DepthFormat::Float32Reversed}) {
        Mesh m = makeScene(SceneKind::Overdraw, w, h, 9);
        m.faceColors.clear();
        ZBufferSettings s;
        s.format = format;
        s.threads = 2;
        Framebuffer fb(w, h);
        ZBufferCounters first;
        renderZBuffer(m, fb, s, defaultSurfaceShading(m), first);
        const Framebuffer afterFirst = fb;
        Mesh second = m;
        second.colors = std::vector<Vec3>(m.vertexCount(), Vec3(1.0, 0.0, 1.0));
        s.compare = DepthCompare::Equal;
        s.depthWrite = false;
        ZBufferCounters again;
        renderZBuffer(second, fb, s, defaultSurfaceShading(second), again);
        size_t recoloured = 0;
        for (size_t i = 0; i < fb.primId.size(); ++i) {
            ASSERT_EQ(fb.depth[i], afterFirst.depth[i]);
            if (afterFirst.primId[i] < 0) {
                EXPECT_EQ(fb.primId[i], -1);
                continue;
            }
            // Some other fragment may tie the winner's stored depth exactly; the id is then
            // the last tying triangle's, the colour the second pass's.
            EXPECT_EQ(fb.color[i], Vec3f(1.0f, 0.0f, 1.0f)) << "pixel " << i;
            ++recoloured;
        }
        EXPECT_GT(recoloured, size_t(w * h / 4));
        EXPECT_EQ(again.shaded, recoloured);
    }
}

// Two coplanar quads triangulated along different diagonals: their depths agree only up to
// rounding, so with `less` the second shows through the first in a speckle (z-fighting).
// Pushing the first back with polygon offset (units alone and slope alone) lets the second
// win every pixel of the overlap.
TEST(ZBufferTiledOffset, PolygonOffsetCuresCoplanarZFighting) {
    const int w = 160, h = 120;
    for (DepthFormat format :
         {DepthFormat::Unorm24, DepthFormat::Float32, DepthFormat::Float32Reversed}) {
        Mesh m;
        m.space = Space::Screen;
        const auto depth = [](double x, double y) { return 0.31 + 0.0011 * x + 0.0027 * y; };
        const double xs[2] = {10.3, 150.7}, ys[2] = {8.1, 111.9};
        for (int quad = 0; quad < 2; ++quad)
            for (int k = 0; k < 4; ++k) {
                const double x = xs[k & 1], y = ys[k >> 1];
                m.positions.push_back(Vec4(x, y, depth(x, y), 1.0));
            }
        // Quad 0 along the diagonal 0–3, quad 1 along 1–2 (vertices 4..7).
        m.indices = {0, 1, 3, 0, 3, 2, 5, 7, 6, 5, 6, 4};
        m.faceColors =
            std::vector<Vec3>{Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 1)};
        m.materials = {Material{}, Material{}};
        m.faceMaterials = std::vector<uint32_t>{0, 0, 1, 1};
        ZBufferSettings s;
        s.format = format;
        s.threads = 2;
        const auto firstQuadPixels = [&](const Mesh& mesh) {
            Framebuffer fb(w, h);
            ZBufferCounters c;
            renderZBuffer(mesh, fb, s, defaultSurfaceShading(mesh), c);
            size_t first = 0, covered = 0;
            for (int32_t id : fb.primId) {
                covered += id >= 0;
                first += id == 0 || id == 1;
            }
            EXPECT_GT(covered, size_t(w * h / 2));
            return first;
        };
        const std::string name = depthFormatName(format);
        EXPECT_GT(firstQuadPixels(m), 100u) << name << ": no z-fighting to cure";
        Mesh units = m;
        units.materials[0].offsetUnits = 2.0;
        EXPECT_EQ(firstQuadPixels(units), 0u) << name << ", units";
        Mesh slope = m;
        slope.materials[0].offsetFactor = 1.0; // 1 × the slope: about one pixel's depth change
        EXPECT_EQ(firstQuadPixels(slope), 0u) << name << ", factor";
    }
}

// Full-size scenes as the benchmark draws them: 1, 2 and 4 threads give the same bytes, and
// the same bytes as the reference.
TEST(ZBufferTiledThreads, LargeFramesSameBytesForOneTwoFourThreads) {
    const int w = 640, h = 360;
    for (SceneKind kind : {SceneKind::Sphere, SceneKind::Overdraw, SceneKind::Soup, SceneKind::Grid,
                           SceneKind::DenseSphere}) {
        const Mesh m = makeScene(kind, w, h, 11);
        ZBufferSettings s;
        Framebuffer ref(w, h);
        ZBufferCounters refC;
        testing::renderZBufferReference(m, ref, s, defaultFragmentShader(m), refC);
        for (int threads : {1, 2, 4}) {
            s.threads = threads;
            Framebuffer fb(w, h);
            ZBufferCounters c;
            renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
            const std::string what =
                std::string(sceneName(kind)) + ", " + std::to_string(threads) + " threads";
            expectSameBytes(fb, ref, what);
            expectSameCounters(c, refC, what);
        }
    }
}

// Errors name the first bad triangle whatever the thread count (setup runs in chunks).
TEST(ZBufferTiledThreads, FirstBadTriangleIsReportedForEveryThreadCount) {
    Mesh m = makeScene(SceneKind::Soup, 64, 64, 3);
    while (m.triangleCount() < 20000) {
        const size_t n = m.indices.size();
        for (size_t i = 0; i < n && m.triangleCount() < 20000; ++i)
            m.indices.push_back(m.indices[i]);
    }
    m.faceColors.clear();
    m.faceIds.clear();
    m.positions.push_back(Vec4(1, 1, 0.5, -1.0)); // w < 0
    const uint32_t bad = uint32_t(m.positions.size() - 1);
    m.colors.push_back(Vec3(1.0));
    for (size_t f : {size_t(15000), size_t(17000)})
        m.indices[3 * f + 1] = bad;
    std::string expected;
    try {
        Framebuffer fb(64, 64);
        ZBufferCounters c;
        ZBufferSettings s;
        testing::renderZBufferReference(m, fb, s, defaultFragmentShader(m), c);
    } catch (const InputError& e) {
        expected = e.what();
    }
    ASSERT_NE(expected.find("triangle 15000"), std::string::npos) << expected;
    for (int threads : {1, 2, 4, 7}) {
        ZBufferSettings s;
        s.threads = threads;
        Framebuffer fb(64, 64);
        ZBufferCounters c;
        try {
            renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
            ADD_FAILURE() << "no error with " << threads << " threads";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()), expected) << threads << " threads";
        }
    }
}

// A framebuffer drawn into and cleared again holds the bytes of a new one, for any thread
// count; rendering into it gives the bytes of rendering into a new one.
TEST(ZBufferTiledClear, ClearedFramebufferEqualsANewOne) {
    const int w = 150, h = 130;
    const Vec3f background(0.06f, 0.06f, 0.08f);
    const Mesh m = makeScene(SceneKind::Overdraw, w, h, 5);
    for (int threads : {1, 2, 4}) {
        Framebuffer fb(w, h, background);
        ZBufferCounters c;
        ZBufferSettings s;
        s.threads = threads;
        renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
        fb.overflow.assign(fb.overflow.size(), 1);
        clearFramebuffer(fb, background, threads);
        const Framebuffer fresh(w, h, background);
        expectSameBytes(fb, fresh, std::to_string(threads) + " threads, cleared");
        renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
        Framebuffer ref(w, h, background);
        renderZBuffer(m, ref, s, defaultSurfaceShading(m), c);
        expectSameBytes(fb, ref, std::to_string(threads) + " threads, redrawn");
    }
}

// Frames drawn one after another into one framebuffer with a ZBufferClearRecord (the rows
// that stayed cleared are not cleared again) give, frame by frame, the bytes and counters of
// drawing into a new framebuffer: across scenes that cover different pixels, a frame with no
// triangles, a change of background, the G-buffer on and off, a custom shader's overflow, a
// scissor and a frame that fails.
TEST(ZBufferTiledClear, RecordedFramesEqualFreshOnes) {
    const int w = 203, h = 141;
    const Vec3f a(0.1f, 0.2f, 0.3f), b(0.5f, 0.4f, 0.3f);
    struct Frame {
        SceneKind kind;
        uint32_t seed;
        Vec3f background;
        bool gbuffer = false;
        bool custom = false;
        bool scissor = false;
        bool empty = false;
        bool bad = false;
    };
    const Frame frames[] = {
        {SceneKind::Sphere, 1, a},
        {SceneKind::Soup, 2, a},
        {SceneKind::Sphere, 3, a},
        {SceneKind::Sphere, 3, a, false, false, false, true}, // no triangles
        {SceneKind::Grid, 4, a},
        {SceneKind::Grid, 4, b},
        {SceneKind::Sphere, 5, b, true},
        {SceneKind::Overdraw, 6, b, true, true},
        {SceneKind::Sphere, 7, b},
        {SceneKind::Soup, 8, b, false, false, true}, // scissor: the record is not used
        {SceneKind::Sphere, 9, b},
        {SceneKind::Soup, 10, b, false, false, false, false, true}, // fails
        {SceneKind::Sphere, 11, b},
        {SceneKind::Sphere, 11, b},
    };
    for (int threads : {1, 2}) {
        Framebuffer fb(w, h, a);
        ZBufferClearRecord record;
        for (size_t i = 0; i < std::size(frames); ++i) {
            const Frame& fr = frames[i];
            Mesh m = makeScene(fr.kind, w, h, fr.seed);
            if (fr.empty)
                m = Mesh{};
            if (fr.bad)
                m.positions[m.indices[3 * (m.triangleCount() / 2)]].x = std::nan("");
            ZBufferSettings s;
            s.threads = threads;
            s.clearTo = fr.background;
            s.gbuffer = fr.gbuffer;
            s.cullBackFaces = fr.kind == SceneKind::Sphere;
            if (fr.scissor)
                s.raster.scissor = PixelRect{17, 9, 190, 130};
            SurfaceShading shading = defaultSurfaceShading(m);
            if (fr.custom) {
                shading.kind = SurfaceShading::Kind::Custom;
                shading.mesh = &m;
                shading.custom = customShade;
            }
            const std::string what =
                "frame " + std::to_string(i) + ", " + std::to_string(threads) + " threads";
            ZBufferCounters c, freshC;
            Framebuffer fresh = startFramebuffer(w, h, fr.seed);
            if (fr.bad) {
                s.clearRecord = &record;
                EXPECT_THROW(renderZBuffer(m, fb, s, shading, c), InputError) << what;
                EXPECT_EQ(record.width, -1) << what << ": a failed frame leaves nothing known";
                continue;
            }
            renderZBuffer(m, fresh, s, shading, freshC);
            s.clearRecord = &record;
            renderZBuffer(m, fb, s, shading, c);
            expectSameBytes(fb, fresh, what);
            EXPECT_EQ(fb.triangle, fresh.triangle) << what << ": G-buffer";
            expectSameCounters(c, freshC, what);
            EXPECT_EQ(record.width, fr.scissor ? -1 : w) << what;
            if (::testing::Test::HasFailure())
                return;
        }
    }
}

// A frame that leaves out planes (ZBufferSettings::planes) writes the full frame's colour,
// the planes it keeps and its counters, and empties the others. Frames drawn one after another
// into one framebuffer with a record, with every set of planes in turn, equal fresh ones.
TEST(ZBufferTiledClear, PlanesLeftOutAreEmptyAndTheRestIsTheFullFrame) {
    const int w = 203, h = 141;
    const Vec3f background(0.1f, 0.2f, 0.3f);
    for (int threads : {1, 2}) {
        Framebuffer fb(w, h, background);
        ZBufferClearRecord record;
        for (int i = 0; i < 24; ++i) {
            const int mask = (i * 5) % 8; // every set of planes, three times, in changing order
            const ZBufferPlanes planes{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
            const SceneKind kind = i % 3 == 0   ? SceneKind::Sphere
                                   : i % 3 == 1 ? SceneKind::Soup
                                                : SceneKind::Overdraw;
            Mesh m = makeScene(kind, w, h, uint32_t(1 + i / 2));
            SurfaceShading shading = defaultSurfaceShading(m);
            if (i % 4 == 3) {
                shading.kind = SurfaceShading::Kind::Custom;
                shading.mesh = &m;
                shading.custom = customShade;
            }
            ZBufferSettings s;
            s.threads = threads;
            s.clearTo = background;
            s.cullBackFaces = kind == SceneKind::Sphere;
            Framebuffer full = startFramebuffer(w, h, 1);
            ZBufferCounters fullC, c;
            renderZBuffer(m, full, s, shading, fullC);
            s.planes = planes;
            s.clearRecord = &record;
            renderZBuffer(m, fb, s, shading, c);
            const std::string what = "frame " + std::to_string(i) + ", planes " +
                                     std::to_string(mask) + ", " + std::to_string(threads) +
                                     " threads";
            ASSERT_EQ(fb.color.size(), full.color.size()) << what;
            EXPECT_EQ(std::memcmp(fb.color.data(), full.color.data(), fb.color.size() * 12), 0)
                << what << ": colour";
            if (planes.depth) {
                EXPECT_EQ(std::memcmp(fb.depth.data(), full.depth.data(),
                                      full.depth.size() * sizeof(double)),
                          0)
                    << what << ": depth";
            }
            EXPECT_EQ(fb.depth.size(), planes.depth ? full.depth.size() : 0) << what;
            EXPECT_EQ(fb.primId, planes.primId ? full.primId : std::vector<int32_t>{}) << what;
            EXPECT_EQ(fb.overflow, planes.overflow ? full.overflow : std::vector<uint8_t>{})
                << what;
            expectSameCounters(c, fullC, what);
            if (::testing::Test::HasFailure())
                return;
        }
    }
    // Without clearing, the frame would start from the planes it leaves out.
    const Mesh m = makeScene(SceneKind::Sphere, w, h, 1);
    Framebuffer fb(w, h, background);
    ZBufferSettings s;
    s.planes.overflow = false;
    ZBufferCounters c;
    EXPECT_THROW(renderZBuffer(m, fb, s, defaultSurfaceShading(m), c), InputError);
}

// The record is what lets a frame skip the rows that stayed cleared: a pixel changed behind
// its back in such a row keeps the change (which is why only the node's pool, which hands out
// framebuffers no one else holds, passes one), and without the record it is cleared.
TEST(ZBufferTiledClear, RecordSkipsRowsThatStayedCleared) {
    const int w = 203, h = 141;
    const Vec3f background(0.1f, 0.2f, 0.3f), poked(0.9f, 0.0f, 0.9f);
    const Mesh m = makeScene(SceneKind::Sphere, w, h, 1);
    Framebuffer fb(w, h, background);
    ZBufferSettings s;
    s.clearTo = background;
    s.cullBackFaces = true;
    ZBufferClearRecord record;
    s.clearRecord = &record;
    ZBufferCounters c;
    renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    renderZBuffer(m, fb, s, defaultSurfaceShading(m), c); // the rows it cleared are recorded
    ASSERT_EQ(fb.primId[fb.index(0, 0)], -1) << "the corner is background";
    fb.color[fb.index(0, 0)] = poked;
    renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    EXPECT_EQ(fb.color[fb.index(0, 0)], poked) << "a recorded cleared row is not written";
    s.clearRecord = nullptr;
    renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    EXPECT_EQ(fb.color[fb.index(0, 0)], background);
}

} // namespace
} // namespace rf
