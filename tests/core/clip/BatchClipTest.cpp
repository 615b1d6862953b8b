// Batch clipping of rf::Mesh and rf::Lines: attributes follow the weights, face ids survive,
// inside triangles pass unchanged with their vertices shared, counters add up, bad input fails.
#include "core/clip/BatchClip.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace rf {
namespace {

/// A linear map of the homogeneous position: interpolating by the clipper's weights must give
/// exactly the map of the clipped position, for colours, normals, shade positions alike.
Vec3 linearAttribute(const Vec4& p) {
    return Vec3(0.1 * p.x + 0.2 * p.w, 0.3 * p.y - 0.1 * p.z, 0.5 * p.z + 0.25 * p.x + p.w);
}

/// An n × n grid of quads over [x0, x1] × [y0, y1] with z = 0.3·x and w = 1 + 0.1·y, every
/// per-vertex and per-face array filled.
Mesh gridMesh(int n, double x0, double x1, double y0, double y1, Space space = Space::Clip) {
    Mesh m;
    m.space = space;
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const double x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * j / n;
            const Vec4 p = space == Space::Clip ? Vec4(x, y, 0.3 * x, 1 + 0.1 * y)
                                                : Vec4(x, y, -2.0 - 0.5 * x, 1.0);
            m.positions.push_back(p);
            m.normals.push_back(linearAttribute(p) + Vec3(1, 0, 0));
            m.colors.push_back(linearAttribute(p));
            m.shadePositions.push_back(linearAttribute(p) * 2.0);
            m.shadeNormals.push_back(linearAttribute(p) - Vec3(0, 1, 0));
        }
    }
    uint32_t face = 0;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto v = uint32_t(j * (n + 1) + i);
            const auto up = v + uint32_t(n + 1);
            m.indices.insert(m.indices.end(), {v, v + 1, up + 1, v, up + 1, up});
            for (int k = 0; k < 2; ++k, ++face) {
                m.faceIds.push_back(1000 + face);
                m.faceNormals.push_back(Vec3(face, 0, 1));
                m.faceColors.push_back(Vec3(0, face, 0));
                m.faceMaterials.push_back(face % 2);
            }
        }
    }
    m.materials.push_back(Material{});
    return m;
}

void expectCountersAddUp(const ClipCounters& c, const Mesh& out) {
    EXPECT_EQ(c.primitivesIn,
              c.triviallyAccepted + c.triviallyRejected + c.clipped + c.clippedAway);
    EXPECT_EQ(c.primitivesOut, out.triangleCount());
}

struct MeshVariant {
    ClipMethod method;
    double guardBand;
    Precision precision;
    std::string name() const {
        return std::string(method == ClipMethod::SutherlandHodgman ? "SutherlandHodgman"
                                                                   : "GuardBand") +
               (precision == Precision::Float32 ? "Float32" : "Float64");
    }
};

class MeshClipVariant : public ::testing::TestWithParam<MeshVariant> {};

TEST_P(MeshClipVariant, InsideMeshPassesUnchanged) {
    const MeshVariant v = GetParam();
    const Mesh in = gridMesh(6, -0.8, 0.8, -0.8, 0.8);
    ClipCounters c;
    const Mesh out = clipMeshHomogeneous(in, v.method, v.guardBand, v.precision, c);
    EXPECT_EQ(c.triviallyAccepted, in.triangleCount());
    EXPECT_EQ(c.primitivesOut, in.triangleCount());
    expectCountersAddUp(c, out);
    EXPECT_EQ(out.positions, in.positions); // shared, not duplicated, not rounded
    EXPECT_EQ(out.indices, in.indices);
    EXPECT_EQ(out.normals, in.normals);
    EXPECT_EQ(out.colors, in.colors);
    EXPECT_EQ(out.shadePositions, in.shadePositions);
    EXPECT_EQ(out.shadeNormals, in.shadeNormals);
    EXPECT_EQ(out.faceIds, in.faceIds);
    EXPECT_EQ(out.faceNormals, in.faceNormals);
    EXPECT_EQ(out.faceColors, in.faceColors);
    EXPECT_EQ(out.faceMaterials, in.faceMaterials);
    EXPECT_EQ(out.space, Space::Clip);
    EXPECT_EQ(out.materials.size(), in.materials.size());
}

