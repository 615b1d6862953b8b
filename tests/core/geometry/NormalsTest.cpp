// Face and vertex normals and orientation: the lecture's PQT/PTQ example, degenerate cases,
// huge coordinates, orientOutward on flipped closed meshes, angle weighting and crease
// splitting (a cube's exact face normals at 30°, its exact diagonals at 180°).
#include "core/geometry/Normals.h"

#include "core/Error.h"
#include "core/geometry/MeshIO.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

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

TEST(Normals, OrientOutwardKeepsTheFilesNormals) {
    const Mesh sphere = makeIcosphere(1, 1.0);
    Mesh given = flipSome(sphere, 1);
    given.outwardMark = {};
    given.normalsGiven = true;
    const std::vector<Vec3> before = given.normals;
    EXPECT_GT(orientOutward(given), 0u);
    EXPECT_EQ(given.normals.vec(), before);
}

// ---- angle weighting and creases ------------------------------------------------------------

/// graphs/meshes/cube.obj: corners (±1, ±1, ±1), 8 shared vertices, 6 quads → 12 triangles.
Mesh fileCube() { return readMeshFile(RF_SOURCE_DIR "/graphs/meshes/cube.obj"); }

/// The outward axis of a cube face: ±e_k, k the coordinate its corners share.
Vec3 faceAxis(const Mesh& m, size_t f) {
    const Vec4 a = m.positions[m.indices[3 * f]], b = m.positions[m.indices[3 * f + 1]],
               c = m.positions[m.indices[3 * f + 2]];
    Vec3 axis(0.0);
    for (int k = 0; k < 3; ++k)
        if (a[k] == b[k] && b[k] == c[k])
            axis[k] = a[k];
    return axis;
}

TEST(CreaseNormals, CubeAt30DegreesGets24VerticesWithTheFaceNormals) {
    for (auto weighting : {NormalWeighting::Area, NormalWeighting::Plain, NormalWeighting::Angle}) {
        SCOPED_TRACE(choiceName(weighting));
        Mesh m = fileCube();
        ASSERT_EQ(m.vertexCount(), 8u);
        const Mesh before = m;
        EXPECT_EQ(computeCreaseNormals(m, 30.0, weighting), 16u);
        ASSERT_EQ(m.vertexCount(), 24u);
        ASSERT_EQ(m.normals.size(), 24u);
        // Triangles, their order and their face ids are those of the file; each corner is at the
        // same point as before and its normal is exactly the face's axis vector.
        ASSERT_EQ(m.triangleCount(), before.triangleCount());
        EXPECT_EQ(m.faceIds.vec(), before.faceIds.vec());
        std::set<std::tuple<double, double, double, double, double, double>> vertices;
        for (size_t f = 0; f < m.triangleCount(); ++f) {
            const Vec3 axis = faceAxis(before, f);
            for (int k = 0; k < 3; ++k) {
                const uint32_t v = m.indices[3 * f + size_t(k)];
                EXPECT_EQ(m.positions[v], before.positions[before.indices[3 * f + size_t(k)]]);
                EXPECT_EQ(m.normals[v], axis) << "face " << f;
                const Vec4 p = m.positions[v];
                vertices.insert({p.x, p.y, p.z, axis.x, axis.y, axis.z});
            }
        }
        EXPECT_EQ(vertices.size(), 24u); // each (corner, face) once: no vertex left unused
        for (const Vec3& n : m.normals)
            EXPECT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0);
    }
}

TEST(CreaseNormals, CubeAt180DegreesAngleWeightedIsTheDiagonal) {
    Mesh m = fileCube();
    EXPECT_EQ(computeCreaseNormals(m, 180.0, NormalWeighting::Angle), 0u);
    ASSERT_EQ(m.vertexCount(), 8u);
    // Every corner has a 90° angle on each of its three faces (one triangle, or two halves of
    // 45°), so its normal is normalize(±1, ±1, ±1) exactly.
    const double c = 1.0 / std::sqrt(3.0);
    for (size_t v = 0; v < 8; ++v) {
        const Vec4 p = m.positions[v];
        EXPECT_EQ(m.normals[v], Vec3(p.x * c, p.y * c, p.z * c)) << "vertex " << v;
    }
    // Area weighting leans towards the quad a corner shares two triangles with (as before).
    Mesh area = fileCube();
    computeCreaseNormals(area, 180.0, NormalWeighting::Area);
    size_t diagonal = 0;
    for (size_t v = 0; v < 8; ++v)
        diagonal += std::abs(std::abs(area.normals[v].x) - c) < 1e-12 &&
                    std::abs(std::abs(area.normals[v].y) - c) < 1e-12;
    EXPECT_LT(diagonal, 8u);
}

