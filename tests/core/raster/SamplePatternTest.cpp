// The rotated sample grid: its offsets, the dyadic shift it rests on, watertightness per
// sample, threads, and a rotated edge's coverage against the exact area, against the ordered
// grid on edges near the axes.
#include "core/raster/SamplePattern.h"

#include "core/Error.h"
#include "core/raster/Resolve.h"
#include "tests/core/raster/CoveredArea.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace rf {
namespace {

TEST(SamplePattern, RotatedOffsetsAreATurnedGridWithOneSamplePerRowAndColumn) {
    for (int n : {1, 2, 4, 8, 16}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        std::set<long> columns, rows;
        const double n2 = double(n) * n;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const Vec2 o = sampleOffset(SamplePattern::Rotated, n, i, j);
                ASSERT_GT(o.x, 0.0);
                ASSERT_LT(o.x, 1.0);
                ASSERT_GT(o.y, 0.0);
                ASSERT_LT(o.y, 1.0);
                // On the centres of the pixel's n² × n² lattice: dyadic for n = 2^k.
                const double u = o.x * n2 - 0.5, v = o.y * n2 - 0.5;
                ASSERT_EQ(u, std::floor(u));
                ASSERT_EQ(v, std::floor(v));
                columns.insert(long(u));
                rows.insert(long(v));
                if (i + 1 < n) { // the step along i: (n, −1)/n², at right angles to j's (1, n)/n²
                    const Vec2 next = sampleOffset(SamplePattern::Rotated, n, i + 1, j);
                    EXPECT_EQ((next.x - o.x) * n2, double(n));
                    EXPECT_EQ((next.y - o.y) * n2, -1.0);
                }
            }
        EXPECT_EQ(columns.size(), size_t(n * n)); // n-rooks: every column and row once
        EXPECT_EQ(rows.size(), size_t(n * n));
    }
    EXPECT_EQ(sampleOffset(SamplePattern::Ordered, 4, 1, 2), Vec2(0.375, 0.625));
}

Mesh screenMesh(std::vector<Vec4> positions, std::vector<uint32_t> indices) {
    Mesh m;
    m.space = Space::Screen;
    m.positions = std::move(positions);
    m.indices = std::move(indices);
    return m;
}

// Overlapping flat triangles and a fan sharing edges, in pixels of a 32 × 24 picture.
Mesh scene() {
    Mesh m =
        screenMesh({Vec4(1.3, 2.1, 0.3, 1), Vec4(27.7, 5.9, 0.3, 1), Vec4(9.1, 21.4, 0.3, 1),
                    Vec4(4.6, 19.3, 0.6, 1), Vec4(14.2, 0.7, 0.6, 1), Vec4(30.3, 17.1, 0.6, 1),
                    Vec4(16.0, 12.0, 0.2, 2), Vec4(29.1, 13.3, 0.4, 1), Vec4(21.7, 23.5, 0.4, 3)},
                   {0, 1, 2, 3, 4, 5, 6, 7, 8, 6, 8, 3});
    m.colors = {Vec3(1, 0, 0),       Vec3(0, 1, 0),       Vec3(0, 0, 1),
                Vec3(1, 1, 0),       Vec3(0, 1, 1),       Vec3(1, 0, 1),
                Vec3(0.2, 0.3, 0.4), Vec3(0.9, 0.1, 0.5), Vec3(0.4, 0.8, 0.2)};
    return m;
}

Mesh scaled(Mesh m, int n) {
    for (Vec4& p : m.positions) {
        p.x *= n;
        p.y *= n;
    }
    return m;
}

TEST(SamplePattern, HalvingAndADyadicShiftCommuteWithSnapping) {
    // What the rotated passes rest on: the samples (i, j) of the 2 × 2 ordered grid (the mesh
    // in samples, 8 subpixel bits) are exactly the pixels of the mesh halved and shifted by
    // ½ − (i + ½)/2 drawn with 9 bits: the same triangle wins each, with the same depth.
    const int n = 2, w = 32, h = 24;
    const Mesh m = scaled(scene(), n);
    Framebuffer samples(w * n, h * n);
    ZBufferCounters c;
    renderZBuffer(m, samples, ZBufferSettings{}, defaultSurfaceShading(m), c);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            Mesh pass = m;
            for (Vec4& p : pass.positions) { // its own copy of the positions
                p.x = p.x / n + (0.5 - (i + 0.5) / n);
                p.y = p.y / n + (0.5 - (j + 0.5) / n);
            }
            ZBufferSettings s;
            s.raster.subpixelBits = 9;
            Framebuffer one(w, h);
            renderZBuffer(pass, one, s, defaultSurfaceShading(pass), c);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const size_t q = one.index(x, y), sidx = samples.index(x * n + i, y * n + j);
                    ASSERT_EQ(one.primId[q], samples.primId[sidx]) << x << ", " << y;
                    ASSERT_EQ(one.depth[q], samples.depth[sidx]) << x << ", " << y;
                }
        }
}

TEST(SamplePattern, RotatedGridCoversEverySampleOnce) {
    // A 5 × 4 grid of quads over the whole frame, inner vertices off the lattice.
    const int w = test::kGridWidth, h = test::kGridHeight;
    const Mesh m = test::watertightGrid();
    for (int n : {2, 4, 8}) {
        const Mesh s = scaled(m, n);
        Framebuffer fb(w * n, h * n);
        ZBufferSettings settings;
        settings.clearTo = Vec3f(0.0f);
        ZBufferCounters c;
        SamplePassCounters passes;
        renderZBufferSamples(s, fb, n, SamplePattern::Rotated, settings, defaultSurfaceShading(s),
                             c, &passes);
        EXPECT_EQ(passes.passes, n * n);
        EXPECT_EQ(c.fragments, uint64_t(w * n * h * n)); // none twice, none missed
        EXPECT_EQ(c.overdraw, 0u);
        for (int32_t id : fb.primId)
            ASSERT_GE(id, 0);
    }
}

