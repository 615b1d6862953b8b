// The ray caster's bounding volume hierarchy against a loop over every triangle per ray: random
// soups, spheres, coplanar and shared-edge meshes give the same bytes (ids, depths, colours);
// early exit prunes only what is strictly behind; 1, 2 and 4 threads give the same bytes.
#include "core/visibility/Raycast.h"

#include "core/visibility/ScreenTriangles.h"
#include "tests/core/visibility/VisibilityScenes.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace rf {
namespace {

using namespace rf::testing;

// The reference: every triangle of the mesh for every pixel centre, nearest = larger 1/w, then
// smaller depth, then (the strict comparisons in face order) the lower face.
Framebuffer bruteForce(const Mesh& m, int width, int height) {
    const FragmentShader shade = defaultFragmentShader(m);
    Framebuffer fb(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            RayHit best;
            for (size_t f = 0; f < m.triangleCount(); ++f) {
                Vec4 v[3];
                gatherTriangle(m, f, v);
                const RayHit h = castRayAtTriangle(v, uint32_t(f), x, y);
                if (h.hit && (!best.hit || h.invW > best.invW ||
                              (h.invW == best.invW && h.depth < best.depth)))
                    best = h;
            }
            if (!best.hit)
                continue;
            const size_t i = fb.index(x, y);
            bool overflow = false;
            fb.color[i] = shade(best.face, best.b[0], best.b[1], best.b[2], &overflow);
            fb.depth[i] = best.depth;
            fb.primId[i] = primIdOf(m, best.face);
            fb.overflow[i] = overflow ? 1 : 0;
        }
    return fb;
}

Framebuffer raycast(const Mesh& m, int width, int height, int leafSize = 8, int threads = 1,
                    RaycastCounters* counters = nullptr) {
    Framebuffer fb(width, height);
    RaycastSettings s;
    s.leafSize = leafSize;
    s.threads = threads;
    RaycastCounters c;
    renderRaycast(m, fb, s, defaultFragmentShader(m), c);
    if (counters)
        *counters = c;
    return fb;
}

// Pixels whose id or depth bits differ (depth compared as bytes, so −0 ≠ +0 would count).
int differences(const Framebuffer& a, const Framebuffer& b) {
    int n = 0;
    for (size_t i = 0; i < a.primId.size(); ++i)
        n += a.primId[i] != b.primId[i] ||
             std::memcmp(&a.depth[i], &b.depth[i], sizeof(double)) != 0;
    return n;
}

void expectSameAsBruteForce(const Mesh& m, int width, int height, const std::string& what) {
    const Framebuffer ref = bruteForce(m, width, height);
    for (int leaf : {1, 4, 8, 16}) {
        RaycastCounters c;
        const Framebuffer fb = raycast(m, width, height, leaf, 1, &c);
        EXPECT_EQ(differences(ref, fb), 0) << what << ", leaf size " << leaf;
        EXPECT_TRUE(sameBytes(ref, fb)) << what << ", leaf size " << leaf;
        // A binary tree: every interior node has two children.
        EXPECT_EQ(c.nodes, c.inBvh == 0 ? 0u : 2 * c.leaves - 1) << what;
        EXPECT_GE(c.leaves * uint64_t(leaf), c.inBvh) << what;
    }
}

// Triangles with random vertices in and around a width × height screen: depth in [−0.1, 1.1]
// (some hits clipped), w in [0.5, 4], sizes from subpixel to most of the screen.
Mesh randomSoup(uint32_t seed, int count, double maxSide, int width, int height) {
    Mesh m = screenMesh();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(-10, width + 10), uy(-10, height + 10);
    std::uniform_real_distribution<double> side(-maxSide, maxSide), z(-0.1, 1.1), w(0.5, 4);
    for (int i = 0; i < count; ++i) {
        const Vec4 a(ux(rng), uy(rng), z(rng), w(rng));
        const Vec4 b(a.x + side(rng), a.y + side(rng), z(rng), w(rng));
        const Vec4 c(a.x + side(rng), a.y + side(rng), z(rng), w(rng));
        addTriangle(m, a, b, c, uint32_t(i));
    }
    return m;
}

TEST(RaycastBvh, RandomSoupsEqualBruteForce) {
    expectSameAsBruteForce(randomSoup(1, 400, 6, 96, 72), 96, 72, "small triangles");
    expectSameAsBruteForce(randomSoup(2, 300, 40, 96, 72), 96, 72, "medium triangles");
    expectSameAsBruteForce(randomSoup(3, 120, 300, 96, 72), 96, 72, "large overlapping triangles");
    // Vertices far outside the screen (bounding boxes clamped before they become pixels).
    Mesh huge = randomSoup(4, 60, 20, 96, 72);
    addTriangle(huge, {-1e12, -1e12, 0.3, 1}, {1e12, -1e12, 0.6, 2}, {0, 1e12, 0.45, 1.5}, 60);
    addTriangle(huge, {48, 36, 0.2, 1}, {5e11, 40, 0.2, 1}, {48, 7e11, 0.2, 1}, 61);
    expectSameAsBruteForce(huge, 96, 72, "huge coordinates");
}

TEST(RaycastBvh, SpheresEqualBruteForce) {
    const int W = 160, H = 120;
    const Mesh one = perspectiveScreenMesh(makeIcosphere(3, 1.0), Vec3(0.2, -0.1, 0), 4.0, W, H);
    expectSameAsBruteForce(one, W, H, "icosphere");
    // Two interpenetrating spheres, and one so near that it fills the screen.
    const Mesh a = perspectiveScreenMesh(makeIcosphere(2, 1.0), Vec3(-0.4, 0, 0), 4.0, W, H);
    const Mesh b = perspectiveScreenMesh(makeIcosphere(2, 0.8), Vec3(0.5, 0.2, 0.3), 4.0, W, H);
    expectSameAsBruteForce(concat(a, b), W, H, "two spheres");
    const Mesh near = perspectiveScreenMesh(makeIcosphere(2, 1.0), Vec3(0), 1.6, W, H);
    expectSameAsBruteForce(near, W, H, "sphere filling the screen");
}

TEST(RaycastBvh, CoplanarAndDuplicateTrianglesEqualBruteForce) {
    const int W = 64, H = 48;
    Mesh m = screenMesh();
    // The same quad three times at equal depth: the lowest face wins everywhere.
    for (uint32_t k = 0; k < 3; ++k)
        addQuad(m, 4, 4, 40, 30, 0.5, 0.5, k);
    // Coplanar overlapping quads on a slanted plane, triangulated differently.
    addQuad(m, 10, 10, 60, 44, 0.3, 0.7, 3);
    addTriangle(m, {20, 10, 0.3 + 0.4 * 10 / 50, 1}, {60, 10, 0.7, 1},
                {20, 44, 0.3 + 0.4 * 10 / 50, 1}, 4);
    // Perspective triangles sharing one plane: 1/w and depth affine in x.
    const auto p = [](double x, double y) {
        const double depth = 0.2 + 0.01 * x;
        return Vec4(x, y, depth, wOfDepth(depth));
    };
    addTriangle(m, p(0, 0), p(63, 0), p(0, 47), 5);
    addTriangle(m, p(63, 0), p(63, 47), p(0, 47), 6);
    addTriangle(m, p(8, 8), p(50, 12), p(30, 40), 7);
    expectSameAsBruteForce(m, W, H, "coplanar");
}

TEST(RaycastBvh, SharedEdgesThroughPixelCentresEqualBruteForce) {
    const int W = 96, H = 80;
    // A grid whose vertices sit on pixel centres, at equal depth, with a tilted copy over it:
    // many centres on edges and vertices shared by up to six triangles.
    Mesh m = screenMesh();
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 8; ++i) {
            const double x0 = 2.5 + 11 * i, y0 = 3.5 + 12 * j;
            addQuad(m, x0, y0, x0 + 11, y0 + 12, 0.6, 0.6, uint32_t(2 * (8 * j + i)));
            m.faceIds.back() = uint32_t(2 * (8 * j + i) + 1);
        }
    // Fans around pixel centres whose spokes pass through centres (slopes 0, 1, 2, ∞).
    uint32_t id = 1000;
    for (double cx : {20.5, 60.5}) {
        const double cy = 40.5;
        const double rim[8][2] = {{10, 0},   {10, 10}, {5, 10},    {0, 10},
                                  {-10, 10}, {-10, 0}, {-10, -10}, {10, -10}};
        for (int k = 0; k < 8; ++k) {
            const double* a = rim[k];
            const double* b = rim[(k + 1) % 8];
            addTriangle(m, {cx, cy, 0.4, 1}, {cx + a[0], cy + a[1], 0.45, 1},
                        {cx + b[0], cy + b[1], 0.45, 1}, id++);
        }
    }
    expectSameAsBruteForce(m, W, H, "shared edges");
    Mesh snapped = perspectiveScreenMesh(makeTorus(1.0, 0.4, 24, 12), Vec3(0), 4.0, W, H);
    snapToGrid(snapped, 1); // half-pixel vertices: edges through many centres
    expectSameAsBruteForce(snapped, W, H, "snapped torus");
}

