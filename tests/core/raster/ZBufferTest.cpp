// Z-buffer: the lecture's precision failure, which formats resolve which plane separations,
// counters, culling, shading defaults, depth clipping, scissor, threads and bad input.
#include "core/raster/ZBuffer.h"

#include "core/Error.h"
#include "core/raster/Tiles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

namespace rf {
namespace {

// Appends an axis-aligned quad [x0, x1] × [y0, y1] at constant depth as two triangles,
// counter-clockwise as displayed unless `clockwise`.
void addQuad(Mesh& m, double x0, double y0, double x1, double y1, double depth,
             bool clockwise = false) {
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.push_back(Vec4(x0, y0, depth, 1.0));
    m.positions.push_back(Vec4(x0, y1, depth, 1.0));
    m.positions.push_back(Vec4(x1, y1, depth, 1.0));
    m.positions.push_back(Vec4(x1, y0, depth, 1.0));
    // (x0,y0) → (x0,y1) → (x1,y1): down then right, counter-clockwise with y down.
    const uint32_t ccw[6] = {0, 1, 2, 0, 2, 3}, cw[6] = {0, 2, 1, 0, 3, 2};
    for (uint32_t k : clockwise ? cw : ccw)
        m.indices.push_back(base + k);
}

Mesh screenMesh() {
    Mesh m;
    m.space = Space::Screen;
    return m;
}

ZBufferCounters render(const Mesh& m, Framebuffer& fb, const ZBufferSettings& s) {
    ZBufferCounters c;
    renderZBuffer(m, fb, s, defaultFragmentShader(m), c);
    return c;
}

// Which face id each pixel shows, as one count per id.
int countId(const Framebuffer& fb, int id) {
    return int(std::count(fb.primId.begin(), fb.primId.end(), id));
}

// The lecture's memory-saving z-buffer: depth kept to 3 decimals (a test-only format).
// Faces are drawn in order with `lequal`, as the slide does.
std::vector<int> threeDecimalZBuffer(const Mesh& m, int w, int h) {
    std::vector<double> zbuf(size_t(w * h), 1.0);
    std::vector<int> id(size_t(w * h), -1);
    RasterSettings rs;
    for (size_t f = 0; f < m.triangleCount(); ++f) {
        Vec4 v[3];
        for (int k = 0; k < 3; ++k)
            v[k] = m.positions[m.indices[3 * f + k]];
        rasterTriangle(v, PixelRect::ofSize(w, h), rs,
                       [&](int x, int y, double depth, double, double, double) {
                           const double stored = std::round(depth * 1000.0) / 1000.0;
                           if (stored <= zbuf[size_t(y * w + x)]) {
                               zbuf[size_t(y * w + x)] = stored;
                               id[size_t(y * w + x)] = int(m.faceIds[f]);
                           }
                       });
    }
    return id;
}

TEST(ZBufferLecture, ThreeDecimalsInvertVisibilityFloat32DoesNot) {
    // Face A at 0.89485 (nearer) drawn first, face B at 0.89501 second; both round to 0.895.
    Mesh m = screenMesh();
    addQuad(m, 0, 0, 8, 8, 0.89485);
    addQuad(m, 0, 0, 8, 8, 0.89501);
    m.faceIds = {0, 0, 1, 1}; // A = 0, B = 1
    const std::vector<int> low = threeDecimalZBuffer(m, 8, 8);
    EXPECT_EQ(std::count(low.begin(), low.end(), 1), 64); // B everywhere: wrong

    ZBufferSettings s;
    s.compare = DepthCompare::LessEqual;
    s.format = DepthFormat::Float32;
    Framebuffer fb(8, 8);
    render(m, fb, s);
    EXPECT_EQ(countId(fb, 0), 64); // A everywhere: right
    // Unorm16 has 58644 vs 58654 for these two: also right.
    s.format = DepthFormat::Unorm16;
    Framebuffer fb16(8, 8);
    render(m, fb16, s);
    EXPECT_EQ(countId(fb16, 0), 64);
}

TEST(ZBufferLecture, SixteenBitsCollideOnACloserPair) {
    // A = 0.89485 and B = 0.894855 share unorm16 code 58644.
    Mesh ab = screenMesh();
    addQuad(ab, 0, 0, 8, 8, 0.89485);
    addQuad(ab, 0, 0, 8, 8, 0.894855);
    ab.faceIds = {0, 0, 1, 1};
    Mesh ba = screenMesh();
    addQuad(ba, 0, 0, 8, 8, 0.894855);
    addQuad(ba, 0, 0, 8, 8, 0.89485);
    ba.faceIds = {1, 1, 0, 0};
    for (DepthFormat f : {DepthFormat::Unorm16, DepthFormat::Unorm24, DepthFormat::Float32,
                          DepthFormat::Float32Reversed}) {
        ZBufferSettings s;
        s.format = f;
        const bool collides = f == DepthFormat::Unorm16;
        // lequal, A then B: the tie lets the farther B overwrite A.
        s.compare = DepthCompare::LessEqual;
        Framebuffer fb1(8, 8);
        render(ab, fb1, s);
        EXPECT_EQ(countId(fb1, collides ? 1 : 0), 64) << depthFormatName(f);
        // less, B then A: the tie keeps the farther B.
        s.compare = DepthCompare::Less;
        Framebuffer fb2(8, 8);
        render(ba, fb2, s);
        EXPECT_EQ(countId(fb2, collides ? 1 : 0), 64) << depthFormatName(f);
    }
}

// Two screen-aligned planes at d0 = 31/32 and d0 + δ, drawn in both orders with `less`: a
// format resolves δ when the nearer plane wins everywhere in both. From the formats' steps at
// d0 (depthStep): unorm16 1.5e-5, unorm24 6.0e-8, float32 6.0e-8, reversed float32 1.9e-9
// (the float spacing of 1 − d0 = 1/32 below it), and where d0 sits in each step.
TEST(ZBufferPrecision, WhichFormatsResolveWhichSeparations) {
    const double d0 = 0.96875;
    const double seps[] = {1e-4, 1e-6, 5e-8, 1e-8, 1e-10};
    struct Row {
        DepthFormat format;
        bool resolves[5];
    };
    const Row table[] = {
        {DepthFormat::Unorm16, {true, false, false, false, false}},
        {DepthFormat::Unorm24, {true, true, true, false, false}},
        {DepthFormat::Float32, {true, true, true, false, false}},
        {DepthFormat::Float32Reversed, {true, true, true, true, false}},
    };
    for (const Row& row : table)
        for (int k = 0; k < 5; ++k) {
            bool resolved = true;
            for (bool nearFirst : {false, true}) {
                Mesh m = screenMesh();
                addQuad(m, 0, 0, 16, 16, nearFirst ? d0 : d0 + seps[k]);
                addQuad(m, 0, 0, 16, 16, nearFirst ? d0 + seps[k] : d0);
                m.faceIds = nearFirst ? std::vector<uint32_t>{0, 0, 1, 1}
                                      : std::vector<uint32_t>{1, 1, 0, 0};
                ZBufferSettings s;
                s.format = row.format;
                Framebuffer fb(16, 16);
                render(m, fb, s);
                const int nearPixels = countId(fb, 0);
                EXPECT_TRUE(nearPixels == 0 || nearPixels == 256); // whole planes, no z-fight mix
                resolved = resolved && nearPixels == 256;
            }
            EXPECT_EQ(resolved, row.resolves[k])
                << depthFormatName(row.format) << " at separation " << seps[k];
        }
}

TEST(ZBufferCounters, OverdrawAndDepthTestsCountedExactly) {
    ZBufferSettings s;
    {
        Mesh m = screenMesh();
        addQuad(m, 0, 0, 8, 8, 0.5);  // far, full screen, first
        addQuad(m, 2, 2, 6, 6, 0.25); // near, 4×4, second
        Framebuffer fb(8, 8);
        const ZBufferCounters c = render(m, fb, s);
        EXPECT_EQ(c.trianglesIn, 4u);
        EXPECT_EQ(c.rasterized, 4u);
        EXPECT_EQ(c.fragments, 80u);
        EXPECT_EQ(c.depthTests, 80u);
        EXPECT_EQ(c.depthPassed, 80u);
        EXPECT_EQ(c.overdraw, 16u);
        EXPECT_EQ(countId(fb, 2) + countId(fb, 3), 16);
    }
    {
        Mesh m = screenMesh();
        addQuad(m, 2, 2, 6, 6, 0.25); // near first
        addQuad(m, 0, 0, 8, 8, 0.5);
        Framebuffer fb(8, 8);
        const ZBufferCounters c = render(m, fb, s);
        EXPECT_EQ(c.fragments, 80u);
        EXPECT_EQ(c.depthPassed, 64u);
        EXPECT_EQ(c.overdraw, 0u);
        EXPECT_EQ(countId(fb, 0) + countId(fb, 1), 16);
        EXPECT_FLOAT_EQ(fb.depth[fb.index(3, 3)], 0.25);
        EXPECT_FLOAT_EQ(fb.depth[fb.index(0, 0)], 0.5);
    }
}

TEST(ZBufferCulling, BackFacesAreTheClockwiseOnesByDefault) {
    Mesh m = screenMesh();
    addQuad(m, 0, 0, 8, 8, 0.25, /*clockwise=*/true); // nearer, but a back face
    addQuad(m, 0, 0, 8, 8, 0.5);
    ZBufferSettings s;
    Framebuffer all(8, 8);
    EXPECT_EQ(render(m, all, s).culled, 0u);
    EXPECT_EQ(countId(all, 0) + countId(all, 1), 64);
    s.cullBackFaces = true;
    Framebuffer culled(8, 8);
    const ZBufferCounters c = render(m, culled, s);
    EXPECT_EQ(c.culled, 2u);
    EXPECT_EQ(c.rasterized, 2u);
    EXPECT_EQ(countId(culled, 2) + countId(culled, 3), 64);
    s.frontFace = Winding::Clockwise;
    Framebuffer flipped(8, 8);
    render(m, flipped, s);
    EXPECT_EQ(countId(flipped, 0) + countId(flipped, 1), 64);
}

TEST(ZBufferShading, DefaultShaderUsesFaceThenVertexColoursElseWhite) {
    ZBufferSettings s;
    Mesh m = screenMesh();
    addQuad(m, 0, 0, 16, 4, 0.5);
    Framebuffer white(16, 4);
    render(m, white, s);
    EXPECT_EQ(white.color[white.index(5, 2)], Vec3f(1.0f));
    // Vertex colours red = x / 16: linear in screen space, so every pixel shows its centre.
    for (const Vec4& p : m.positions)
        m.colors.push_back(Vec3(p.x / 16.0, 0.25, 1.0 - p.x / 16.0));
    Framebuffer ramp(16, 4);
    render(m, ramp, s);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 16; ++x) {
            const Vec3f c = ramp.color[ramp.index(x, y)];
            EXPECT_NEAR(c.x, (x + 0.5) / 16.0, 1e-6);
            EXPECT_NEAR(c.y, 0.25, 1e-6);
            EXPECT_NEAR(c.z, 1.0 - (x + 0.5) / 16.0, 1e-6);
        }
    m.faceColors = {Vec3(0.1, 0.2, 0.3), Vec3(0.4, 0.5, 0.6)};
    Framebuffer flat(16, 4);
    render(m, flat, s);
    for (size_t i = 0; i < flat.color.size(); ++i) {
        const Vec3f c = flat.color[i];
        EXPECT_TRUE(c == Vec3f(0.1f, 0.2f, 0.3f) || c == Vec3f(0.4f, 0.5f, 0.6f));
    }
    m.faceColors.pop_back();
    EXPECT_THROW(defaultFragmentShader(m), InputError);
}

TEST(ZBufferOutput, IdsDecodedDepthOverflowAndExistingDepth) {
    Mesh m = screenMesh();
    addQuad(m, 0, 0, 4, 4, 0.25);
    m.faceIds = {70, 71};
    ZBufferSettings s;
    s.format = DepthFormat::Unorm16;
    Framebuffer fb(4, 4);
    ZBufferCounters c;
    renderZBuffer(
        m, fb, s,
        [](size_t face, double, double, double, bool* overflow) {
            *overflow = face == 1;
            return Vec3f(0.5f);
        },
        c);
    EXPECT_EQ(countId(fb, 70) + countId(fb, 71), 16);
    EXPECT_EQ(fb.depth[0], 16384.0 / 65535.0); // round(0.25 · 65535) / 65535
    ASSERT_EQ(fb.overflow.size(), 16u);
    for (size_t i = 0; i < 16; ++i)
        EXPECT_EQ(fb.overflow[i], fb.primId[i] == 71 ? 1 : 0);
    // A framebuffer already holding nearer depth keeps its content.
    Framebuffer near(4, 4);
    std::fill(near.depth.begin(), near.depth.end(), 0.1);
    EXPECT_EQ(render(m, near, s).depthPassed, 0u);
    EXPECT_EQ(countId(near, -1), 16);
}

TEST(ZBufferOutput, ReversedZKeepsTheNearerSurfaceInBothOrders) {
    for (bool nearFirst : {false, true}) {
        Mesh m = screenMesh();
        addQuad(m, 0, 0, 4, 4, nearFirst ? 0.2 : 0.7);
        addQuad(m, 0, 0, 4, 4, nearFirst ? 0.7 : 0.2);
        m.faceIds =
            nearFirst ? std::vector<uint32_t>{0, 0, 1, 1} : std::vector<uint32_t>{1, 1, 0, 0};
        ZBufferSettings s;
        s.format = DepthFormat::Float32Reversed;
        Framebuffer fb(4, 4);
        render(m, fb, s);
        EXPECT_EQ(countId(fb, 0), 16);
        EXPECT_EQ(fb.depth[5], 1.0 - double(float(1.0 - 0.2)));
    }
}

TEST(ZBufferOutput, FragmentsOutsideTheDepthRangeAreClipped) {
    // A quad whose depth runs from −0.5 at the left to 1.5 at the right (near and far planes
    // not clipped): only the middle half of the columns lies in [0, 1].
    Mesh m = screenMesh();
    m.positions = {Vec4(0, 0, -0.5, 1), Vec4(0, 4, -0.5, 1), Vec4(16, 4, 1.5, 1),
                   Vec4(16, 0, 1.5, 1)};
    m.indices = {0, 1, 2, 0, 2, 3};
    ZBufferSettings s;
    Framebuffer fb(16, 4);
    const ZBufferCounters c = render(m, fb, s);
    EXPECT_EQ(c.fragments, 64u);
    EXPECT_EQ(c.depthClipped + c.depthTests, c.fragments);
    // Centre depth −0.5 + 2·(x + ½)/16 ∈ [0, 1] ⇔ x ∈ 4..11.
    EXPECT_EQ(c.depthTests, 32u);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 16; ++x)
            EXPECT_EQ(fb.primId[fb.index(x, y)] >= 0, x >= 4 && x <= 11) << x << ", " << y;
}

