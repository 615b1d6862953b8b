// Ray casting in screen space: point-in-triangle weights and ties, watertight fans and grids at
// many angles, the nearest hit against the camera-space intersection, the BVH against brute
// force, agreement with the float32 z-buffer except on edge pixels, threads, degenerate input.
#include "core/visibility/Raycast.h"

#include "core/Error.h"
#include "tests/core/visibility/VisibilityScenes.h"

#include <gtest/gtest.h>

#include <random>

namespace rf {
namespace {

using namespace rf::testing;

RaycastCounters cast(const Mesh& m, Framebuffer& fb, RaycastSettings s = {}) {
    RaycastCounters c;
    renderRaycast(m, fb, s, defaultFragmentShader(m), c);
    return c;
}

TEST(RaycastPoint, CentroidHasEqualWeights) {
    const Vec4 v[3] = {{0, 0, 0.5, 1}, {9, 0, 0.5, 1}, {0, 9, 0.5, 1}};
    double l[3];
    ASSERT_TRUE(pointInScreenTriangle(v, 3, 3, l));
    for (double x : l)
        EXPECT_NEAR(x, 1.0 / 3.0, 1e-15);
    EXPECT_FALSE(pointInScreenTriangle(v, 6, 6, l)); // beyond the hypotenuse x + y = 9
    // The same triangle wound the other way gives the same weights per vertex.
    const Vec4 w[3] = {v[0], v[2], v[1]};
    ASSERT_TRUE(pointInScreenTriangle(w, 1, 2, l));
    EXPECT_NEAR(l[1], 2.0 / 9.0, 1e-15); // vertex (0, 9): y / 9
    EXPECT_NEAR(l[2], 1.0 / 9.0, 1e-15); // vertex (9, 0): x / 9
}

// Watertight: a point on an edge shared by two triangles is in both (the edge is evaluated to
// exactly opposite values from the two sides, so neither can miss it), and the renderer
// reports exactly one of them (the lower face at equal depth).
TEST(RaycastPoint, CentreOnASharedEdgeIsInBothAndRenderedOnce) {
    // Two triangles sharing the diagonal (0,0)–(8,8), which holds the point (2.5, 2.5).
    const Vec4 a[3] = {{0, 0, 0.5, 1}, {8, 0, 0.5, 1}, {8, 8, 0.5, 1}};
    const Vec4 b[3] = {{0, 0, 0.5, 1}, {8, 8, 0.5, 1}, {0, 8, 0.5, 1}};
    double l[3];
    for (double t : {0.5, 2.5, 4.5, 7.5}) {
        EXPECT_TRUE(pointInScreenTriangle(a, t, t, l)) << t;
        EXPECT_TRUE(pointInScreenTriangle(b, t, t, l)) << t;
        EXPECT_FALSE(pointInScreenTriangle(a, t - 0.25, t, l)) << t; // just off the edge
        EXPECT_TRUE(pointInScreenTriangle(b, t - 0.25, t, l)) << t;
    }
    Mesh m;
    m.space = Space::Screen;
    m.positions = std::vector<Vec4>{{0, 0, 0.5, 1}, {8, 0, 0.5, 1}, {8, 8, 0.5, 1}, {0, 8, 0.5, 1}};
    m.indices = std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
    for (int k = 0; k < 8; ++k) {
        const RayHit h = castRayBruteForce(m, k, k); // (k + ½, k + ½) is on the diagonal
        EXPECT_TRUE(h.hit) << k;
        EXPECT_EQ(h.face, 0u) << k;
    }
    // Shared vertical edge through centres.
    const Vec4 c[3] = {{2.5, 0, 0.5, 1}, {2.5, 8, 0.5, 1}, {6, 4, 0.5, 1}};
    const Vec4 d[3] = {{2.5, 0, 0.5, 1}, {-1, 4, 0.5, 1}, {2.5, 8, 0.5, 1}};
    EXPECT_TRUE(pointInScreenTriangle(c, 2.5, 3.5, l));
    EXPECT_TRUE(pointInScreenTriangle(d, 2.5, 3.5, l));
}

// A ray through the mesh's outer boundary hits: an axis-aligned rectangle whose four edges
// run through pixel centres covers the centres on all four edges and its corners (the
// rasterizer's top-left rule would drop the right and bottom ones).
TEST(RaycastWatertight, RaysThroughTheOuterBoundaryHit) {
    Mesh m;
    m.space = Space::Screen;
    m.positions = std::vector<Vec4>{
        {2.5, 1.5, 0.5, 1}, {9.5, 1.5, 0.5, 1}, {9.5, 6.5, 0.5, 1}, {2.5, 6.5, 0.5, 1}};
    m.indices = std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
    int hits = 0;
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 12; ++x) {
            const bool inside = x >= 2 && x <= 9 && y >= 1 && y <= 6;
            const RayHit h = castRayBruteForce(m, x, y);
            EXPECT_EQ(h.hit, inside) << x << ", " << y;
            hits += h.hit;
        }
    EXPECT_EQ(hits, 8 * 6);
    // The same through the BVH-accelerated renderer, with both windings.
    for (bool flip : {false, true}) {
        Mesh r = m;
        if (flip)
            r.indices = std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
        Framebuffer fb(12, 10);
        RaycastCounters c;
        RaycastSettings s;
        renderRaycast(r, fb, s, defaultFragmentShader(r), c);
        EXPECT_EQ(c.hits, uint64_t(8 * 6));
        for (int y = 0; y < 10; ++y)
            for (int x = 0; x < 12; ++x)
                EXPECT_EQ(fb.primId[fb.index(x, y)] >= 0, x >= 2 && x <= 9 && y >= 1 && y <= 6);
    }
}

// Every pixel centre strictly inside the fan's outline is covered by at least one triangle (by
// more only when it lies exactly on a spoke or a grid line), and none outside.
TEST(RaycastWatertight, FansAndGridsAtManyAnglesCoverEachCentreOnce) {
    const double pi = std::acos(-1.0);
    for (int step = 0; step < 24; ++step) {
        const double angle = step * pi / 37.0;
        // A fan of 11 triangles around (32.5, 32.5) (a pixel centre) inside a circle.
        std::vector<std::array<Vec4, 3>> tris;
        const int spokes = 11;
        std::vector<Vec4> rim;
        for (int k = 0; k < spokes; ++k) {
            const double t = angle + 2 * pi * k / spokes;
            rim.push_back(Vec4(32.5 + 25 * std::cos(t), 32.5 + 25 * std::sin(t), 0.5, 1));
        }
        for (int k = 0; k < spokes; ++k)
            tris.push_back(
                {Vec4(32.5, 32.5, 0.5, 1), rim[size_t(k)], rim[size_t((k + 1) % spokes)]});
        // A rotated 6×6 grid of quads (two triangles each) centred on (96, 32).
        const Vec2 ux(std::cos(angle), std::sin(angle)), uy(-std::sin(angle), std::cos(angle));
        const auto g = [&](int i, int j) {
            const Vec2 p = Vec2(96, 32) + (i - 3) * 7.0 * ux + (j - 3) * 7.0 * uy;
            return Vec4(p.x, p.y, 0.5, 1);
        };
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) {
                tris.push_back({g(i, j), g(i + 1, j), g(i + 1, j + 1)});
                tris.push_back({g(i, j), g(i + 1, j + 1), g(i, j + 1)});
            }
        int doubled = 0, holes = 0, outside = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 128; ++x) {
                const double px = x + 0.5, py = y + 0.5;
                int n = 0;
                double l[3];
                for (const auto& t : tris)
                    n += pointInScreenTriangle(t.data(), px, py, l);
                // Inside the outline: the polygon of the rim, or the grid square.
                bool inFan = true, onOutline = false;
                for (int k = 0; k < spokes; ++k) {
                    const Vec4& a = rim[size_t(k)];
                    const Vec4& b = rim[size_t((k + 1) % spokes)];
                    const double e = (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
                    inFan = inFan && e > 0;
                    onOutline = onOutline || segmentDistance(a, b, px, py) < 1e-9;
                }
                const Vec2 q = Vec2(px - 96, py - 32);
                const double gu = glm::dot(q, ux), gv = glm::dot(q, uy);
                const bool inGrid = std::abs(gu) < 21 && std::abs(gv) < 21;
                onOutline = onOutline ||
                            (std::abs(std::abs(gu) - 21) < 1e-9 && std::abs(gv) <= 21) ||
                            (std::abs(std::abs(gv) - 21) < 1e-9 && std::abs(gu) <= 21);
                if (onOutline)
                    continue;
                if (inFan || inGrid) {
                    // More than one only on a shared edge: then every extra triangle has the
                    // centre on one of its edges.
                    if (n > 1) {
                        int onEdge = 0;
                        for (const auto& t : tris)
                            if (pointInScreenTriangle(t.data(), px, py, l) &&
                                (l[0] == 0.0 || l[1] == 0.0 || l[2] == 0.0))
                                ++onEdge;
                        doubled += onEdge < n - 1 ? 1 : 0;
                    }
                    holes += n == 0;
                } else {
                    outside += n != 0;
                }
            }
        EXPECT_EQ(doubled, 0) << "angle step " << step;
        EXPECT_EQ(holes, 0) << "angle step " << step;
        EXPECT_EQ(outside, 0) << "angle step " << step;
    }
}

