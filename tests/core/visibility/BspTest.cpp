// BSP tree in screen space: the three sticks and piercing triangles rendered exactly (against
// ray casting), pieces that keep their face ids and perspective-correct weights, no cracks
// (the pieces of a triangle cover exactly its pixels), threads and degenerate input.
#include "core/visibility/Bsp.h"

#include "core/Error.h"
#include "core/visibility/Overlap2D.h"
#include "core/visibility/Painter.h"
#include "core/visibility/Raycast.h"
#include "tests/core/visibility/VisibilityScenes.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace rf {
namespace {

using namespace rf::testing;

BspCounters bsp(const Mesh& m, Framebuffer& fb, BspSettings s = {}) {
    BspCounters c;
    renderBsp(m, fb, s, defaultFragmentShader(m), c);
    return c;
}

Framebuffer raycastOf(const Mesh& m, int w, int h) {
    Framebuffer fb(w, h);
    RaycastCounters c;
    renderRaycast(m, fb, {}, defaultFragmentShader(m), c);
    return fb;
}

// Pixels whose ids differ between a and b and whose centre is not within eps of an edge of
// either triangle.
int unexplainedMismatches(const Mesh& m, const Framebuffer& a, const Framebuffer& b, double eps,
                          int* mismatches) {
    int bad = 0;
    *mismatches = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const size_t i = a.index(x, y);
            if (a.primId[i] == b.primId[i])
                continue;
            ++*mismatches;
            bool near = false;
            for (int32_t id : {a.primId[i], b.primId[i]})
                if (id >= 0)
                    near = near || nearEdgeOf(m, faceOfId(m, id), x, y, eps);
            bad += !near;
        }
    return bad;
}

TEST(BspCycles, ThreeSticksMatchRayCasting) {
    const int size = 128;
    for (Sticks kind : {Sticks::QuadIdPerTriangle, Sticks::OneTriangle}) {
        Mesh m = threeSticks(size, kind);
        snapToGrid(m, 8); // the kernel's snapping is then exact: same geometry as the rays
        Framebuffer fb(size, size);
        const BspCounters c = bsp(m, fb);
        EXPECT_GE(c.splits, 1u); // a cycle cannot be ordered without cutting
        const Framebuffer exact = raycastOf(m, size, size);
        int mismatches = 0;
        EXPECT_EQ(unexplainedMismatches(m, fb, exact, 1e-9, &mismatches), 0);
        EXPECT_EQ(mismatches, 0);
        // The painter, on the same input, gets a crossing wrong.
        Framebuffer painted(size, size);
        PainterCounters pc;
        renderPainter(m, painted, {}, defaultFragmentShader(m), pc);
        EXPECT_NE(painted.primId, exact.primId);
    }
}

TEST(BspSplitter, BothChoicesMatchRayCastingOnInterpenetratingTriangles) {
    // 400 triangles at random slopes through each other: either splitter gives an exact order;
    // the trees, and so the cuts, differ.
    Mesh m = screenMesh();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (uint32_t k = 0; k < 400; ++k) {
        const double x = 100 * u(rng), y = 100 * u(rng);
        addTriangle(m, {x, y, 0.1 + 0.8 * u(rng), 1},
                    {x + 30 * u(rng), y + 5, 0.1 + 0.8 * u(rng), 1},
                    {x + 3, y + 30 * u(rng), 0.1 + 0.8 * u(rng), 1}, k);
    }
    for (Vec4& p : m.positions)
        p.w = wOfDepth(p.z);
    snapToGrid(m, 8);
    const Framebuffer exact = raycastOf(m, 128, 128);
    std::map<BspSplitter, BspCounters> counters;
    for (BspSplitter splitter : {BspSplitter::First, BspSplitter::FewestCuts}) {
        Framebuffer fb(128, 128);
        BspSettings s;
        s.splitter = splitter;
        counters[splitter] = bsp(m, fb, s);
        EXPECT_GE(counters[splitter].splits, 1u);
        int mismatches = 0;
        EXPECT_EQ(unexplainedMismatches(m, fb, exact, 1e-6, &mismatches), 0)
            << int(splitter) << ", " << mismatches << " pixels differ";
    }
    EXPECT_NE(counters[BspSplitter::First].splits, counters[BspSplitter::FewestCuts].splits);
}

