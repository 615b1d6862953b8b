// The benchmark soup's shrink: centroids, planes and attributes kept, edges scaled by the factor.
#include "bench/ShrinkTriangles.h"

#include "core/Error.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rf::bench {
namespace {

Vec3 corner(const Mesh& m, size_t face, int k) {
    return Vec3(m.positions[m.indices[3 * face + k]]);
}

Vec3 centroid(const Mesh& m, size_t face) {
    return (corner(m, face, 0) + corner(m, face, 1) + corner(m, face, 2)) / 3.0;
}

// Invariants: three vertices per triangle, same centroid, every edge vector times the factor.
TEST(ShrinkTriangles, KeepsCentroidsAndScalesEveryEdge) {
    const Mesh soup = makeTriangleSoup(200, 7, 1.0);
    const double factor = 0.075;
    const Mesh small = shrinkTriangles(soup, factor);
    ASSERT_EQ(small.triangleCount(), soup.triangleCount());
    ASSERT_EQ(small.vertexCount(), 3 * soup.triangleCount());
    EXPECT_EQ(small.faceIds, soup.faceIds);
    for (size_t f = 0; f < soup.triangleCount(); ++f) {
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(small.indices[3 * f + k], 3 * f + k);
            EXPECT_EQ(small.positions[3 * f + k].w, 1.0);
            const Vec3 edge = corner(soup, f, (k + 1) % 3) - corner(soup, f, k);
            const Vec3 shrunk = corner(small, f, (k + 1) % 3) - corner(small, f, k);
            EXPECT_NEAR(glm::length(shrunk - factor * edge), 0.0, 1e-14) << "face " << f;
        }
        EXPECT_NEAR(glm::length(centroid(small, f) - centroid(soup, f)), 0.0, 1e-15);
    }
}

// A mesh with shared vertices: each corner gets its own copy of the vertex's normal.
TEST(ShrinkTriangles, UnsharesVerticesAndCopiesTheirAttributes) {
    const Mesh sphere = makeIcosphere(1, 1.0);
    const Mesh small = shrinkTriangles(sphere, 0.5);
    ASSERT_EQ(small.normals.size(), small.vertexCount());
    for (size_t v = 0; v < small.vertexCount(); ++v)
        EXPECT_EQ(small.normals[v], sphere.normals[sphere.indices[v]]);
    EXPECT_TRUE(small.colors.empty());
}

// Factor 1 gives the same triangles back (up to the rounding of g + (p − g)).
TEST(ShrinkTriangles, FactorOneKeepsTheTriangles) {
    const Mesh soup = makeTriangleSoup(50, 3, 2.0);
    const Mesh same = shrinkTriangles(soup, 1.0);
    for (size_t v = 0; v < soup.vertexCount(); ++v)
        EXPECT_NEAR(glm::length(Vec3(same.positions[v]) - Vec3(soup.positions[v])), 0.0, 1e-15);
}

TEST(ShrinkTriangles, RefusesBadFactorsAndSpaces) {
    const Mesh soup = makeTriangleSoup(3, 1, 1.0);
    for (double factor : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()})
        EXPECT_THROW(shrinkTriangles(soup, factor), InputError) << factor;
    Mesh world = soup;
    world.space = Space::World;
    EXPECT_THROW(shrinkTriangles(world, 0.5), InputError);
    Mesh broken = soup;
    broken.indices[0] = 99;
    EXPECT_THROW(shrinkTriangles(broken, 0.5), InputError);
}

} // namespace
} // namespace rf::bench