TEST(RaycastNearest, MatchesTheCameraSpaceRayIntersection) {
    // A camera-space triangle, projected by hand (fovy 90°, 64×64, near 1, far 10); for each
    // pixel hit, 1/invW must equal the depth t at which the eye ray through the pixel centre
    // meets the triangle's plane, computed in long double in camera space.
    const Vec3 pc[3] = {{-2, -1.5, -3}, {2.5, -1, -6}, {-0.5, 2.5, -4.5}};
    const double n = 1, f = 10;
    Mesh m = screenMesh();
    std::vector<Vec4> sv;
    for (const Vec3& p : pc) {
        const double w = -p.z;
        const double zn = ((f + n) / (n - f) * p.z + 2 * f * n / (n - f)) / w;
        sv.push_back(Vec4((p.x / w + 1) * 32, (1 - p.y / w) * 32, (zn + 1) / 2, w));
    }
    addTriangle(m, sv[0], sv[1], sv[2], 0);
    using LD = long double;
    const LD e1[3] = {LD(pc[1].x) - pc[0].x, LD(pc[1].y) - pc[0].y, LD(pc[1].z) - pc[0].z};
    const LD e2[3] = {LD(pc[2].x) - pc[0].x, LD(pc[2].y) - pc[0].y, LD(pc[2].z) - pc[0].z};
    const LD nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
    int tested = 0;
    double worst = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const RayHit h = castRayBruteForce(m, x, y);
            if (!h.hit)
                continue;
            // Eye ray direction for the pixel centre: (x_ndc, y_ndc, −1) in camera space.
            const LD dir[3] = {LD(x + 0.5) / 32 - 1, 1 - LD(y + 0.5) / 32, -1};
            const LD t = (nrm[0] * pc[0].x + nrm[1] * pc[0].y + nrm[2] * pc[0].z) /
                         (nrm[0] * dir[0] + nrm[1] * dir[1] + nrm[2] * dir[2]);
            // The hit point's camera depth is t (dir.z = −1) and equals Σ b_i w_i.
            const double w = 1.0 / h.invW;
            worst = std::max(worst, double(std::abs(w - double(t)) / t));
            const double wb = h.b[0] * sv[0].w + h.b[1] * sv[1].w + h.b[2] * sv[2].w;
            EXPECT_NEAR(wb, double(t), 1e-12 * double(t));
            ++tested;
        }
    EXPECT_GT(tested, 300);
    EXPECT_LT(worst, 1e-13);
}