TEST(ZBufferOutput, ScissorLimitsThePixels) {
    Mesh m = screenMesh();
    addQuad(m, -1000, -1000, 1000, 1000, 0.5); // far larger than the screen
    ZBufferSettings s;
    s.raster.scissor = PixelRect{2, 1, 5, 7};
    Framebuffer fb(8, 8);
    const ZBufferCounters c = render(m, fb, s);
    EXPECT_EQ(c.fragments, 18u);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_EQ(fb.primId[fb.index(x, y)] >= 0, x >= 2 && x < 5 && y >= 1 && y < 7);
    s.raster.scissor = PixelRect{20, 20, 30, 30};
    Framebuffer off(8, 8);
    const ZBufferCounters c2 = render(m, off, s);
    EXPECT_EQ(c2.offscreen, 2u);
    EXPECT_EQ(c2.fragments, 0u);
}

// A soup of overlapping, intersecting, coplanar-duplicate and partly offscreen triangles with
// perspective w, vertex colours and overflow flags.
Mesh soup() {
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> px(-20.0, 117.0), py(-20.0, 100.0), pz(0.0, 1.0),
        pw(0.5, 3.0), col(0.0, 1.0);
    Mesh m = screenMesh();
    for (int t = 0; t < 300; ++t) {
        const uint32_t base = uint32_t(m.positions.size());
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back(Vec4(px(rng), py(rng), pz(rng), pw(rng)));
            m.colors.push_back(Vec3(col(rng), col(rng), col(rng)));
        }
        for (int k = 0; k < 3; ++k)
            m.indices.push_back(base + uint32_t(k));
        if (t % 10 == 0) // the same triangle again: ties decided by mesh order
            for (int k = 0; k < 3; ++k)
                m.indices.push_back(base + uint32_t(k));
    }
    return m;
}

