// Multisampling: coverage from the G-buffer's samples, shading once per pixel per triangle,
// against box supersampling, against the exact area an edge covers, and across threads.
#include "core/raster/Multisample.h"

#include "core/Error.h"
#include "core/raster/ZBuffer.h"
#include "tests/core/raster/CoveredArea.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace rf {
namespace {

// The samples of `m` (positions in pixels, scaled here by n) drawn n × n per pixel with a
// G-buffer.
Framebuffer drawSamples(Mesh m, int w, int h, int n, int threads = 1,
                        ZBufferCounters* counters = nullptr) {
    for (Vec4& p : m.positions) {
        p.x *= n;
        p.y *= n;
    }
    Framebuffer fb(w * n, h * n, Vec3f(0.0f));
    ZBufferSettings s;
    s.gbuffer = true;
    s.threads = threads;
    ZBufferCounters c;
    renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    if (counters)
        *counters = c;
    return fb;
}

// The same mesh scaled to samples, as drawSamples draws it (the G-buffer's triangles index it).
Mesh scaled(Mesh m, int n) {
    for (Vec4& p : m.positions) {
        p.x *= n;
        p.y *= n;
    }
    return m;
}

Framebuffer msaa(const Framebuffer& samples, const Mesh& m, int n, ResolveFilter filter,
                 int threads = 1, MultisampleCounters* counters = nullptr) {
    MultisampleCounters c;
    const Mesh s = scaled(m, n);
    Framebuffer out =
        resolveMultisamples(samples, s, n, filter, defaultFragmentShader(s), threads, c);
    if (counters)
        *counters = c;
    return out;
}

Mesh screenMesh(std::vector<Vec4> positions, std::vector<uint32_t> indices) {
    Mesh m;
    m.space = Space::Screen;
    m.positions = std::move(positions);
    m.indices = std::move(indices);
    return m;
}

TEST(Multisample, AQuadSharingADiagonalClaimsEverySampleOnce) {
    // Two triangles sharing the diagonal (2.37, 1.21)–(17.83, 13.58): every sample in the quad
    // is won by exactly one of them (fragments = claimed samples, none overdrawn), and every
    // sample centre more than the snapping (2^-9 sample) inside the outer edges is claimed.
    const int w = 20, h = 16;
    const double ax = 2.37, ay = 1.21, bx = 17.83, by = 1.77, cx = 17.83, cy = 13.58, dx = 1.91,
                 dy = 14.02;
    Mesh m = screenMesh(
        {Vec4(ax, ay, 0.5, 1), Vec4(bx, by, 0.5, 1), Vec4(cx, cy, 0.5, 1), Vec4(dx, dy, 0.5, 1)},
        {0, 1, 2, 0, 2, 3});
    m.faceColors = {Vec3(1.0), Vec3(1.0)};
    for (int n : {1, 2, 3, 4, 8}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        ZBufferCounters zc;
        const Framebuffer fb = drawSamples(m, w, h, n, 1, &zc);
        uint64_t claimed = 0, inside = 0;
        // Distance in samples of (x, y) from the line p q, positive on the quad's side (the
        // side of its centre).
        const auto dist = [n](double px, double py, double qx, double qy, double x, double y) {
            const double ex = (qx - px) * n, ey = (qy - py) * n;
            const auto side = [&](double u, double v) {
                return (ex * (v - py * n) - ey * (u - px * n)) / std::hypot(ex, ey);
            };
            const double mx = 9.985 * n, my = 7.645 * n; // the quad's centre, in samples
            return side(mx, my) > 0 ? side(x, y) : -side(x, y);
        };
        for (int sy = 0; sy < h * n; ++sy)
            for (int sx = 0; sx < w * n; ++sx) {
                const int32_t t = fb.triangle[fb.index(sx, sy)];
                claimed += t >= 0 ? 1 : 0;
                const double x = sx + 0.5, y = sy + 0.5, margin = 1.0 / 256;
                if (dist(ax, ay, bx, by, x, y) > margin && dist(bx, by, cx, cy, x, y) > margin &&
                    dist(cx, cy, dx, dy, x, y) > margin && dist(dx, dy, ax, ay, x, y) > margin) {
                    ++inside;
                    ASSERT_GE(t, 0) << "sample (" << sx << ", " << sy << ") inside the quad";
                }
            }
        EXPECT_EQ(zc.fragments, claimed); // no sample claimed twice
        EXPECT_EQ(zc.overdraw, 0u);
        EXPECT_GT(inside, uint64_t(0.9 * 15 * 12.5 * n * n));
        // Resolved, a pixel whose samples are all in the quad is white: shared-edge pixels
        // shade both triangles once each and weigh them by their samples.
        MultisampleCounters mc;
        const Framebuffer out = msaa(fb, m, n, ResolveFilter::Box, 1, &mc);
        EXPECT_EQ(mc.samples, uint64_t(w * h * n * n));
        EXPECT_EQ(mc.covered, claimed);
        EXPECT_GT(mc.evaluations, uint64_t(w * h) / 2); // the quad's pixels, more on the diagonal
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                bool all = true;
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i)
                        all = all && fb.triangle[fb.index(x * n + i, y * n + j)] >= 0;
                if (all) {
                    ASSERT_EQ(out.color[out.index(x, y)], Vec3f(1.0f)) << x << ", " << y;
                }
            }
    }
}

