// Painter's algorithm: the exact pair order and Newell's tests on analytic pairs, the three
// sticks flagged as a cycle, equality with the z-buffer when depth ranges do not overlap,
// threads, the work cap, and degenerate input.
#include "core/visibility/Painter.h"

#include "core/Error.h"
#include "core/visibility/Raycast.h"
#include "tests/core/visibility/VisibilityScenes.h"

#include <gtest/gtest.h>

#include <random>

namespace rf {
namespace {

using namespace rf::testing;

PainterCounters paint(const Mesh& m, Framebuffer& fb, PainterSettings s = {}) {
    PainterCounters c;
    renderPainter(m, fb, s, defaultFragmentShader(m), c);
    return c;
}

TEST(PainterPairs, ConstantDepthQuadsOrderByDepth) {
    const Vec4 far[3] = {{0, 0, 0.8, 1}, {10, 0, 0.8, 1}, {0, 10, 0.8, 1}};
    const Vec4 near[3] = {{2, 2, 0.3, 1}, {12, 2, 0.3, 1}, {2, 12, 0.3, 1}};
    EXPECT_EQ(exactPairOrder(far, near), PairOrder::FirstBehind);
    EXPECT_EQ(exactPairOrder(near, far), PairOrder::SecondBehind);
    EXPECT_TRUE(newellAllowsFirst(far, near));  // test 3: far lies behind near's plane
    EXPECT_FALSE(newellAllowsFirst(near, far)); // every test fails: near must not go first
}

TEST(PainterPairs, SharedEdgeAndSeparateTrianglesAreDisjoint) {
    const Vec4 a[3] = {{0, 0, 0.5, 1}, {10, 0, 0.5, 1}, {0, 10, 0.5, 1}};
    const Vec4 b[3] = {{10, 0, 0.2, 1}, {10, 10, 0.9, 1}, {0, 10, 0.5, 1}}; // shares edge
    const Vec4 c[3] = {{20, 0, 0.1, 1}, {30, 0, 0.9, 1}, {20, 10, 0.3, 1}};
    EXPECT_EQ(exactPairOrder(a, b), PairOrder::Disjoint);
    EXPECT_EQ(exactPairOrder(a, c), PairOrder::Disjoint);
    EXPECT_TRUE(newellAllowsFirst(c, a)); // x extents disjoint
}

TEST(PainterPairs, PiercingTrianglesIntersectCoplanarDoNot) {
    // p tilts in depth along x from 0.2 to 0.8; q is flat at 0.5 over the same region.
    const Vec4 p[3] = {{0, 0, 0.2, 1}, {20, 0, 0.8, 1}, {0, 20, 0.2, 1}};
    const Vec4 q[3] = {{0, 0, 0.5, 1}, {20, 0, 0.5, 1}, {0, 20, 0.5, 1}};
    EXPECT_EQ(exactPairOrder(p, q), PairOrder::Intersecting);
    EXPECT_FALSE(newellAllowsFirst(p, q));
    EXPECT_FALSE(newellAllowsFirst(q, p));
    EXPECT_EQ(exactPairOrder(q, q), PairOrder::Coplanar);
}

TEST(PainterCycles, ThreeSticksAreFlaggedAndPaintedWrong) {
    const int size = 128;
    const Mesh m = threeSticks(size);
    for (PainterKey key : {PainterKey::Max, PainterKey::Min, PainterKey::Centroid}) {
        SCOPED_TRACE(painterKeyName(key));
        Framebuffer fb(size, size);
        PainterSettings s;
        s.key = key;
        const PainterCounters c = paint(m, fb, s);
        EXPECT_FALSE(c.capped);
        EXPECT_EQ(c.cyclicPairs, 0u);     // no stick pierces another
        EXPECT_GE(c.cyclicTriples, 1u);   // one triangle of each stick at every crossing
        EXPECT_GE(c.misorderedPairs, 1u); // whatever the key, one crossing is painted wrong
        EXPECT_EQ(c.cyclicOverlaps(), c.cyclicTriples);
        // The exact answer (ray casting) differs from the painting at that crossing.
        Framebuffer exact(size, size);
        RaycastCounters rc;
        renderRaycast(m, exact, {}, defaultFragmentShader(m), rc);
        int wrong = 0;
        for (size_t i = 0; i < fb.primId.size(); ++i)
            wrong += fb.primId[i] / 2 != exact.primId[i] / 2; // compare sticks, not halves
        EXPECT_GT(wrong, 50);
    }
}

TEST(PainterCycles, OneTrianglePerStickIsExactlyOneTriple) {
    const Mesh m = threeSticks(128, Sticks::OneTriangle);
    Framebuffer fb(128, 128);
    const PainterCounters c = paint(m, fb);
    EXPECT_EQ(c.overlappingPairs, 3u);
    EXPECT_EQ(c.depthOverlapPairs, 3u);
    EXPECT_EQ(c.cyclicTriples, 1u);
    EXPECT_EQ(c.cyclicPairs, 0u);
    // Any linear order breaks one or two of the three edges of a 3-cycle.
    EXPECT_GE(c.misorderedPairs, 1u);
    EXPECT_LE(c.misorderedPairs, 2u);
}

class PainterKeys : public ::testing::TestWithParam<PainterKey> {};

TEST_P(PainterKeys, EqualsZBufferWhenDepthRangesAreDisjoint) {
    // Tilted quads overlapping on screen, each within its own depth slab, in shuffled order.
    Mesh m = screenMesh();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> pos(0, 60), ext(8, 40);
    std::vector<int> slabs = {0, 1, 2, 3, 4, 5, 6, 7};
    std::shuffle(slabs.begin(), slabs.end(), rng);
    for (int i = 0; i < 8; ++i) {
        const double z = 0.1 + 0.1 * slabs[size_t(i)];
        const double x0 = pos(rng), y0 = pos(rng);
        addQuad(m, x0, y0, x0 + ext(rng), y0 + ext(rng), z, z + 0.08, uint32_t(2 * i));
        m.faceIds.back() = uint32_t(2 * i + 1);
    }
    snapToGrid(m, 8);
    for (size_t f = 0; f < m.triangleCount(); ++f)
        m.faceColors.push_back(Vec3(0.1 * double(f % 10), 0.5, 1.0 - 0.05 * double(f)));
    Framebuffer fb(100, 100);
    PainterSettings s;
    s.key = GetParam();
    const PainterCounters c = paint(m, fb, s);
    const Framebuffer zb = zbufferOf(m, 100, 100);
    EXPECT_EQ(fb.primId, zb.primId);
    EXPECT_EQ(std::memcmp(fb.color.data(), zb.color.data(), fb.color.size() * sizeof(Vec3f)), 0);
    for (size_t i = 0; i < fb.depth.size(); ++i)
        ASSERT_EQ(float(fb.depth[i]), float(zb.depth[i])) << i; // z-buffer stores float32
    EXPECT_EQ(c.misorderedPairs, 0u);
    EXPECT_EQ(c.cyclicOverlaps(), 0u);
    EXPECT_EQ(c.ambiguousPairs, 0u);
    EXPECT_GT(c.overlappingPairs, 5u);
    EXPECT_EQ(c.drawn, 16u);
}

TEST_P(PainterKeys, CulledSphereEqualsZBuffer) {
    // A closed convex mesh with back faces culled: no two drawn triangles overlap.
    Mesh m = perspectiveScreenMesh(makeIcosphere(3, 1.0), Vec3(0.2, -0.1, 0), 4.0, 160, 120);
    Framebuffer fb(160, 120);
    PainterSettings s;
    s.key = GetParam();
    s.cullBackFaces = true;
    const PainterCounters c = paint(m, fb, s);
    Framebuffer zb(160, 120);
    ZBufferSettings zs;
    zs.cullBackFaces = true;
    ZBufferCounters zc;
    renderZBuffer(m, zb, zs, defaultFragmentShader(m), zc);
    EXPECT_EQ(fb.primId, zb.primId);
    EXPECT_EQ(c.culled, zc.culled);
    // Front faces of a convex mesh do not overlap, except near-edge-on silhouette slivers
    // whose snapped winding kept them: they overlap a neighbour by a sliver holding no pixel
    // centre (the ids above are equal), whatever order the sort gives them.
    EXPECT_LE(c.overlappingPairs, 8u);
    EXPECT_LE(c.misorderedPairs, c.overlappingPairs);
    EXPECT_EQ(c.cyclicOverlaps(), 0u);
    EXPECT_EQ(c.overdraw, 0u);
}

INSTANTIATE_TEST_SUITE_P(Keys, PainterKeys,
                         ::testing::Values(PainterKey::Max, PainterKey::Min, PainterKey::Centroid),
                         [](const auto& p) { return std::string(painterKeyName(p.param)); });

TEST(PainterThreads, SameBytesForOneTwoFourThreads) {
    const Mesh m = perspectiveScreenMesh(makeTorus(1.0, 0.4, 32, 16), Vec3(0), 4.0, 200, 150);
    Framebuffer ref(200, 150);
    PainterCounters c1 = paint(m, ref);
    for (int t : {2, 4}) {
        Framebuffer fb(200, 150);
        PainterSettings s;
        s.threads = t;
        const PainterCounters c = paint(m, fb, s);
        EXPECT_TRUE(sameBytes(ref, fb)) << t;
        EXPECT_EQ(c.fragments, c1.fragments);
        EXPECT_EQ(c.ambiguousPairs, c1.ambiguousPairs);
    }
}

TEST(PainterCap, AnalysisStopsAtTheCapAndSaysSo) {
    const Mesh m = perspectiveScreenMesh(makeTorus(1.0, 0.4, 32, 16), Vec3(0), 4.0, 200, 150);
    Framebuffer fb(200, 150);
    PainterSettings s;
    s.maxPairTests = 10;
    std::vector<std::string> warnings;
    s.warn = [&](const std::string& w) { warnings.push_back(w); };
    const PainterCounters c = paint(m, fb, s);
    EXPECT_TRUE(c.capped);
    // Said before the analysis, with the estimate.
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(c.candidatePairs, 30286u);
    EXPECT_EQ(warnings[0], "the overlap analysis of " + std::to_string(c.drawn) +
                               " triangles would test about 7.6e+03 pairs (a quarter of its "
                               "3e+04 candidates, pixel boxes sharing a grid cell), more than "
                               "max_pair_tests = 10: it will stop there, after about 0 s, with "
                               "partial counts; set analyze to false to skip it, or raise "
                               "max_pair_tests for full counts");
    EXPECT_EQ(c.pairTests, 10u);
    Framebuffer full(200, 150);
    s.maxPairTests = PainterSettings{}.maxPairTests;
    const PainterCounters all = paint(m, full, s);
    EXPECT_FALSE(all.capped);
    EXPECT_EQ(warnings.size(), 1u);   // none under the cap
    EXPECT_TRUE(sameBytes(fb, full)); // the cap limits the analysis, never the picture
    // The estimate made before the analysis bounds its pair tests (a pair sharing several
    // cells is counted in each), and is the same whether the analysis is capped or not.
    EXPECT_GE(all.candidatePairs, all.pairTests);
    EXPECT_EQ(c.candidatePairs, all.candidatePairs);
}

TEST(PainterDegenerate, ZeroAreaAndSliversGiveNoNaN) {
    Mesh m = screenMesh();
    addTriangle(m, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, 0);             // a point
    addTriangle(m, {0, 0, 0.5, 1}, {10, 10, 0.5, 1}, {20, 20, 0.5, 1}, 1);         // collinear
    addTriangle(m, {0, 0, 0.2, 1}, {30, 1e-7, 0.9, 1}, {60, 0.001, 0.4, 1}, 2);    // sliver
    addTriangle(m, {1.2, 1.2, 0.3, 1}, {1.3, 1.2, 0.3, 1}, {1.2, 1.3, 0.3, 1}, 3); // sub-pixel
    addTriangle(m, {0, 0, 0.3, 1}, {32, 0, 0.3, 1}, {0, 32, 0.7, 1}, 4);
    Framebuffer fb(32, 32);
    const PainterCounters c = paint(m, fb);
    EXPECT_TRUE(allFinite(fb));
    EXPECT_GE(c.degenerate, 2u);
    EXPECT_EQ(c.culled + c.degenerate + c.offscreen + c.drawn, c.trianglesIn);
}

TEST(PainterInput, BadValuesThrowInputError) {
    Mesh m = screenMesh();
    addTriangle(m, {0, 0, 0.5, 1}, {10, 0, NAN, 1}, {0, 10, 0.5, 1}, 0);
    Framebuffer fb(16, 16);
    EXPECT_THROW(paint(m, fb), InputError);
    m.positions[1].z = 0.5;
    m.positions[2].w = 0.0;
    EXPECT_THROW(paint(m, fb), InputError);
    m.positions[2].w = 1.0;
    m.indices[2] = 9;
    EXPECT_THROW(paint(m, fb), InputError);
}

} // namespace
} // namespace rf