TEST(RaycastNearest, OrthographicPicksTheSmallerDepthThenTheLowerFace) {
    Mesh m = screenMesh();
    addQuad(m, 0, 0, 16, 16, 0.6, 0.6, 0);
    addQuad(m, 4, 4, 12, 12, 0.4, 0.4, 1);
    addQuad(m, 0, 0, 8, 8, 0.4, 0.4, 2); // ties with face 1 where they overlap
    Framebuffer fb(16, 16);
    cast(m, fb);
    EXPECT_EQ(fb.primId[fb.index(14, 14)], 0);
    EXPECT_EQ(fb.primId[fb.index(10, 10)], 1);
    EXPECT_EQ(fb.primId[fb.index(5, 5)], 1); // equal depth: the earlier triangle wins
    EXPECT_EQ(fb.primId[fb.index(1, 1)], 2);
    EXPECT_DOUBLE_EQ(fb.depth[fb.index(10, 10)], 0.4);
}

TEST(RaycastBvh, EqualsBruteForceOnARandomSoupForEveryLeafSize) {
    Mesh m = screenMesh();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-10, 90), z(-0.1, 1.1), w(0.5, 4);
    for (uint32_t i = 0; i < 300; ++i) {
        const Vec4 a(u(rng), u(rng), z(rng), w(rng));
        const Vec4 b = a + Vec4(u(rng) * 0.2 - 2, u(rng) * 0.2 - 2, 0, 0);
        const Vec4 c = a + Vec4(u(rng) * 0.2 - 2, u(rng) * 0.2 - 2, 0, 0);
        addTriangle(m, a, Vec4(b.x, b.y, z(rng), w(rng)), Vec4(c.x, c.y, z(rng), w(rng)), i);
    }
    for (int leaf : {1, 2, 4, 7, kMaxRaycastLeafSize}) {
        Framebuffer fb(80, 60);
        RaycastSettings s;
        s.leafSize = leaf;
        const RaycastCounters c = cast(m, fb, s);
        int diff = 0;
        for (int y = 0; y < 60; ++y)
            for (int x = 0; x < 80; ++x) {
                const RayHit h = castRayBruteForce(m, x, y);
                diff += fb.primId[fb.index(x, y)] != (h.hit ? int32_t(h.face) : -1);
                if (h.hit)
                    diff += fb.depth[fb.index(x, y)] != h.depth;
            }
        EXPECT_EQ(diff, 0) << "leaf size " << leaf;
        EXPECT_GT(c.depthClipped, 0u);
        EXPECT_EQ(c.rays, 80u * 60u);
    }
}