TEST_P(MeshClipVariant, StraddlingMeshInterpolatesAttributesAndKeepsFaceIds) {
    const MeshVariant v = GetParam();
    const Mesh in = gridMesh(9, -3.3, 3.1, -2.9, 3.4);
    ClipCounters c;
    const Mesh out = clipMeshHomogeneous(in, v.method, v.guardBand, v.precision, c);
    expectCountersAddUp(c, out);
    EXPECT_GT(c.triviallyAccepted, 0u);
    EXPECT_GT(c.triviallyRejected, 0u);
    EXPECT_GT(c.clipped, 0u);
    const double g = v.method == ClipMethod::GuardBand ? v.guardBand : 1.0;
    // Attributes are linear in the position: a = b·a_i = f(b·P_i) = f(position), up to the
    // position's own rounding (float path: positions computed in float).
    const double tol = v.precision == Precision::Float32 ? 2e-6 : 1e-14;
    ASSERT_EQ(out.colors.size(), out.positions.size());
    ASSERT_EQ(out.normals.size(), out.positions.size());
    for (size_t i = 0; i < out.positions.size(); ++i) {
        const Vec4& p = out.positions[i];
        const Vec3 f = linearAttribute(p);
        for (int k = 0; k < 3; ++k) {
            ASSERT_NEAR(out.colors[i][k], f[k], tol * 8) << i;
            ASSERT_NEAR(out.normals[i][k], f[k] + (k == 0 ? 1 : 0), tol * 8) << i;
            ASSERT_NEAR(out.shadePositions[i][k], 2 * f[k], tol * 16) << i;
            ASSERT_NEAR(out.shadeNormals[i][k], f[k] - (k == 1 ? 1 : 0), tol * 8) << i;
        }
        ASSERT_LE(std::abs(p.x), g * p.w * (1 + 1e-6));
        ASSERT_LE(std::abs(p.y), g * p.w * (1 + 1e-6));
        ASSERT_LE(std::abs(p.z), p.w * (1 + 1e-6));
    }
    // Per-face data comes from the source triangle, and each output triangle lies inside it.
    ASSERT_EQ(out.faceIds.size(), out.triangleCount());
    for (size_t f = 0; f < out.triangleCount(); ++f) {
        const uint32_t src = out.faceIds[f] - 1000;
        ASSERT_LT(src, in.triangleCount());
        EXPECT_EQ(out.faceNormals[f], in.faceNormals[src]);
        EXPECT_EQ(out.faceColors[f], in.faceColors[src]);
        EXPECT_EQ(out.faceMaterials[f], in.faceMaterials[src]);
        Vec4 centroid(0.0);
        for (int k = 0; k < 3; ++k)
            centroid += out.positions[out.indices[3 * f + size_t(k)]] / 3.0;
        // Barycentric coordinates of the centroid in the source triangle (x, y plane of clip
        // space; the grid is planar there).
        const Vec2 a(in.positions[in.indices[3 * src]]), b(in.positions[in.indices[3 * src + 1]]),
            e(in.positions[in.indices[3 * src + 2]]);
        const Vec2 q(centroid);
        const double det = (b.x - a.x) * (e.y - a.y) - (e.x - a.x) * (b.y - a.y);
        const double l1 = ((q.x - a.x) * (e.y - a.y) - (e.x - a.x) * (q.y - a.y)) / det;
        const double l2 = ((b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y)) / det;
        EXPECT_GE(l1, -1e-6);
        EXPECT_GE(l2, -1e-6);
        EXPECT_LE(l1 + l2, 1 + 1e-6);
    }
    // Vertices of accepted triangles are shared: fewer output vertices than 3 per triangle.
    EXPECT_LT(out.vertexCount(), 3 * out.triangleCount());
}

TEST_P(MeshClipVariant, OutsideMeshIsEmpty) {
    const MeshVariant v = GetParam();
    const Mesh in = gridMesh(4, 3.0, 5.0, -1, 1); // x > 2·w everywhere
    ClipCounters c;
    const Mesh out = clipMeshHomogeneous(in, v.method, v.guardBand, v.precision, c);
    EXPECT_EQ(c.triviallyRejected, in.triangleCount());
    EXPECT_EQ(out.triangleCount(), 0u);
    EXPECT_EQ(out.vertexCount(), 0u);
    expectCountersAddUp(c, out);
}