// Snapping is for coverage only. On thin and nearly edge-on triangles (a fraction of a pixel
// wide, depth changing fast across that width) every stored unorm24 depth is within one step
// of the exact depth: the unsnapped triangle's plane at the pixel centre, in long double. The
// same pixels interpolated from the snapped vertices, computed here in long double too, are
// hundreds of steps off: what the bound guards against.
TEST(ZBufferDepth, ThinAndEdgeOnTrianglesStoreTheUnsnappedPlanesDepth) {
    using LD = long double;
    constexpr LD kSteps = 16777215.0L;
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> pos(8.0, 56.0), angle(0.0, 6.283185307179586),
        len(6.0, 40.0), depth(0.05, 0.95), logWidth(-3.0, 0.0);
    LD worstUnsnapped = 0, worstSnapped = 0;
    int pixels = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double x0 = pos(rng), y0 = pos(rng), a = angle(rng), l = len(rng);
        const double h = std::pow(10.0, logWidth(rng)); // width across the long edge, pixels
        const double ux = std::cos(a), uy = std::sin(a);
        const double t = std::uniform_real_distribution<double>(0.2, 0.8)(rng);
        const Vec4 v[3] = {
            Vec4(x0, y0, depth(rng), 1.0), Vec4(x0 + l * ux, y0 + l * uy, depth(rng), 1.0),
            Vec4(x0 + t * l * ux - h * uy, y0 + t * l * uy + h * ux, depth(rng), 1.0)};
        Mesh m = screenMesh();
        for (const Vec4& p : v)
            m.positions.push_back(p);
        m.indices = {0, 1, 2};
        ZBufferSettings s;
        s.format = DepthFormat::Unorm24;
        s.cullBackFaces = false;
        Framebuffer fb(64, 64);
        render(m, fb, s);
        const LD area2 = (LD(v[1].x) - v[0].x) * (LD(v[2].y) - v[0].y) -
                         (LD(v[1].y) - v[0].y) * (LD(v[2].x) - v[0].x);
        const int sx[3] = {int(std::llround(v[0].x * 256)), int(std::llround(v[1].x * 256)),
                           int(std::llround(v[2].x * 256))};
        const int sy[3] = {int(std::llround(v[0].y * 256)), int(std::llround(v[1].y * 256)),
                           int(std::llround(v[2].y * 256))};
        const LD sArea2 =
            (LD(sx[1]) - sx[0]) * (LD(sy[2]) - sy[0]) - (LD(sy[1]) - sy[0]) * (LD(sx[2]) - sx[0]);
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                if (fb.primId[fb.index(x, y)] != 0)
                    continue;
                const LD cx = x + 0.5L, cy = y + 0.5L;
                LD exact = 0, snapped = 0;
                for (int j = 0; j < 3; ++j) {
                    const int a0 = (j + 1) % 3, b0 = (j + 2) % 3;
                    exact += ((LD(v[b0].x) - v[a0].x) * (cy - v[a0].y) -
                              (LD(v[b0].y) - v[a0].y) * (cx - v[a0].x)) /
                             area2 * LD(v[j].z);
                    snapped += ((LD(sx[b0]) - sx[a0]) * (256 * cy - sy[a0]) -
                                (LD(sy[b0]) - sy[a0]) * (256 * cx - sx[a0])) /
                               sArea2 * LD(v[j].z);
                }
                ASSERT_GE(exact, 0.0L) << "trial " << trial; // else the fragment is clipped
                ASSERT_LE(exact, 1.0L) << "trial " << trial;
                const LD stored = std::round(LD(fb.depth[fb.index(x, y)]) * kSteps);
                const LD err = std::abs(stored - exact * kSteps);
                worstUnsnapped = std::max(worstUnsnapped, err);
                worstSnapped = std::max(worstSnapped, std::abs(snapped - exact) * kSteps);
                ASSERT_LE(err, 1.0L) << "trial " << trial << " pixel " << x << "," << y;
                ++pixels;
            }
    }
    EXPECT_GT(pixels, 1000);
    EXPECT_GT(worstSnapped, 100.0L); // the cases are thin enough for snapping to matter
    std::printf("thin triangles: %d pixels, worst %.3Lf unorm24 steps (snapped weights: %.0Lf)\n",
                pixels, worstUnsnapped, worstSnapped);
}