TEST(CreaseNormals, CubeAt90DegreesIsStillSmooth) {
    // Neighbouring cube faces bend by exactly 90°, which is not more than 90°: no split.
    Mesh m = fileCube();
    EXPECT_EQ(computeCreaseNormals(m, 90.0, NormalWeighting::Angle), 0u);
    EXPECT_EQ(computeCreaseNormals(m, 89.9, NormalWeighting::Angle), 16u);
}

TEST(CreaseNormals, WithoutSplitsTheNormalsAreComputeVertexNormalsBitForBit) {
    const Mesh sphere = makeIcosphere(3, 1.5);
    for (auto weighting : {NormalWeighting::Area, NormalWeighting::Plain, NormalWeighting::Angle}) {
        SCOPED_TRACE(choiceName(weighting));
        Mesh creased = sphere, plain = sphere;
        EXPECT_EQ(computeCreaseNormals(creased, 45.0, weighting), 0u);
        computeVertexNormals(plain, weighting);
        EXPECT_EQ(creased.normals.vec(), plain.normals.vec());
        EXPECT_TRUE(creased.positions.sharesWith(sphere.positions));
        EXPECT_TRUE(creased.indices.sharesWith(sphere.indices));
        EXPECT_TRUE(creased.orientedOutward());
    }
}

TEST(CreaseNormals, CopiesCarryEveryPerVertexAttribute) {
    Mesh m = fileCube();
    std::vector<Vec3> colors;
    std::vector<Vec2> texcoords;
    for (size_t v = 0; v < 8; ++v) {
        colors.emplace_back(double(v) / 8, 0.5, 1.0 - double(v) / 8);
        texcoords.emplace_back(double(v), -double(v));
    }
    m.colors = colors;
    m.texcoords = texcoords;
    m.normalsGiven = true;
    orientOutward(m);
    ASSERT_TRUE(m.orientedOutward());
    const Mesh before = m;
    computeCreaseNormals(m, 30.0, NormalWeighting::Area);
    const Mesh& out = m; // reads through const: a write would detach (and unmark) the arrays
    ASSERT_EQ(out.colors.size(), 24u);
    ASSERT_EQ(out.texcoords.size(), 24u);
    for (size_t c = 0; c < out.indices.size(); ++c) {
        EXPECT_EQ(out.colors[out.indices[c]], colors[before.indices[c]]);
        EXPECT_EQ(out.texcoords[out.indices[c]], texcoords[before.indices[c]]);
    }
    // Vertex v keeps index v for its first face; the copies follow in vertex order.
    for (size_t v = 0; v < 8; ++v)
        EXPECT_EQ(out.positions[v], before.positions[v]);
    EXPECT_FALSE(out.normalsGiven);
    EXPECT_TRUE(out.orientedOutward()); // the same triangles, wound the same way
}

TEST(CreaseNormals, ZeroAreaTrianglesMakeNoCopies) {
    // Two triangles folded by 90° along the edge 0–1, and a zero-area triangle on vertex 0.
    Mesh m;
    m.positions = {{0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}, {2, 0, 0, 1}};
    m.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
    EXPECT_EQ(computeCreaseNormals(m, 30.0, NormalWeighting::Area), 2u); // vertices 0 and 1
    ASSERT_EQ(m.vertexCount(), 7u);
    EXPECT_EQ(m.normals[m.indices[0]], Vec3(0, 0, 1));
    EXPECT_EQ(m.normals[m.indices[3]], Vec3(0, 1, 0));
    EXPECT_EQ(m.indices[6], 0u); // the zero-area corner goes with vertex 0's first group
}

TEST(CreaseNormals, SameBytesOnAnyThreadCount) {
    // 24576 vertices (several chunks of every parallel loop); the tube bends by 30° a step.
    const Mesh torus = makeTorus(1.0, 0.3, 2048, 12);
    Mesh one = torus, three = torus;
    const size_t copies = computeCreaseNormals(one, 20.0, NormalWeighting::Angle, 1);
    EXPECT_GT(copies, 0u);
    EXPECT_EQ(computeCreaseNormals(three, 20.0, NormalWeighting::Angle, 3), copies);
    EXPECT_EQ(one.normals.vec(), three.normals.vec());
    EXPECT_EQ(one.indices.vec(), three.indices.vec());
    EXPECT_EQ(one.positions.vec(), three.positions.vec());
}

TEST(CreaseNormals, AngleOutsideTheRangeIsRefused) {
    Mesh m = fileCube();
    EXPECT_THROW(computeCreaseNormals(m, -1.0, NormalWeighting::Area), InputError);
    EXPECT_THROW(computeCreaseNormals(m, 181.0, NormalWeighting::Area), InputError);
    EXPECT_THROW(computeCreaseNormals(m, std::nan(""), NormalWeighting::Area), InputError);
}

} // namespace
} // namespace rf
