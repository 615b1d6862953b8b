// Model transforms, the normal matrix, instancing and merging.
#include "core/geometry/Transform.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace rf {
namespace {

Vec3 apply(const Mat4& m, const Vec3& p) { return Vec3(m * Vec4(p, 1.0)); }

void expectVecNear(const Vec3& a, const Vec3& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Transform, RotationsAreRightHanded) {
    EXPECT_EQ(apply(rotationZMatrix(90), Vec3(1, 0, 0)), Vec3(0, 1, 0));
    EXPECT_EQ(apply(rotationXMatrix(90), Vec3(0, 1, 0)), Vec3(0, 0, 1));
    EXPECT_EQ(apply(rotationYMatrix(90), Vec3(0, 0, 1)), Vec3(1, 0, 0));
    EXPECT_EQ(apply(rotationZMatrix(-90), Vec3(1, 0, 0)), Vec3(0, -1, 0));
    // A general angle against the textbook formula.
    const double a = 30.0 * M_PI / 180.0;
    expectVecNear(apply(rotationZMatrix(30), Vec3(2, 1, 5)),
                  Vec3(2 * std::cos(a) - std::sin(a), 2 * std::sin(a) + std::cos(a), 5), 1e-15);
}

TEST(Transform, ModelMatrixOrderIsScaleRotateXYZTranslate) {
    // (1,0,0) → scale (2,1,1) → (2,0,0) → Rx 90 → (2,0,0) → Ry 90 → (0,0,−2) → Rz 0 →
    // translate (1,2,3) → (1,2,1).
    const Mat4 m = modelMatrix(Vec3(1, 2, 3), Vec3(90, 90, 0), Vec3(2, 1, 1));
    EXPECT_EQ(apply(m, Vec3(1, 0, 0)), Vec3(1, 2, 1));
    // Rx then Rz is not Rz then Rx: (0,1,0) → Rx 90 → (0,0,1) → Rz 90 → (0,0,1).
    EXPECT_EQ(apply(modelMatrix(Vec3(0), Vec3(90, 0, 90), Vec3(1)), Vec3(0, 1, 0)), Vec3(0, 0, 1));
    EXPECT_EQ(modelMatrix(Vec3(0), Vec3(0), Vec3(1)), Mat4(1.0));
    EXPECT_THROW(modelMatrix(Vec3(std::nan(""), 0, 0), Vec3(0), Vec3(1)), InputError);
}

TEST(Transform, FullTurnReturnsEveryVertex) {
    const Mesh sphere = makeIcosphere(2, 3.0);
    // 360° is exact (sin, cos of multiples of 90° are exact): bit-for-bit identical.
    for (const Vec3& r :
         {Vec3(360, 0, 0), Vec3(0, 360, 0), Vec3(0, 0, 360), Vec3(360, -720, 360)}) {
        Mesh out = transformMesh(sphere, modelMatrix(Vec3(0), r, Vec3(1)), Space::World,
                                 Precision::Float64);
        EXPECT_EQ(out.positions, sphere.positions);
    }
    // Three 120° turns compose through rounded sin/cos: tolerance 8 ulps of the radius.
    const Mat4 r120 = rotationYMatrix(120.0);
    Mesh out = sphere;
    for (int k = 0; k < 3; ++k)
        out = transformMesh(out, r120, Space::World, Precision::Float64);
    for (size_t v = 0; v < sphere.vertexCount(); ++v)
        expectVecNear(Vec3(out.positions[v]), Vec3(sphere.positions[v]), 8 * 3.0 * 0x1.0p-52);
}

TEST(Transform, NonUniformScaleKeepsNormalsPerpendicular) {
    Mesh sphere = makeIcosphere(2, 1.0);
    computeFaceNormals(sphere);
    const Vec3 s(3.0, 1.0, 0.5);
    const Mat4 m = modelMatrix(Vec3(1, -2, 0.5), Vec3(20, -35, 70), s);
    Mesh out = transformMesh(sphere, m, Space::World, Precision::Float64);
    double worstNaive = 0.0;
    for (size_t f = 0; f < out.triangleCount(); ++f) {
        const uint32_t* t = &out.indices[3 * f];
        const Vec3 a(out.positions[t[0]]), b(out.positions[t[1]]), c(out.positions[t[2]]);
        const Vec3 e1 = glm::normalize(b - a), e2 = glm::normalize(c - a);
        EXPECT_NEAR(glm::dot(out.faceNormals[f], e1), 0.0, 1e-14);
        EXPECT_NEAR(glm::dot(out.faceNormals[f], e2), 0.0, 1e-14);
        EXPECT_NEAR(glm::length(out.faceNormals[f]), 1.0, 1e-15);
        // The transformed face normal is the face normal of the transformed triangle.
        expectVecNear(out.faceNormals[f], faceNormal(a, b, c), 1e-13);
        // Carrying normals with M itself would not be perpendicular (the test can fail).
        const Vec3 naive = glm::normalize(Mat3(m) * sphere.faceNormals[f]);
        worstNaive = std::max(worstNaive, std::abs(glm::dot(naive, e1)));
    }
    EXPECT_GT(worstNaive, 0.1);
    // Vertex normals: ellipsoid (x/a)² + (y/b)² + (z/c)² = 1 has normal ∝ (x'/a, y'/b, z'/c)
    // at the image of the unit-sphere point p' — rotated by R.
    const Mat4 r = modelMatrix(Vec3(0), Vec3(20, -35, 70), Vec3(1));
    for (size_t v = 0; v < sphere.vertexCount(); ++v) {
        const Vec3 p(sphere.positions[v]);
        const Vec3 exact = glm::normalize(Mat3(r) * (p / s));
        expectVecNear(out.normals[v], exact, 1e-15 * 8);
    }
}

TEST(Transform, NormalMatrixIsInverseTranspose) {
    const Mat4 m = modelMatrix(Vec3(4, 5, 6), Vec3(10, 20, 30), Vec3(2, -3, 0.25));
    const Mat3 expected = glm::transpose(glm::inverse(Mat3(m)));
    const Mat3 got = normalMatrix(m);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            EXPECT_NEAR(got[c][r], expected[c][r], 1e-14);
    // Singular (flattening) scale: normals of the flattened surface point along z.
    const Mat3 flat = normalMatrix(scaleMatrix(Vec3(1, 1, 0)));
    EXPECT_EQ(flat * Vec3(0, 0, 1), Vec3(0, 0, 1));
    EXPECT_EQ(flat * Vec3(1, 0, 0), Vec3(0, 0, 0));
}

TEST(Transform, MirrorKeepsOutwardWinding) {
    Mesh cube = makeCube(1.0);
    computeFaceNormals(cube);
    Mesh mirrored =
        transformMesh(cube, scaleMatrix(Vec3(-1, 1, 1)), Space::World, Precision::Float64);
    EXPECT_DOUBLE_EQ(signedVolume(mirrored), 1.0);
    for (size_t f = 0; f < mirrored.triangleCount(); ++f) {
        const uint32_t* t = &mirrored.indices[3 * f];
        EXPECT_EQ(mirrored.faceNormals[f],
                  faceNormal(Vec3(mirrored.positions[t[0]]), Vec3(mirrored.positions[t[1]]),
                             Vec3(mirrored.positions[t[2]])));
    }
}

TEST(Transform, CopiesEverythingElseAndSetsSpace) {
    Mesh in = makeGrid(2, 1.0);
    in.colors.assign(in.vertexCount(), Vec3(0.2, 0.4, 0.6));
    in.materials = {Material{}, Material{Vec3(0.5), Vec3(0.5), Vec3(0.0), 1.0}};
    in.faceMaterials.assign(in.triangleCount(), 1);
    Mesh out =
        transformMesh(in, translationMatrix(Vec3(1, 2, 3)), Space::World, Precision::Float64);
    EXPECT_EQ(out.space, Space::World);
    EXPECT_EQ(out.colors, in.colors);
    EXPECT_EQ(out.faceIds, in.faceIds);
    EXPECT_EQ(out.faceMaterials, in.faceMaterials);
    EXPECT_EQ(out.materials.size(), 2u);
    EXPECT_EQ(out.indices, in.indices);
    EXPECT_EQ(out.normals, in.normals); // translation does not turn normals
    EXPECT_EQ(out.positions[0], in.positions[0] + Vec4(1, 2, 3, 0));
}

TEST(Transform, Float32MatchesFloat64WithinFloatRounding) {
    const Mesh sphere = makeIcosphere(3, 10.0);
    const Mat4 m = modelMatrix(Vec3(100, -50, 25), Vec3(13, 47, -71), Vec3(1.5, 0.75, 2));
    Mesh d = transformMesh(sphere, m, Space::World, Precision::Float64);
    Mesh f = transformMesh(sphere, m, Space::World, Precision::Float32);
    double worst = 0.0;
    for (size_t v = 0; v < d.vertexCount(); ++v)
        worst = std::max(worst, glm::length(Vec3(d.positions[v] - f.positions[v])));
    // |p| ≤ ~140: a few float ulps (2⁻²³·128 ≈ 1.5e-5) per component.
    EXPECT_LT(worst, 1e-4);
    EXPECT_GT(worst, 0.0); // float32 really rounds
}

TEST(Transform, InstancingOffsetsIdsAndVertices) {
    const Mesh cube = makeCube(1.0);
    const std::vector<Mat4> worldFromObject = {translationMatrix(Vec3(0)),
                                               translationMatrix(Vec3(10, 0, 0)),
                                               translationMatrix(Vec3(0, 10, 0))};
    Mesh out = instanceMesh(cube, worldFromObject, Space::World, Precision::Float64);
    EXPECT_EQ(out.space, Space::World);
    ASSERT_EQ(out.vertexCount(), 24u);
    ASSERT_EQ(out.triangleCount(), 36u);
    for (uint32_t k = 0; k < 3; ++k)
        for (uint32_t i = 0; i < 12; ++i) {
            EXPECT_EQ(out.faceIds[k * 12 + i], k * 12 + i);
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(out.indices[3 * (k * 12 + i) + c], cube.indices[3 * i + c] + 8 * k);
        }
    EXPECT_EQ(out.positions[8], cube.positions[0] + Vec4(10, 0, 0, 0));
    EXPECT_EQ(out.positions[16], cube.positions[0] + Vec4(0, 10, 0, 0));
    EXPECT_DOUBLE_EQ(signedVolume(out), 3.0);
    Mesh none = instanceMesh(cube, {}, Space::World, Precision::Float64);
    EXPECT_EQ(none.triangleCount(), 0u);
}

TEST(Transform, MergeRemapsMaterialsAndKeepsIdsUnique) {
    Mesh a = makeCube(1.0); // no normals
    a.space = Space::World;
    a.materials = {Material{Vec3(0.1), Vec3(1, 0, 0), Vec3(0), 1.0}};
    Mesh b = makeIcosphere(0, 1.0); // has normals
    b.space = Space::World;
    b.materials = {Material{}, Material{Vec3(0.2), Vec3(0, 1, 0), Vec3(0), 1.0}};
    b.faceMaterials.assign(b.triangleCount(), 1);
    b.faceMaterials[0] = 0;
    b.colors.assign(b.vertexCount(), Vec3(0.5, 0.5, 0.5));
    const Mesh* inputs[] = {&a, &b};
    Mesh m = mergeMeshes(inputs);
    EXPECT_EQ(m.space, Space::World);
    ASSERT_EQ(m.vertexCount(), 8u + 12u);
    ASSERT_EQ(m.triangleCount(), 12u + 20u);
    ASSERT_EQ(m.materials.size(), 3u);
    ASSERT_EQ(m.faceMaterials.size(), 32u);
    EXPECT_EQ(m.faceMaterials[0], 0u);
    EXPECT_EQ(m.faceMaterials[12], 1u);
    EXPECT_EQ(m.faceMaterials[13], 2u);
    EXPECT_EQ(m.materialOf(13).kd, Vec3(0, 1, 0));
    std::set<uint32_t> ids(m.faceIds.begin(), m.faceIds.end());
    EXPECT_EQ(ids.size(), 32u);
    EXPECT_EQ(m.faceIds[12], 12u); // b's ids offset by a's range
    // Normals present only in b: computed for a (cube corners are diagonals or near them).
    ASSERT_EQ(m.normals.size(), 20u);
    EXPECT_NEAR(glm::length(m.normals[0]), 1.0, 1e-15);
    EXPECT_EQ(m.normals[8], b.normals[0]);
    // Colours present only in b: a's vertices get a's kd.
    ASSERT_EQ(m.colors.size(), 20u);
    EXPECT_EQ(m.colors[0], Vec3(1, 0, 0));
    EXPECT_EQ(m.colors[8], Vec3(0.5));
    for (uint32_t i : m.indices)
        EXPECT_LT(i, m.vertexCount());
}

TEST(Transform, MergeErrors) {
    Mesh a = makeCube(1.0), b = makeCube(1.0);
    a.space = Space::World;
    b.space = Space::Camera;
    const Mesh* mixed[] = {&a, &b};
    EXPECT_THROW(mergeMeshes(mixed), InputError);
    b.space = Space::World;
    b.shading = ShadingMode::Flat;
    b.faceColors.assign(b.triangleCount(), Vec3(1));
    EXPECT_THROW(mergeMeshes(mixed), InputError);
    EXPECT_THROW(mergeMeshes(std::span<const Mesh* const>()), InputError);
}

} // namespace
} // namespace rf