TEST(Multisample, AWatertightGridCoversEverySampleOnce) {
    // A 5 × 4 grid of quads, two triangles each, over the whole 20 × 16 frame with its inner
    // vertices moved off the sample grid: every sample won once, and the resolve is white.
    const int w = test::kGridWidth, h = test::kGridHeight;
    const Mesh m = test::watertightGrid();
    for (int n : {2, 3, 4}) {
        ZBufferCounters zc;
        const Framebuffer fb = drawSamples(m, w, h, n, 1, &zc);
        EXPECT_EQ(zc.fragments, uint64_t(w * n * h * n)); // none twice, none missed
        EXPECT_EQ(zc.overdraw, 0u);
        for (int32_t t : fb.triangle)
            ASSERT_GE(t, 0);
        MultisampleCounters mc;
        const Framebuffer out = msaa(fb, m, n, ResolveFilter::Box, 1, &mc);
        EXPECT_EQ(mc.covered, uint64_t(w * n * h * n));
        for (const Vec3f& col : out.color)
            ASSERT_EQ(col, Vec3f(1.0f));
    }
}

// Overlapping flat-coloured triangles (colour constant per triangle) in front of one another,
// every colour component 0 or at least 2^-8.
Mesh flatTriangles() {
    Mesh m =
        screenMesh({Vec4(1.3, 2.1, 0.3, 1), Vec4(27.7, 5.9, 0.3, 1), Vec4(9.1, 21.4, 0.3, 1),
                    Vec4(4.6, 19.3, 0.6, 1), Vec4(14.2, 0.7, 0.6, 1), Vec4(30.3, 17.1, 0.6, 1),
                    Vec4(-3.0, 8.35, 0.1, 1), Vec4(35.0, 11.8, 0.1, 1), Vec4(18.0, 12.9, 0.1, 1)},
                   {0, 1, 2, 3, 4, 5, 6, 7, 8});
    m.faceColors = {Vec3(0.85, 0.55, 0.3), Vec3(0.35, 0.6, 0.95), Vec3(0.1, 1.0, 0.0)};
    return m;
}

TEST(Multisample, AgreesWithBoxSupersamplingOnFlatTriangles) {
    // Box: SSAA sums the n² samples' float colours in double, MSAA sums count_t · colour_t and
    // the background samples. Every term is a multiple of 2^-31 (float components ≥ 2^-8 have
    // 24-bit mantissas with ulp ≥ 2^-31) and every partial sum is below 2^7 (at most 64 terms
    // ≤ 1), so each needs at most 38 bits: both sums are exact in double, equal, and divided by
    // the same n², the same float. Tent: the weights are not dyadic; both sums carry a relative
    // error below 9n² · 2^-53 ≪ 2^-24, so the two floats are at most one rounding apart.
    const int w = 32, h = 24;
    const Mesh m = flatTriangles();
    for (int n : {1, 2, 3, 4, 8}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const Framebuffer fb = drawSamples(m, w, h, n);
        const Framebuffer ssaa = resolveSamples(fb, n, ResolveFilter::Box);
        const Framebuffer ms = msaa(fb, m, n, ResolveFilter::Box);
        EXPECT_EQ(ms.color, ssaa.color);
        EXPECT_EQ(ms.depth, ssaa.depth);
        EXPECT_EQ(ms.primId, ssaa.primId);
        EXPECT_EQ(ms.overflow, ssaa.overflow);
        EXPECT_TRUE(ms.triangle.empty());
        const Framebuffer ssaaTent = resolveSamples(fb, n, ResolveFilter::Tent);
        const Framebuffer msTent = msaa(fb, m, n, ResolveFilter::Tent);
        for (size_t i = 0; i < msTent.color.size(); ++i)
            for (int k = 0; k < 3; ++k) {
                const float a = msTent.color[i][k], b = ssaaTent.color[i][k];
                ASSERT_LE(std::abs(a - b), std::nextafter(std::max(a, b), 2.0f) - std::max(a, b))
                    << "pixel " << i << " channel " << k;
            }
    }
}

// A half-plane, white on black (test::halfPlane), drawn n × n per pixel and multisampled
// (box): each edge pixel's grey against the exact area it covers.
test::EdgeError halfPlaneError(double angleRad, int n) {
    const test::Triangle2 tri = test::halfPlane(angleRad);
    const Mesh m = test::whiteTriangle(tri, 1.0); // drawSamples scales it
    return test::edgeError(
        msaa(drawSamples(m, test::kEdgeWidth, test::kEdgeHeight, n), m, n, ResolveFilter::Box),
        tri);
}

class MultisampleEdge : public testing::TestWithParam<double> {};