TEST(BspCycles, PiercingTrianglesMatchRayCastingAwayFromTheIntersection) {
    // Two triangles crossing each other along a line, and a third over both.
    Mesh m = screenMesh();
    addTriangle(m, {4, 4, 0.2, 1}, {60, 10, 0.8, 1}, {10, 60, 0.2, 1}, 0);
    addTriangle(m, {60, 4, 0.5, 1}, {60, 60, 0.5, 1}, {2, 30, 0.5, 1}, 1);
    addTriangle(m, {30, 0, 0.6, 1}, {64, 40, 0.1, 1}, {40, 64, 0.6, 1}, 2);
    for (Vec4& p : m.positions)
        p.w = wOfDepth(p.z); // the w a perspective camera gives these depths
    snapToGrid(m, 8);
    Framebuffer fb(64, 64);
    const BspCounters c = bsp(m, fb);
    EXPECT_GE(c.splits, 1u);
    const Framebuffer exact = raycastOf(m, 64, 64);
    int diff = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const size_t i = fb.index(x, y);
            if (fb.primId[i] == exact.primId[i])
                continue;
            // Allowed only where the two depths are within rounding of each other, or where
            // the centre lies exactly on an edge: the BSP's pieces are drawn by the z-buffer's
            // kernel (top-left rule), the ray caster's triangles are closed.
            bool onEdge = false;
            for (int32_t id : {fb.primId[i], exact.primId[i]})
                if (id >= 0)
                    onEdge = onEdge || nearEdgeOf(m, faceOfId(m, id), x, y, 1e-9);
            const double dz = std::abs(fb.depth[i] - exact.depth[i]);
            diff += dz > 1e-9 && !onEdge;
        }
    EXPECT_EQ(diff, 0);
}

TEST(BspPieces, KeepFaceIdsAreaAndPerspectiveCorrectWeights) {
    // Torus seen in perspective: many splits. Pieces of a face tile it (same total area),
    // carry its id, and their vertices satisfy w = Σ b_i w_i, x = Σ b_i w_i x_i / w (weights
    // affine in camera space).
    Mesh m = perspectiveScreenMesh(makeTorus(1.0, 0.4, 24, 12), Vec3(0), 3.5, 160, 120);
    for (uint32_t& id : m.faceIds)
        id += 1000;
    std::vector<uint32_t> faces;
    for (uint32_t f = 0; f < m.triangleCount(); ++f) {
        Vec4 v[3];
        gatherTriangle(m, f, v);
        DepthPlane p;
        if (depthPlaneOf(v, p))
            faces.push_back(f);
    }
    const BspTree tree = buildBsp(m, faces);
    EXPECT_GT(tree.splits, 10u);
    EXPECT_GT(tree.nodePieces.size(), faces.size() + tree.splits); // a split leaves 2 or 3
    std::map<uint32_t, double> area;
    double worstW = 0, worstX = 0;
    for (uint32_t pi : tree.backToFront()) {
        const BspPiece& p = tree.pieces[pi];
        area[p.face] += std::abs(0.5 * doubledArea2D(p.v));
        Vec4 src[3];
        gatherTriangle(m, p.face, src);
        for (int k = 0; k < 3; ++k) {
            const Vec3& b = p.bary[k];
            EXPECT_NEAR(b.x + b.y + b.z, 1.0, 1e-12);
            const double w = b.x * src[0].w + b.y * src[1].w + b.z * src[2].w;
            const double x = (b.x * src[0].w * src[0].x + b.y * src[1].w * src[1].x +
                              b.z * src[2].w * src[2].x) /
                             w;
            worstW = std::max(worstW, std::abs(w - p.v[k].w) / p.v[k].w);
            worstX = std::max(worstX, std::abs(x - p.v[k].x));
        }
    }
    EXPECT_LT(worstW, 1e-12);
    EXPECT_LT(worstX, 1e-9);
    for (uint32_t f : faces) {
        Vec4 v[3];
        gatherTriangle(m, f, v);
        const double a = std::abs(0.5 * doubledArea2D(v));
        EXPECT_NEAR(area[f], a, 1e-9 * a + 1e-12) << f;
    }
    const Mesh split = bspSplitMesh(m, tree);
    ASSERT_EQ(split.triangleCount(), tree.nodePieces.size());
    ASSERT_EQ(split.colors.size(), split.positions.size());
    for (size_t i = 0; i < split.triangleCount(); ++i)
        EXPECT_EQ(split.faceIds[i], m.faceIds[tree.pieces[tree.backToFront()[i]].face]);
}