// Early exit: of 64 screen-covering triangles at distinct 1/w, a tile tests only the leaf of the
// nearest one; at equal 1/w and depth nothing can be pruned (the lowest face must win).
TEST(RaycastBvh, EarlyExitPrunesOnlyWhatIsStrictlyBehind) {
    const int W = 64, H = 64;
    for (bool ties : {false, true}) {
        Mesh m = screenMesh();
        std::mt19937 rng(7);
        std::vector<int> order(64);
        for (int k = 0; k < 64; ++k)
            order[size_t(k)] = k;
        std::shuffle(order.begin(), order.end(), rng);
        for (uint32_t k = 0; k < 64; ++k) {
            const double depth = ties ? 0.5 : 0.1 + 0.01 * order[k];
            const double w = wOfDepth(depth);
            addTriangle(m, {-10, -10, depth, w}, {200, -10, depth, w}, {-10, 200, depth, w}, k);
        }
        RaycastCounters c;
        const Framebuffer fb = raycast(m, W, H, 4, 1, &c);
        EXPECT_TRUE(sameBytes(fb, bruteForce(m, W, H))) << ties;
        EXPECT_EQ(c.hits, c.rays);
        if (ties) {
            EXPECT_EQ(c.tests, 64 * c.rays);
            EXPECT_EQ(fb.primId[fb.index(17, 33)], 0);
        } else {
            EXPECT_LE(c.tests, 4 * c.rays);
            const int nearest = int(std::min_element(order.begin(), order.end()) - order.begin());
            EXPECT_EQ(fb.primId[fb.index(17, 33)], nearest);
        }
    }
}

