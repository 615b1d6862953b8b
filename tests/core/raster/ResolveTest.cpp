// Supersampling: the resolve's filters, and anti-aliasing measured against the exact area a
// triangle covers in each pixel, with the error shrinking as the samples grow.
#include "core/raster/Resolve.h"

#include "core/Error.h"
#include "core/raster/ZBuffer.h"
#include "tests/core/raster/CoveredArea.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rf {
namespace {

Framebuffer samplesOf(int w, int h, const std::vector<float>& gray) {
    Framebuffer fb(w, h);
    for (size_t i = 0; i < gray.size(); ++i) {
        fb.color[i] = Vec3f(gray[i]);
        fb.depth[i] = 0.01 * double(i);
        fb.primId[i] = int32_t(i);
    }
    return fb;
}

TEST(Resolve, BoxIsTheMeanOfEachBlockAndKeepsTheSampleAtHalfN) {
    // 4×2 samples, 2×2 per pixel: pixels of samples {0,1,4,5} and {2,3,6,7}.
    Framebuffer fb = samplesOf(4, 2, {0.0f, 0.25f, 1.0f, 1.0f, 0.5f, 0.75f, 0.0f, 1.0f});
    fb.overflow[7] = 1;
    const Framebuffer out = resolveSamples(fb, 2, ResolveFilter::Box);
    ASSERT_EQ(out.width, 2);
    ASSERT_EQ(out.height, 1);
    EXPECT_EQ(out.color[0], Vec3f(float((0.0 + 0.25 + 0.5 + 0.75) / 4)));
    EXPECT_EQ(out.color[1], Vec3f(float((1.0 + 1.0 + 0.0 + 1.0) / 4)));
    EXPECT_EQ(out.overflow[0], 0);
    EXPECT_EQ(out.overflow[1], 1); // any sample of the pixel
    // The sample at (1, 1) of each block: the one right of and below the centre.
    EXPECT_EQ(out.primId[0], 5);
    EXPECT_EQ(out.primId[1], 7);
    EXPECT_EQ(out.depth[1], fb.depth[7]);
    EXPECT_TRUE(out.triangle.empty());
    // n = 1: the same framebuffer.
    const Framebuffer same = resolveSamples(fb, 1, ResolveFilter::Tent);
    EXPECT_EQ(same.color, fb.color);
    EXPECT_EQ(same.primId, fb.primId);
}

TEST(Resolve, TentKeepsAConstantImageAndWeighsNeighboursByDistance) {
    const int n = 3, w = 4, h = 3;
    std::vector<float> flat(size_t(w * n * h * n), 0.625f);
    const Framebuffer constant =
        resolveSamples(samplesOf(w * n, h * n, flat), n, ResolveFilter::Tent);
    for (const Vec3f& c : constant.color)
        EXPECT_FLOAT_EQ(c.x, 0.625f); // borders renormalized
    // One bright sample column right of pixel 1's block: pixel 2 (it holds it) gets the most,
    // pixel 1 some, pixel 0 none (beyond one pixel from its centre).
    std::vector<float> line(size_t(w * n * h * n), 0.0f);
    for (int y = 0; y < h * n; ++y)
        line[size_t(y * w * n + 2 * n)] = 1.0f;
    const Framebuffer out = resolveSamples(samplesOf(w * n, h * n, line), n, ResolveFilter::Tent);
    EXPECT_EQ(out.color[1 * size_t(w) + 0].x, 0.0f);
    EXPECT_GT(out.color[1 * size_t(w) + 1].x, 0.0f);
    EXPECT_GT(out.color[1 * size_t(w) + 2].x, out.color[1 * size_t(w) + 1].x);
    EXPECT_EQ(out.color[1 * size_t(w) + 3].x, 0.0f);
}

TEST(Resolve, RefusesASizeThatIsNoMultiple) {
    EXPECT_THROW(resolveSamples(Framebuffer(5, 4), 2, ResolveFilter::Box), InputError);
    EXPECT_THROW(resolveSamples(Framebuffer(4, 4), 0, ResolveFilter::Box), InputError);
}

// The area of the triangle inside the unit pixel square at (px, py) (CoveredArea.h).
long double coveredArea(const long double (*tri)[2], int px, int py) {
    return test::coveredArea({{{tri[0][0], tri[0][1]}, {tri[1][0], tri[1][1]}, {tri[2][0], tri[2][1]}}},
                             px, py);
}

// A white triangle with edges at 17°, 63° and 131° on black, drawn with n × n samples per pixel
// and box-resolved: the mean error of each pixel's grey against the area the triangle covers
// in it, over the pixels its edges cross.
double edgeError(int n) {
    const int w = 48, h = 40;
    const long double tri[3][2] = {{3.25L, 4.5L}, {44.0L, 16.9L}, {11.3L, 37.6L}};
    Mesh m;
    m.space = Space::Screen;
    for (const auto& p : tri)
        m.positions.push_back(Vec4(double(p[0]) * n, double(p[1]) * n, 0.5, 1.0));
    m.indices = {0, 1, 2};
    m.faceColors = {Vec3(1.0)};
    Framebuffer fb(w * n, h * n);
    ZBufferCounters counters;
    renderZBuffer(m, fb, ZBufferSettings{}, defaultSurfaceShading(m), counters);
    const Framebuffer out = resolveSamples(fb, n, ResolveFilter::Box);
    double sum = 0;
    int edgePixels = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const long double area = coveredArea(tri, x, y);
            if (area <= 0 || area >= 1)
                continue; // inside or outside: every sample agrees
            sum += std::abs(double(out.color[size_t(y * w + x)].x) - double(area));
            ++edgePixels;
        }
    EXPECT_GT(edgePixels, 100);
    return sum / edgePixels;
}