// A half-plane, white on black (test::halfPlane), drawn n × n per pixel on `pattern` and
// box-resolved: the edge pixels' grey against the exact area.
test::EdgeError halfPlaneError(double angleRad, int n, SamplePattern pattern) {
    const test::Triangle2 tri = test::halfPlane(angleRad);
    const Mesh m = test::whiteTriangle(tri, n);
    Framebuffer fb(test::kEdgeWidth * n, test::kEdgeHeight * n);
    ZBufferSettings settings;
    settings.clearTo = Vec3f(0.0f);
    ZBufferCounters counters;
    renderZBufferSamples(m, fb, n, pattern, settings, defaultSurfaceShading(m), counters);
    return test::edgeError(resolveSamples(fb, n, ResolveFilter::Box, 1, pattern), tri);
}

class RotatedEdge : public testing::TestWithParam<double> {};

TEST_P(RotatedEdge, CoverageApproachesTheExactAreaAndBeatsTheOrderedGridNearTheAxes) {
    // An edge a few degrees off an axis crosses a pixel at nearly one height (or abscissa):
    // the ordered grid has only n distinct sample rows (columns), so its coverage is that
    // height rounded to a multiple of 1/n, a mean error of about 1/(4n) per edge pixel; the
    // rotated grid has n² distinct rows and columns (n-rooks), rounding to about 1/n² plus
    // what the edge's tilt spreads over the samples' n² abscissae. So the rotated grid's mean
    // error is below the ordered grid's at every n ≥ 2, and, as for the ordered grid,
    // shrinks with n and stays below 1/(2n).
    const double angle = GetParam();
    double previous = 1.0;
    for (int n : {1, 2, 4, 8}) {
        SCOPED_TRACE("n = " + std::to_string(n));
        const test::EdgeError rotated = halfPlaneError(angle, n, SamplePattern::Rotated);
        const test::EdgeError ordered = halfPlaneError(angle, n, SamplePattern::Ordered);
        EXPECT_GT(rotated.pixels, 40);
        EXPECT_LT(rotated.mean, 1.0 / (2 * n));
        EXPECT_LT(rotated.mean, previous);
        previous = rotated.mean;
        if (n >= 2) {
            EXPECT_LT(rotated.mean, ordered.mean);
        }
    }
}

// 3.5° from the horizontal and 3° from the vertical.
INSTANTIATE_TEST_SUITE_P(Angles, RotatedEdge, testing::Values(0.0613, 1.5184));

TEST(SamplePattern, SameBytesForOneAndTwoThreads) {
    for (int n : {2, 4}) {
        const Mesh m = scaled(scene(), n);
        Framebuffer one(32 * n, 24 * n), two(32 * n, 24 * n);
        ZBufferSettings s;
        s.clearTo = Vec3f(0.1f);
        ZBufferCounters c1, c2;
        s.threads = 1;
        renderZBufferSamples(m, one, n, SamplePattern::Rotated, s, defaultSurfaceShading(m), c1);
        s.threads = 2;
        renderZBufferSamples(m, two, n, SamplePattern::Rotated, s, defaultSurfaceShading(m), c2);
        EXPECT_EQ(one.color, two.color);
        EXPECT_EQ(one.depth, two.depth);
        EXPECT_EQ(one.primId, two.primId);
        EXPECT_EQ(c1, c2);
        const Framebuffer r1 =
            resolveSamples(one, n, ResolveFilter::Tent, 1, SamplePattern::Rotated);
        const Framebuffer r2 =
            resolveSamples(two, n, ResolveFilter::Tent, 2, SamplePattern::Rotated);
        EXPECT_EQ(r1.color, r2.color);
    }
}

TEST(SamplePattern, RotatedTentKeepsAConstantImage) {
    const int n = 4, w = 5, h = 3;
    Framebuffer fb(w * n, h * n, Vec3f(0.625f));
    const Framebuffer out = resolveSamples(fb, n, ResolveFilter::Tent, 1, SamplePattern::Rotated);
    for (const Vec3f& c : out.color)
        EXPECT_FLOAT_EQ(c.x, 0.625f); // borders renormalized
}

TEST(SamplePattern, RefusesWhatTheRotatedPassesCannotDraw) {
    const Mesh m = scaled(scene(), 3);
    Framebuffer fb(32 * 3, 24 * 3);
    ZBufferCounters c;
    const SurfaceShading shading = defaultSurfaceShading(m);
    EXPECT_THROW(
        renderZBufferSamples(m, fb, 3, SamplePattern::Rotated, ZBufferSettings{}, shading, c),
        InputError); // not a power of two
    ZBufferSettings fine;
    fine.raster.subpixelBits = 15;
    Framebuffer fb4(32 * 4, 24 * 4);
    EXPECT_THROW(renderZBufferSamples(m, fb4, 4, SamplePattern::Rotated, fine, shading, c),
                 InputError); // 15 + 2 bits
    ZBufferSettings scissored;
    scissored.raster.scissor = PixelRect{0, 0, 8, 8};
    EXPECT_THROW(renderZBufferSamples(m, fb4, 4, SamplePattern::Rotated, scissored, shading, c),
                 InputError);
}

} // namespace
} // namespace rf