TEST(BspCracks, PiecesCoverExactlyThePixelsOfTheirTriangles) {
    // Two interpenetrating tessellated planes (shared edges everywhere) and a torus: the BSP
    // draws each source triangle's pixels once in total over its pieces, so it writes the
    // same fragments as the z-buffer and covers every pixel the mesh covers.
    const int W = 200, H = 150;
    Mesh a = screenMesh(), b = screenMesh();
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) {
            const double x0 = 20 + 20 * i, y0 = 10 + 15 * j;
            const auto za = [](double x) { return 0.2 + 0.6 * (x - 20) / 160; };
            const auto zb = [](double y) { return 0.8 - 0.6 * (y - 10) / 120; };
            addTriangle(a, {x0, y0, za(x0), 1}, {x0, y0 + 15, za(x0), 1},
                        {x0 + 20, y0 + 15, za(x0 + 20), 1}, uint32_t(2 * (8 * j + i)));
            addTriangle(a, {x0, y0, za(x0), 1}, {x0 + 20, y0 + 15, za(x0 + 20), 1},
                        {x0 + 20, y0, za(x0 + 20), 1}, uint32_t(2 * (8 * j + i) + 1));
            addTriangle(b, {x0 + 7, y0, zb(y0), 1}, {x0 + 7, y0 + 15, zb(y0 + 15), 1},
                        {x0 + 27, y0 + 15, zb(y0 + 15), 1}, uint32_t(2 * (8 * j + i)));
            addTriangle(b, {x0 + 7, y0, zb(y0), 1}, {x0 + 27, y0 + 15, zb(y0 + 15), 1},
                        {x0 + 27, y0, zb(y0), 1}, uint32_t(2 * (8 * j + i) + 1));
        }
    const Mesh torus = perspectiveScreenMesh(makeTorus(1.0, 0.4, 24, 12), Vec3(0), 3.5, W, H);
    a.colors.assign(a.positions.size(), Vec3(0.8, 0.3, 0.2));
    b.colors.assign(b.positions.size(), Vec3(0.2, 0.3, 0.8));
    const Mesh m = concat(concat(a, b), torus);
    Framebuffer fb(W, H);
    const BspCounters c = bsp(m, fb);
    EXPECT_GT(c.splits, 100u);
    ZBufferCounters zc;
    const Framebuffer zb = zbufferOf(m, W, H, 8, &zc);
    EXPECT_EQ(c.fragments, zc.fragments);
    int holes = 0, extra = 0;
    for (size_t i = 0; i < fb.primId.size(); ++i) {
        holes += zb.primId[i] >= 0 && fb.primId[i] < 0;
        extra += zb.primId[i] < 0 && fb.primId[i] >= 0;
    }
    EXPECT_EQ(holes, 0);
    EXPECT_EQ(extra, 0);
    // Visible ids agree with the z-buffer except where two surfaces meet in depth (float32).
    int differ = 0;
    for (size_t i = 0; i < fb.primId.size(); ++i)
        differ += fb.primId[i] != zb.primId[i] && std::abs(fb.depth[i] - zb.depth[i]) > 1e-6;
    EXPECT_EQ(differ, 0);
}