TEST(ZBufferThreads, ByteIdenticalForEveryThreadCount) {
    const Mesh m = soup();
    const FragmentShader base = defaultFragmentShader(m);
    const FragmentShader shade = [&](size_t face, double b0, double b1, double b2, bool* of) {
        *of = face % 7 == 0;
        return base(face, b0, b1, b2, of);
    };
    for (DepthFormat f : {DepthFormat::Float32, DepthFormat::Unorm16}) {
        for (bool cull : {false, true}) {
            ZBufferSettings s;
            s.format = f;
            s.compare = DepthCompare::LessEqual;
            s.cullBackFaces = cull;
            Framebuffer ref(97, 80, Vec3f(0.1f, 0.2f, 0.3f));
            ZBufferCounters refC;
            s.threads = 1;
            renderZBuffer(m, ref, s, shade, refC);
            ASSERT_GT(refC.overdraw, 1000u);
            ASSERT_EQ(refC.culled > 0, cull);
            for (int threads : {2, 3, 4, 8}) {
                s.threads = threads;
                Framebuffer fb(97, 80, Vec3f(0.1f, 0.2f, 0.3f));
                ZBufferCounters c;
                renderZBuffer(m, fb, s, shade, c);
                const std::string what = std::string(depthFormatName(f)) + (cull ? " cull" : "") +
                                         ", " + std::to_string(threads) + " threads";
                EXPECT_EQ(c, refC) << what;
                EXPECT_EQ(std::memcmp(fb.color.data(), ref.color.data(),
                                      ref.color.size() * sizeof(Vec3f)),
                          0)
                    << what;
                EXPECT_EQ(std::memcmp(fb.depth.data(), ref.depth.data(),
                                      ref.depth.size() * sizeof(double)),
                          0)
                    << what;
                EXPECT_EQ(fb.primId, ref.primId) << what;
                EXPECT_EQ(fb.overflow, ref.overflow) << what;
            }
        }
    }
}