// The z-buffer (float32 depth) and ray casting see the same snapped geometry; they may differ
// only where a pixel centre lies exactly on an edge: the z-buffer gives it to the triangle for
// which the edge is top or left, the ray caster's closed triangles all contain it and it
// reports the nearest (the lower face at equal depth), and on the mesh's outer boundary it
// hits where the z-buffer leaves the pixel empty.
TEST(RaycastVsZBuffer, PrimitiveIdsAgreeExceptOnEdgePixels) {
    const int W = 240, H = 180;
    Mesh sphere = perspectiveScreenMesh(makeIcosphere(3, 1.0), Vec3(0.3, 0.1, 0), 4.0, W, H);
    // A grid behind it whose vertices sit on pixel centres: many centres lie exactly on edges.
    Mesh grid = screenMesh();
    for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 14; ++i) {
            const double x0 = 10.5 + 16 * i, y0 = 8.5 + 16 * j;
            addQuad(grid, x0, y0, x0 + 16, y0 + 16, 0.99, 0.99, uint32_t(2 * (14 * j + i)));
            grid.faceIds.back() = uint32_t(2 * (14 * j + i) + 1);
        }
    for (Vec4& p : grid.positions)
        p.w = wOfDepth(p.z); // w consistent with the sphere's camera
    grid.colors.assign(grid.positions.size(), Vec3(0.5));
    Mesh m = concat(sphere, grid);
    snapToGrid(m, 8);
    const Framebuffer zb = zbufferOf(m, W, H, 8);
    Framebuffer rc(W, H);
    cast(m, rc);
    int mismatches = 0, edgePixels = 0, unexplained = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = zb.index(x, y);
            bool onEdge = false;
            for (int32_t id : {zb.primId[i], rc.primId[i]})
                if (id >= 0)
                    onEdge = onEdge || nearEdgeOf(m, faceOfId(m, id), x, y, 1e-9);
            edgePixels += onEdge;
            if (zb.primId[i] != rc.primId[i]) {
                ++mismatches;
                unexplained += !onEdge;
            }
        }
    EXPECT_GT(edgePixels, 1000); // the test exercises ties
    EXPECT_EQ(unexplained, 0);
    EXPECT_LE(mismatches, edgePixels);
    EXPECT_GT(mismatches, 0); // the tie rules differ, and the grid's centres sit on its edges
}