TEST(BspThreads, SameBytesForOneTwoFourThreads) {
    const Mesh m = perspectiveScreenMesh(makeTorus(1.0, 0.4, 32, 16), Vec3(0), 4.0, 200, 150);
    Framebuffer ref(200, 150);
    const BspCounters c1 = bsp(m, ref);
    for (int t : {2, 4}) {
        Framebuffer fb(200, 150);
        BspSettings s;
        s.threads = t;
        const BspCounters c = bsp(m, fb, s);
        EXPECT_TRUE(sameBytes(ref, fb)) << t;
        EXPECT_EQ(c.splits, c1.splits);
        EXPECT_EQ(c.fragments, c1.fragments);
    }
}

TEST(BspDegenerate, ZeroAreaAndSliversGiveNoNaN) {
    Mesh m = screenMesh();
    addTriangle(m, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, 0);
    addTriangle(m, {0, 0, 0.5, 1}, {10, 10, 0.5, 1}, {20, 20, 0.5, 1}, 1);
    addTriangle(m, {0, 0, 0.2, 1}, {30, 1e-7, 0.9, 1}, {60, 0.001, 0.4, 1}, 2);
    addTriangle(m, {0, 0, 0.9, 1}, {32, 0.003, 0.1, 1}, {0, 32, 0.5, 1}, 3);
    addTriangle(m, {32, 0, 0.1, 1}, {32, 32, 0.9, 1}, {0, 16, 0.5, 1}, 4);
    Framebuffer fb(32, 32);
    const BspCounters c = bsp(m, fb);
    EXPECT_TRUE(allFinite(fb));
    EXPECT_GE(c.degenerate, 2u);
    EXPECT_EQ(c.culled + c.degenerate + c.offscreen + c.inTree, c.trianglesIn);
}

std::vector<uint32_t> allFaces(const Mesh& m) {
    std::vector<uint32_t> faces(m.triangleCount());
    for (uint32_t f = 0; f < faces.size(); ++f)
        faces[f] = f;
    return faces;
}

TEST(BspEstimate, ChainsAndScatteredTrianglesAreEstimatedWithinAFactorOfTwo) {
    // Two level-4 spheres side by side (10,240 triangles, each sphere a chain: about n²/4
    // plane tests) and 12,000 small triangles at random constant depths (a balanced tree).
    const Mesh spheres =
        concat(perspectiveScreenMesh(makeIcosphere(4, 1.0), Vec3(-1.1, 0, 0), 4.0, 400, 300),
               perspectiveScreenMesh(makeIcosphere(4, 1.0), Vec3(1.1, 0, 0), 4.0, 400, 300));
    Mesh scattered = screenMesh();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (uint32_t k = 0; k < 12000; ++k) {
        const double x = 390 * u(rng), y = 290 * u(rng), z = 0.1 + 0.8 * u(rng);
        addTriangle(scattered, {x, y, z, 1}, {x + 9, y + 1, z, 1}, {x + 2, y + 8, z, 1}, k);
    }
    for (const Mesh* m : {&spheres, static_cast<const Mesh*>(&scattered)}) {
        const std::vector<uint32_t> faces = allFaces(*m);
        ASSERT_GE(faces.size(), kBspEstimateFrom);
        const BspEstimate e = estimateBsp(*m, faces);
        const BspTree tree = buildBsp(*m, faces);
        ASSERT_TRUE(e.sampled);
        EXPECT_GT(e.planeTests, 0.5 * double(tree.planeTests)) << m->triangleCount();
        EXPECT_LT(e.planeTests, 2.0 * double(tree.planeTests)) << m->triangleCount();
        EXPECT_GT(e.nodes, 0.5 * double(tree.nodes.size())) << m->triangleCount();
        EXPECT_LT(e.nodes, 2.0 * double(tree.nodes.size())) << m->triangleCount();
        // A chain grows as n², a balanced tree as about n log n.
        EXPECT_NEAR(e.exponent, m == &spheres ? 2.0 : 1.1, 0.25) << m->triangleCount();
    }
    // Below kBspEstimateFrom faces nothing is estimated.
    EXPECT_FALSE(estimateBsp(spheres, {0, 1, 2}).sampled);
}