INSTANTIATE_TEST_SUITE_P(
    All, MeshClipVariant,
    ::testing::Values(MeshVariant{ClipMethod::SutherlandHodgman, 1.0, Precision::Float64},
                      MeshVariant{ClipMethod::SutherlandHodgman, 1.0, Precision::Float32},
                      MeshVariant{ClipMethod::GuardBand, 1.5, Precision::Float64},
                      MeshVariant{ClipMethod::GuardBand, 1.5, Precision::Float32}),
    [](const ::testing::TestParamInfo<MeshVariant>& p) { return p.param.name(); });

TEST(ClipMesh, MissingFaceIdsBecomeSourceIndices) {
    Mesh in = gridMesh(3, -2, 2, -2, 2);
    in.faceIds.clear();
    in.normals.clear();
    ClipCounters c;
    const Mesh out =
        clipMeshHomogeneous(in, ClipMethod::SutherlandHodgman, 1, Precision::Float64, c);
    ASSERT_EQ(out.faceIds.size(), out.triangleCount());
    EXPECT_TRUE(out.normals.empty());
    for (size_t f = 0; f < out.triangleCount(); ++f) {
        ASSERT_LT(out.faceIds[f], in.triangleCount());
        EXPECT_EQ(out.faceColors[f], in.faceColors[out.faceIds[f]]);
    }
}

TEST(ClipMesh, FrustumInCameraSpace) {
    // A camera-space grid tilted through the near plane z = −1 and the sides.
    const Mesh in = gridMesh(8, -3, 3, -2, 2, Space::Camera);
    const Frustum f = makePerspectiveFrustum(60.0, 1.0, 1.0, 50.0);
    for (Precision pr : {Precision::Float64, Precision::Float32}) {
        ClipCounters c;
        const Mesh out = clipMeshFrustum(in, f, pr, c);
        expectCountersAddUp(c, out);
        EXPECT_GT(c.clipped, 0u);
        EXPECT_GT(c.triviallyAccepted + c.triviallyRejected, 0u);
        EXPECT_EQ(out.space, Space::Camera);
        const double tol = pr == Precision::Float32 ? 2e-5 : 1e-13;
        for (size_t i = 0; i < out.positions.size(); ++i) {
            const Vec4& p = out.positions[i];
            EXPECT_EQ(p.w, 1.0);
            for (const Vec4& q : f.planes)
                EXPECT_GE(q.x * p.x + q.y * p.y + q.z * p.z + q.w, -tol);
            const Vec3 a = linearAttribute(p);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(out.colors[i][k], a[k], tol);
        }
    }
}

TEST(ClipMesh, BadInputIsInputError) {
    ClipCounters c;
    Mesh m = gridMesh(2, -1, 1, -1, 1);
    m.indices[4] = 999;
    EXPECT_THROW(clipMeshHomogeneous(m, ClipMethod::SutherlandHodgman, 1, Precision::Float64, c),
                 InputError);
    m = gridMesh(2, -1, 1, -1, 1);
    m.colors.pop_back();
    EXPECT_THROW(clipMeshHomogeneous(m, ClipMethod::SutherlandHodgman, 1, Precision::Float64, c),
                 InputError);
    m = gridMesh(2, -1, 1, -1, 1);
    m.faceColors.pop_back();
    EXPECT_THROW(clipMeshFrustum(m, makePerspectiveFrustum(60, 1, 1, 2), Precision::Float64, c),
                 InputError);
    m = gridMesh(2, -1, 1, -1, 1);
    m.positions[3].x = std::numeric_limits<double>::quiet_NaN();
    try {
        clipMeshHomogeneous(m, ClipMethod::SutherlandHodgman, 1, Precision::Float64, c);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("positions[3].x"), std::string::npos) << e.what();
    }
    m = gridMesh(2, -1, 1, -1, 1);
    EXPECT_THROW(clipMeshHomogeneous(m, ClipMethod::GuardBand, 0.5, Precision::Float64, c),
                 InputError);
}