TEST_P(MultisampleEdge, CoverageApproachesTheExactAreaAsSamplesGrow) {
    // The edge is within 45° of the horizontal, so along a column of n samples its height
    // rises by at most 1/n. In each of the pixel's n sample columns the covered count is the
    // edge's height at the column centre rounded to a multiple of 1/n (error ≤ 1/(2n)); the
    // column's exact area is that height unless the edge leaves the pixel through its top or
    // bottom inside the column (at most two columns), where clamping the height moves the area
    // by at most (1/n)/8. Snapping to 2^-8 of a sample moves the line by at most √2 · 2^-9
    // samples, the area by at most 2^-8/n. So every edge pixel is within
    // 1/(2n) + 1/(4n²) + 2^-8/n; the mean, a mean of rounding errors that partly cancel
    // across a pixel's columns, below 1/(2n).
    const double angle = GetParam();
    double previous = 1.0;
    for (int n : {1, 2, 4, 8}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const test::EdgeError e = halfPlaneError(angle, n);
        EXPECT_GT(e.pixels, 40);
        EXPECT_LE(e.max, 1.0 / (2 * n) + 1.0 / (4 * n * n) + 1.0 / (256 * n));
        EXPECT_LT(e.mean, 1.0 / (2 * n));
        EXPECT_LT(e.mean, previous); // shrinks as the samples grow
        previous = e.mean;
    }
}

// 17.3°, 39.6° and 3.5° from the horizontal, none a rational slope of small terms.
INSTANTIATE_TEST_SUITE_P(Angles, MultisampleEdge, testing::Values(0.3019, 0.6911, 0.0613));

TEST(Multisample, EdgePixelsShadeInsideTheTriangle) {
    // A Gouraud triangle with vertex colours in [0, 1] and w from 1 to 40: at an edge pixel the
    // pixel centre lies outside it, where the perspective-corrected weights extrapolate (and
    // can blow up); the centroid of its samples keeps every colour inside [0, 1].
    Mesh m = screenMesh(
        {Vec4(2.2, 3.1, 0.2, 1.0), Vec4(29.6, 6.3, 0.9, 40.0), Vec4(7.7, 22.9, 0.5, 3.0)},
        {0, 1, 2});
    m.colors = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    for (int n : {2, 4}) {
        const Framebuffer fb = drawSamples(m, 32, 24, n);
        for (ResolveFilter f : {ResolveFilter::Box, ResolveFilter::Tent}) {
            const Framebuffer out = msaa(fb, m, n, f);
            for (const Vec3f& col : out.color)
                for (int k = 0; k < 3; ++k) {
                    ASSERT_GE(col[k], 0.0f);
                    ASSERT_LE(col[k], 1.0f);
                }
        }
    }
}

TEST(Multisample, SameBytesForOneAndTwoThreads) {
    Mesh m = flatTriangles();
    m.faceColors = {};
    m.colors = {Vec3(1, 0, 0),       Vec3(0, 1, 0),       Vec3(0, 0, 1),
                Vec3(1, 1, 0),       Vec3(0, 1, 1),       Vec3(1, 0, 1),
                Vec3(0.2, 0.3, 0.4), Vec3(0.9, 0.1, 0.5), Vec3(0.4, 0.8, 0.2)};
    for (int n : {3, 4})
        for (ResolveFilter f : {ResolveFilter::Box, ResolveFilter::Tent}) {
            MultisampleCounters c1, c2;
            const Framebuffer one = msaa(drawSamples(m, 32, 24, n, 1), m, n, f, 1, &c1);
            const Framebuffer two = msaa(drawSamples(m, 32, 24, n, 2), m, n, f, 2, &c2);
            EXPECT_EQ(one.color, two.color);
            EXPECT_EQ(one.depth, two.depth);
            EXPECT_EQ(one.primId, two.primId);
            EXPECT_EQ(one.overflow, two.overflow);
            EXPECT_EQ(c1.evaluations, c2.evaluations);
            // Shading once per pixel per triangle: far fewer evaluations than covered samples.
            EXPECT_LT(c1.evaluations, c1.covered / 4);
        }
}

TEST(Multisample, RefusesWhatItCannotResolve) {
    const Mesh m = flatTriangles();
    Framebuffer fb = drawSamples(m, 8, 6, 2);
    MultisampleCounters c;
    const FragmentShader shade = defaultFragmentShader(m);
    EXPECT_THROW(resolveMultisamples(fb, m, 3, ResolveFilter::Box, shade, 1, c), InputError);
    EXPECT_THROW(resolveMultisamples(fb, m, 0, ResolveFilter::Box, shade, 1, c), InputError);
    EXPECT_THROW(resolveMultisamples(fb, Mesh{}, 2, ResolveFilter::Box, shade, 1, c), InputError);
    fb.triangle.clear(); // no G-buffer
    EXPECT_THROW(resolveMultisamples(fb, m, 2, ResolveFilter::Box, shade, 1, c), InputError);
}

} // namespace
} // namespace rf
