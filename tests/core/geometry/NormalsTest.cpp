// Face and vertex normals and orientation: the lecture's PQT/PTQ example, degenerate cases,
// huge coordinates, and orientOutward on flipped closed meshes.
#include "core/geometry/Normals.h"

#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rf {
namespace {

void expectVecNear(const Vec3& a, const Vec3& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Normals, LecturePqtVersusPtq) {
    // P(0,0,0), Q(5,0,0), T(0,5,0): (Q − P) × (T − P) = (0,0,25) → +z; PTQ gives −z.
    const Vec3 P(0, 0, 0), Q(5, 0, 0), T(0, 5, 0);
    EXPECT_EQ(faceNormal(P, Q, T), Vec3(0, 0, 1));
    EXPECT_EQ(faceNormal(P, T, Q), Vec3(0, 0, -1));
    // Cyclic shifts keep the orientation.
    EXPECT_EQ(faceNormal(Q, T, P), Vec3(0, 0, 1));
    EXPECT_EQ(faceNormal(T, P, Q), Vec3(0, 0, 1));
}

TEST(Normals, FaceNormalIsUnitAndPerpendicular) {
    const Vec3 a(1, 2, 3), b(-2, 0.5, 4), c(0.25, -3, 1);
    const Vec3 n = faceNormal(a, b, c);
    EXPECT_NEAR(glm::length(n), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(n, b - a), 0.0, 1e-14);
    EXPECT_NEAR(glm::dot(n, c - a), 0.0, 1e-14);
    // Reference in long double.
    long double e1[3] = {-3.0L, -1.5L, 1.0L}, e2[3] = {-0.75L, -5.0L, -2.0L};
    long double cr[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    long double len = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(n[k], double(cr[k] / len), 2e-16);
}

TEST(Normals, DegenerateGivesZeroNotNaN) {
    EXPECT_EQ(faceNormal(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)), Vec3(0.0));
    EXPECT_EQ(faceNormal(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(2, 2, 2)), Vec3(0.0)); // collinear
    EXPECT_EQ(faceNormal(Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(0, 1, 0)), Vec3(0.0));
}

TEST(Normals, HugeAndTinyCoordinatesDoNotOverflow) {
    const double big = 1e200, tiny = 1e-200;
    EXPECT_EQ(faceNormal(Vec3(0), Vec3(big, 0, 0), Vec3(0, big, 0)), Vec3(0, 0, 1));
    EXPECT_EQ(faceNormal(Vec3(0), Vec3(tiny, 0, 0), Vec3(0, tiny, 0)), Vec3(0, 0, 1));
    // A far-away small triangle: translation does not change the normal.
    const Vec3 o(1e8, -1e8, 1e8);
    expectVecNear(faceNormal(o, o + Vec3(1, 0, 0), o + Vec3(0, 0, -1)), Vec3(0, 1, 0), 1e-8);
}

TEST(Normals, ComputeFaceNormalsCube) {
    Mesh m = makeCube(1.0);
    computeFaceNormals(m);
    ASSERT_EQ(m.faceNormals.size(), 12u);
    for (size_t f = 0; f < 12; ++f) {
        const Vec3 n = m.faceNormals[f];
        // Axis-aligned unit vector, pointing towards the side the face is on.
        EXPECT_DOUBLE_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0);
        const Vec3 c =
            (Vec3(m.positions[m.indices[3 * f]]) + Vec3(m.positions[m.indices[3 * f + 1]]) +
             Vec3(m.positions[m.indices[3 * f + 2]])) /
            3.0;
        EXPECT_GT(glm::dot(n, c), 0.0);
    }
}

TEST(Normals, VertexNormalsCubeCornerIsDiagonal) {
    // Corners 0 (−,−,−) and 7 (+,+,+) are on both triangles of each of their 3 quads, so the
    // averaged normal is the exact diagonal (other corners lean towards the quad they share
    // two triangles with).
    Mesh m = makeCube(2.0);
    computeVertexNormals(m, true);
    ASSERT_EQ(m.normals.size(), 8u);
    for (const Vec3& n : m.normals) {
        EXPECT_NEAR(glm::length(n), 1.0, 1e-15);
    }
    const double s = 1.0 / std::sqrt(3.0);
    expectVecNear(m.normals[0], Vec3(-s, -s, -s), 1e-15);
    expectVecNear(m.normals[7], Vec3(s, s, s), 1e-15);
}

TEST(Normals, VertexNormalsSphereCloseToExact) {
    // Averaged normals approach the exact sphere normals as the mesh is refined.
    auto worstAngle = [](int level, bool weighted) {
        Mesh m = makeIcosphere(level, 1.0);
        const std::vector<Vec3> exact = m.normals;
        computeVertexNormals(m, weighted);
        double worst = 0.0;
        for (size_t v = 0; v < exact.size(); ++v)
            worst = std::max(worst, std::acos(std::min(1.0, glm::dot(m.normals[v], exact[v]))));
        return worst;
    };
    for (bool weighted : {true, false}) {
        const double e3 = worstAngle(3, weighted), e4 = worstAngle(4, weighted);
        EXPECT_LT(e3, 0.02) << "weighted " << weighted; // radians; level-3 edges are ≈ 0.16 rad
        EXPECT_LT(e4, 0.6 * e3) << "weighted " << weighted;
    }
}