TEST(ClipLines, TwoDWindowKeepsSegmentDataAndCounts) {
    // The lecture's window 0..10 with four segments: accepted, trivially rejected, clipped,
    // and clipped away (both outside, AND = 0, missing the corner).
    Lines in;
    in.points = {Vec4(1, 1, 0.1, 1),   Vec4(9, 9, 0.9, 1),   Vec4(5, 11, 0, 1), Vec4(12, 12, 0, 1),
                 Vec4(12, 11, 0.0, 1), Vec4(-2, -6, 1.0, 1), Vec4(-2, 9, 0, 1), Vec4(1, 12, 0, 1)};
    in.colors = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)};
    in.labels = {"AB", "CD", "EF", "GH"};
    for (LineClipMethod m : {LineClipMethod::CohenSutherland, LineClipMethod::LiangBarsky}) {
        ClipCounters c;
        const Lines out = clipLines2D(in, {0, 10, 0, 10}, m, Precision::Float64, c);
        EXPECT_EQ(c.primitivesIn, 4u);
        EXPECT_EQ(c.triviallyAccepted, 1u);
        EXPECT_EQ(c.triviallyRejected, 1u);
        EXPECT_EQ(c.clipped, 1u);
        EXPECT_EQ(c.clippedAway, 1u);
        ASSERT_EQ(c.primitivesOut, 2u);
        ASSERT_EQ(out.segmentCount(), 2u);
        EXPECT_EQ(out.ids, (std::vector<uint32_t>{0, 2}));
        EXPECT_EQ(out.labels, (std::vector<std::string>{"AB", "EF"}));
        EXPECT_EQ(out.colors[1], Vec3(0, 0, 1));
        EXPECT_EQ(out.points[0], in.points[0]);
        EXPECT_EQ(out.points[1], in.points[1]);
        // Clipped at t0 = 1/7 (x = 10) and t1 = 11/17 (y = 0): depth z follows t.
        EXPECT_EQ(out.points[2].x, 10.0);
        EXPECT_NEAR(out.points[2].z, 1.0 / 7.0, 1e-15);
        EXPECT_EQ(out.points[3].y, 0.0);
        EXPECT_NEAR(out.points[3].z, 11.0 / 17.0, 1e-15);
        EXPECT_EQ(out.points[3].w, 1.0);
    }
}

TEST(ClipLines, ThreeDAndHomogeneous) {
    Lines in;
    in.space = Space::Camera;
    in.points = {Vec4(1.0, 0.0, -0.5, 1), Vec4(1.5, 0.0, -2.5, 1)};
    ClipCounters c;
    const Lines out = clipLines3D(in, {-10, 10, -10, 10, -1, -2}, LineClipMethod::CohenSutherland,
                                  Precision::Float64, c);
    ASSERT_EQ(out.segmentCount(), 1u);
    EXPECT_EQ(out.points[0], Vec4(1.125, 0, -1, 1));
    EXPECT_EQ(out.points[1], Vec4(1.375, 0, -2, 1));
    EXPECT_EQ(out.space, Space::Camera);

    Lines h;
    h.space = Space::Clip;
    h.points = {Vec4(0, 0, 0, 1), Vec4(3, 0, 0, 1), Vec4(0, 0, 0, -1), Vec4(0, 0, 0.5, -2)};
    h.ids = {7, 8};
    const Lines ho = clipLinesHomogeneous(h, LineClipMethod::LiangBarsky, Precision::Float32, c);
    ASSERT_EQ(ho.segmentCount(), 1u);
    EXPECT_EQ(ho.ids, (std::vector<uint32_t>{7}));
    EXPECT_EQ(ho.points[1], Vec4(1, 0, 0, 1));
    EXPECT_EQ(c.triviallyRejected, 1u);

    Lines bad;
    bad.points = {Vec4(0), Vec4(1), Vec4(2)};
    EXPECT_THROW(clipLinesHomogeneous(bad, LineClipMethod::LiangBarsky, Precision::Float64, c),
                 InputError);
    bad.points = {Vec4(0, 0, 0, 1), Vec4(std::nan(""), 0, 0, 1)};
    EXPECT_THROW(clipLines2D(bad, {}, LineClipMethod::CohenSutherland, Precision::Float64, c),
                 InputError);
}

} // namespace
} // namespace rf