// Vertex w so small that 1/w is near overflow (the node bounds become +∞ there); two coplanar
// copies tie on 1/w and depth, and the lower face wins.
TEST(RaycastBvh, InverseWNearOverflowEqualsBruteForce) {
    const int W = 48, H = 40;
    Mesh m = randomSoup(9, 80, 30, W, H);
    addTriangle(m, {2.5, 2.5, 0.5, 6e-309}, {45.5, 2.5, 0.5, 6e-309}, {2.5, 37.5, 0.5, 1}, 80);
    addTriangle(m, {3, 3, 0.4, 6e-309}, {40, 5, 0.4, 6e-309}, {5, 35, 0.4, 2}, 81);
    addTriangle(m, {3, 3, 0.4, 6e-309}, {40, 5, 0.4, 6e-309}, {5, 35, 0.4, 2}, 82);
    const Framebuffer ref = bruteForce(m, W, H);
    int huge = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const RayHit h = castRayBruteForce(m, x, y);
            huge += h.hit && h.invW > 1e300;
            EXPECT_EQ(ref.primId[ref.index(x, y)], h.hit ? int32_t(h.face) : -1);
        }
    EXPECT_GT(huge, 100); // the case is exercised
    EXPECT_EQ(ref.primId[ref.index(10, 10)], 81);
    for (int leaf : {1, 4}) {
        const Framebuffer fb = raycast(m, W, H, leaf);
        EXPECT_EQ(differences(ref, fb), 0) << leaf;
        EXPECT_TRUE(sameBytes(ref, fb)) << leaf;
    }
}

TEST(RaycastBvh, SameBytesAndCountersForOneTwoFourThreads) {
    const int W = 203, H = 157; // not a multiple of the tile
    const std::vector<std::pair<std::string, Mesh>> scenes = {
        {"sphere", perspectiveScreenMesh(makeIcosphere(4, 1.0), Vec3(0.1, 0, 0), 3.5, W, H)},
        {"soup", randomSoup(5, 3000, 30, W, H)},
    };
    for (const auto& [name, m] : scenes) {
        RaycastCounters c1;
        const Framebuffer ref = raycast(m, W, H, 8, 1, &c1);
        for (int t : {2, 4}) {
            RaycastCounters ct;
            const Framebuffer fb = raycast(m, W, H, 8, t, &ct);
            EXPECT_TRUE(sameBytes(ref, fb)) << name << ", " << t << " threads";
            EXPECT_EQ(ct, c1) << name << ", " << t << " threads";
        }
    }
}

TEST(RaycastBvh, AnOffscreenSceneBuildsNoTree) {
    Mesh m = screenMesh();
    addTriangle(m, {-50, -50, 0.5, 1}, {-40, -50, 0.5, 1}, {-50, -40, 0.5, 1}, 0);
    RaycastCounters c;
    const Framebuffer fb = raycast(m, 16, 16, 4, 1, &c);
    EXPECT_EQ(c.offscreen, 1u);
    EXPECT_EQ(c.inBvh, 0u);
    EXPECT_EQ(c.nodes, 0u);
    EXPECT_EQ(c.leaves, 0u);
    EXPECT_EQ(c.hits, 0u);
    EXPECT_TRUE(sameBytes(fb, Framebuffer(16, 16)));
}

} // namespace
} // namespace rf