TEST(Resolve, EdgeCoverageApproachesTheExactAreaAsSamplesGrow) {
    const double e1 = edgeError(1), e2 = edgeError(2), e4 = edgeError(4), e8 = edgeError(8);
    // One sample: a pixel is all in or all out, off by the area on the other side of the
    // edge, about a quarter on average.
    EXPECT_GT(e1, 0.15);
    EXPECT_LT(e2, 0.75 * e1);
    EXPECT_LT(e4, 0.75 * e2);
    EXPECT_LT(e8, 0.75 * e4);
    EXPECT_LT(e8, 0.03); // 64 samples: within a few of them
}

TEST(Resolve, AWatertightMeshCoversEverySampleOnce) {
    // A 5 × 4 grid of quads, two triangles each, over the whole 20 × 16-pixel frame, at 3 × 3
    // samples: every sample centre in exactly one triangle.
    const int n = 3, w = 20, h = 16, gx = 5, gy = 4;
    Mesh m;
    m.space = Space::Screen;
    for (int j = 0; j <= gy; ++j)
        for (int i = 0; i <= gx; ++i)
            m.positions.push_back(Vec4(double(i * w * n) / gx + (i % 2 ? 0.37 : 0.0),
                                       double(j * h * n) / gy + (j % 2 ? 0.21 : 0.0), 0.5, 1.0));
    for (int j = 0; j < gy; ++j)
        for (int i = 0; i < gx; ++i) {
            const uint32_t a = uint32_t(j * (gx + 1) + i), b = a + 1, c = a + gx + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, d, a, d, b});
        }
    m.faceColors.assign(m.triangleCount(), Vec3(1.0));
    Framebuffer fb(w * n, h * n);
    ZBufferCounters c;
    renderZBuffer(m, fb, ZBufferSettings{}, defaultSurfaceShading(m), c);
    EXPECT_EQ(c.fragments, uint64_t(w * n * h * n)); // none twice, none missed
    EXPECT_EQ(c.overdraw, 0u);
    const Framebuffer out = resolveSamples(fb, n, ResolveFilter::Box);
    for (const Vec3f& col : out.color)
        ASSERT_EQ(col, Vec3f(1.0f));
}

} // namespace
} // namespace rf