TEST(ZBufferThreads, BandsCoverEveryRowOnceAndErrorsReachTheCaller) {
    const std::vector<PixelRect> bands = horizontalBands(PixelRect{3, 5, 40, 38}, 4);
    ASSERT_EQ(bands.size(), 9u); // 33 rows: 8 of 4 and one of 1
    int next = 5;
    for (const PixelRect& b : bands) {
        EXPECT_EQ(b.y0, next);
        EXPECT_EQ(b.x0, 3);
        EXPECT_EQ(b.x1, 40);
        next = b.y1;
    }
    EXPECT_EQ(next, 38);
    EXPECT_TRUE(horizontalBands(PixelRect{0, 0, 0, 10}, 4).empty());
    // A shader failing in a worker thread comes back to the caller as the same error.
    const Mesh m = soup();
    ZBufferSettings s;
    s.threads = 4;
    Framebuffer fb(97, 80);
    ZBufferCounters c;
    EXPECT_THROW(renderZBuffer(
                     m, fb, s,
                     [](size_t face, double, double, double, bool*) -> Vec3f {
                         if (face == 150)
                             throw RunError("shader failed");
                         return Vec3f(1.0f);
                     },
                     c),
                 RunError);
}

TEST(ZBufferInput, BadMeshesAndFramebuffersAreInputErrors) {
    ZBufferSettings s;
    Framebuffer fb(4, 4);
    {
        Mesh m = screenMesh();
        addQuad(m, 0, 0, 4, 4, 0.5);
        m.indices[4] = 99;
        EXPECT_THROW(render(m, fb, s), InputError);
    }
    {
        Mesh m = screenMesh();
        addQuad(m, 0, 0, 4, 4, 0.5);
        m.positions[3].y = std::nan("");
        try {
            render(m, fb, s);
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("triangle 1"), std::string::npos) << e.what();
        }
    }
    {
        Mesh m = screenMesh();
        addQuad(m, 0, 0, 4, 4, 0.5);
        m.faceIds = {1};
        EXPECT_THROW(render(m, fb, s), InputError);
        m.faceIds = {1, 0x80000000u};
        EXPECT_THROW(render(m, fb, s), InputError);
    }
    {
        Mesh m = screenMesh();
        addQuad(m, 0, 0, 4, 4, 0.5);
        Framebuffer broken(4, 4);
        broken.depth.pop_back();
        EXPECT_THROW(render(m, broken, s), InputError);
        s.threads = -1;
        EXPECT_THROW(render(m, fb, s), InputError);
    }
}

} // namespace
} // namespace rf