TEST(BspEstimate, RefusesAboveMaxSecondsAndWarnsAboveTheWarningLevel) {
    // A level-6 sphere: a chain of 81,920 nodes, about 3·10⁹ plane tests, 45 s.
    const Mesh m = perspectiveScreenMesh(makeIcosphere(6, 1.0), Vec3(0), 3.0, 320, 240);
    Framebuffer fb(320, 240);
    BspSettings s;
    s.maxSeconds = 5;
    try {
        bsp(m, fb, s);
        ADD_FAILURE() << "not refused";
    } catch (const InputError& e) {
        const std::string what = e.what();
        // Of the 81,920, those with a pixel centre of their own at this size are in the tree.
        EXPECT_EQ(what.rfind("a BSP tree over 76270 triangles would take about 44 s (2.9e+09 "
                             "plane tests and 7.6e+04 nodes at 15 ns and 8 µs each; plane tests "
                             "grow as n^2.00 on this mesh, a chain as a convex mesh gives), more "
                             "than max_estimated_seconds = 5; raise max_estimated_seconds (0: no "
                             "limit) or use visibility.zbuffer or visibility.raycast",
                             0),
                  0u)
            << what;
    }
    EXPECT_TRUE(sameBytes(fb, Framebuffer(320, 240))); // refused before drawing anything

    // A flat grid of 2·64² coplanar triangles: one node, n plane tests, estimated as such.
    Mesh grid = screenMesh();
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
            const double x = 4.0 * i, y = 3.0 * j;
            const uint32_t id = uint32_t(2 * (64 * j + i));
            addTriangle(grid, {x, y, 0.5, 1}, {x, y + 3, 0.5, 1}, {x + 4, y + 3, 0.5, 1}, id);
            addTriangle(grid, {x, y, 0.5, 1}, {x + 4, y + 3, 0.5, 1}, {x + 4, y, 0.5, 1}, id + 1);
        }
    std::vector<std::string> warnings;
    s.maxSeconds = 1;
    s.warnSeconds = 1e-5;
    s.warn = [&](const std::string& w) { warnings.push_back(w); };
    Framebuffer gridFb(256, 192);
    const BspCounters c = bsp(grid, gridFb, s);
    EXPECT_EQ(c.nodes, 1u);
    EXPECT_EQ(c.planeTests, 8192u);
    EXPECT_NEAR(c.estimatedPlaneTests, 8192.0, 1.0);
    EXPECT_NEAR(c.estimatedNodes, 1.0, 1e-9);
    EXPECT_NEAR(c.estimatedSeconds, 8192 * kBspSecondsPerPlaneTest + kBspSecondsPerNode, 1e-9);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(
        warnings[0].rfind(
            "a BSP tree over 8192 triangles would take about 0 s (8.2e+03 "
            "plane tests and 1 nodes at 15 ns and 8 µs each; plane tests grow as n^1.00 on this "
            "mesh); building it",
            0),
        0u)
        << warnings[0];
    // Under the warning level, or with no limit at all, it says nothing.
    warnings.clear();
    s.warnSeconds = 1e-3;
    bsp(grid, gridFb, s);
    s.maxSeconds = 0;
    s.warnSeconds = 0;
    bsp(grid, gridFb, s);
    EXPECT_TRUE(warnings.empty());
}

TEST(BspInput, BadValuesThrowInputError) {
    Mesh m = screenMesh();
    addTriangle(m, {0, 0, 0.5, 1}, {10, 0, NAN, 1}, {0, 10, 0.5, 1}, 0);
    Framebuffer fb(16, 16);
    EXPECT_THROW(bsp(m, fb), InputError);
    m.positions[1].z = 0.5;
    m.positions[1].w = 0.0;
    EXPECT_THROW(bsp(m, fb), InputError);
}

} // namespace
} // namespace rf