TEST(Normals, VertexWithOnlyDegenerateFacesGetsZero) {
    Mesh m;
    m.positions = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {5, 5, 5, 1},
                   {6, 6, 6, 1}, {7, 7, 7, 1}, {9, 9, 9, 1}};
    m.indices = {0, 1, 2, 3, 4, 5}; // second triangle collinear; vertex 6 unused
    for (bool weighted : {true, false}) {
        computeVertexNormals(m, weighted);
        EXPECT_EQ(m.normals[0], Vec3(0, 0, 1));
        EXPECT_EQ(m.normals[3], Vec3(0.0));
        EXPECT_EQ(m.normals[6], Vec3(0.0));
    }
}

TEST(Normals, AreaWeightingDiffers) {
    // Vertex 0 shared by a big triangle with normal +z and a small one with normal +x.
    Mesh m;
    m.positions = {{0, 0, 0, 1}, {4, 0, 0, 1}, {0, 4, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
    m.indices = {0, 1, 2, 0, 3, 4};
    computeVertexNormals(m, false);
    expectVecNear(m.normals[0], glm::normalize(Vec3(1, 0, 1)), 1e-15);
    computeVertexNormals(m, true);
    // Cross products: (0,0,16) and (1,0,0) → normalize(1, 0, 16).
    expectVecNear(m.normals[0], glm::normalize(Vec3(1, 0, 16)), 1e-15);
}

Mesh flipSome(Mesh m, size_t every) {
    for (size_t f = 0; f < m.triangleCount(); f += every)
        std::swap(m.indices[3 * f + 1], m.indices[3 * f + 2]);
    return m;
}

TEST(Normals, OrientOutwardRepairsInconsistentWinding) {
    const Mesh sphere = makeIcosphere(2, 1.0);
    Mesh broken = flipSome(sphere, 3);
    const size_t expectedFlips = (sphere.triangleCount() + 2) / 3;
    EXPECT_EQ(orientOutward(broken), expectedFlips);
    EXPECT_EQ(broken.indices, sphere.indices);
    // Already outward: nothing to do.
    EXPECT_EQ(orientOutward(broken), 0u);
}

TEST(Normals, OrientOutwardTurnsInsideOutMesh) {
    const Mesh cube = makeCube(1.0);
    Mesh inside = flipSome(cube, 1); // every face flipped: consistent, but inward
    EXPECT_LT(signedVolume(inside), 0.0);
    computeFaceNormals(inside);
    EXPECT_EQ(orientOutward(inside), 12u);
    EXPECT_EQ(inside.indices, cube.indices);
    EXPECT_DOUBLE_EQ(signedVolume(inside), 1.0);
    // faceNormals followed the flip.
    Mesh check = cube;
    computeFaceNormals(check);
    EXPECT_EQ(inside.faceNormals, check.faceNormals);
}

TEST(Normals, OrientOutwardPerComponentAndSplitVertices) {
    // Two cubes, one inside out, with every triangle on its own vertices (like STL): pieces are
    // joined by position.
    Mesh a = makeCube(1.0), b = flipSome(makeCube(1.0), 1);
    Mesh soup;
    auto addSplit = [&](const Mesh& m, const Vec3& offset) {
        for (uint32_t i : m.indices) {
            soup.indices.push_back(uint32_t(soup.positions.size()));
            soup.positions.push_back(m.positions[i] + Vec4(offset, 0.0));
        }
    };
    addSplit(a, Vec3(0));
    addSplit(b, Vec3(5, 0, 0));
    EXPECT_EQ(orientOutward(soup), 12u);
    EXPECT_DOUBLE_EQ(signedVolume(soup), 2.0);
}

TEST(Normals, OrientOutwardOpenMeshKeepsMajority) {
    const Mesh grid = makeGrid(4, 1.0);
    Mesh broken = flipSome(grid, 5); // 7 of 32 flipped
    EXPECT_EQ(orientOutward(broken), 7u);
    EXPECT_EQ(broken.indices, grid.indices);
}

TEST(Normals, OrientOutwardRecomputesVertexNormals) {
    const Mesh sphere = makeIcosphere(1, 1.0);
    Mesh inside = flipSome(sphere, 1);
    for (auto& n : inside.normals)
        n = -n;
    orientOutward(inside);
    for (size_t v = 0; v < inside.vertexCount(); ++v)
        EXPECT_GT(glm::dot(inside.normals[v], sphere.normals[v]), 0.99);
}

} // namespace
} // namespace rf