TEST(RaycastVsZBuffer, UnsnappedVerticesDifferOnlyWithinTheSnapDistance) {
    // Without pre-snapping, the z-buffer moves vertices by ≤ 2^-17 px (16 subpixel bits), and
    // float32 depth cannot separate the two faces of a silhouette fold within ~1e-5 px of
    // their shared edge; every mismatch lies within 2e-5 px of an edge, and they are few
    // (bound: 100 of 43200 pixels; 55 seen).
    const int W = 240, H = 180;
    const Mesh m = perspectiveScreenMesh(makeTorus(1.0, 0.4, 48, 24), Vec3(0), 4.0, W, H);
    const Framebuffer zb = zbufferOf(m, W, H, 16);
    Framebuffer rc(W, H);
    cast(m, rc);
    int mismatches = 0, unexplained = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = zb.index(x, y);
            if (zb.primId[i] == rc.primId[i])
                continue;
            ++mismatches;
            bool near = false;
            for (int32_t id : {zb.primId[i], rc.primId[i]})
                if (id >= 0)
                    near = near || nearEdgeOf(m, size_t(id), x, y, 2e-5);
            unexplained += !near;
        }
    EXPECT_EQ(unexplained, 0);
    EXPECT_LE(mismatches, 100);
}

TEST(RaycastThreads, SameBytesForOneTwoFourThreads) {
    Mesh m = perspectiveScreenMesh(makeTorus(1.0, 0.4, 48, 24), Vec3(0), 4.0, 200, 150);
    Framebuffer ref(200, 150);
    const RaycastCounters c1 = cast(m, ref);
    for (int t : {2, 4}) {
        Framebuffer fb(200, 150);
        RaycastSettings s;
        s.threads = t;
        EXPECT_EQ(cast(m, fb, s), c1);
        EXPECT_TRUE(sameBytes(ref, fb)) << t;
    }
}

TEST(RaycastDegenerate, ZeroAreaSliversAndSubpixelTrianglesGiveNoNaN) {
    Mesh m = screenMesh();
    addTriangle(m, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, 0);
    addTriangle(m, {0, 0, 0.5, 1}, {10, 10, 0.5, 2}, {20, 20, 0.5, 3}, 1);
    addTriangle(m, {0, 0.5, 0.2, 1}, {30, 0.5 + 1e-13, 0.9, 2}, {60, 0.5 + 3e-13, 0.4, 1}, 2);
    addTriangle(m, {0, 0.5, 0.2, 1}, {32, 0.5, 0.9, 1e-300}, {1e-9, 32, 0.4, 1e300}, 3);
    addTriangle(m, {30.3, 30.3, 0.3, 1}, {30.8, 30.3, 0.3, 1}, {30.3, 30.8, 0.3, 1}, 4);
    Framebuffer fb(32, 32);
    const RaycastCounters c = cast(m, fb);
    EXPECT_TRUE(allFinite(fb));
    EXPECT_EQ(fb.primId[fb.index(30, 30)], 4); // the sub-pixel triangle holds (30.5, 30.5)
    EXPECT_GE(c.degenerate, 2u);
    EXPECT_EQ(c.culled + c.degenerate + c.offscreen + c.inBvh, c.trianglesIn);
}

TEST(RaycastInput, BadValuesThrowInputError) {
    Mesh m = screenMesh();
    addTriangle(m, {0, 0, 0.5, 1}, {10, 0, INFINITY, 1}, {0, 10, 0.5, 1}, 0);
    Framebuffer fb(16, 16);
    EXPECT_THROW(cast(m, fb), InputError);
    m.positions[1].z = 0.5;
    m.positions[0].w = -1.0;
    EXPECT_THROW(cast(m, fb), InputError);
    m.positions[0].w = 1.0;
    RaycastSettings s;
    s.threads = -1;
    EXPECT_THROW(cast(m, fb, s), InputError);
    s.threads = 1;
    for (int leaf : {0, -3, kMaxRaycastLeafSize + 1}) {
        s.leafSize = leaf;
        EXPECT_THROW(cast(m, fb, s), InputError) << leaf;
    }
    m.faceIds.push_back(3);
    EXPECT_THROW(cast(m, fb), InputError);
}

} // namespace
} // namespace rf
