// Procedural meshes: counts, closedness, outward winding, exact sizes, deterministic soup.
#include "core/geometry/Procedural.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

namespace rf {
namespace {

Vec3 xyz(const Vec4& p) { return Vec3(p); }

void expectWellFormed(const Mesh& m) {
    EXPECT_EQ(m.space, Space::Object);
    ASSERT_EQ(m.faceIds.size(), m.triangleCount());
    for (size_t f = 0; f < m.faceIds.size(); ++f)
        ASSERT_EQ(m.faceIds[f], f);
    for (uint32_t i : m.indices)
        ASSERT_LT(i, m.vertexCount());
    for (const auto& p : m.positions)
        ASSERT_EQ(p.w, 1.0);
    EXPECT_TRUE(m.normals.empty() || m.normals.size() == m.vertexCount());
}

/// Every undirected edge is used exactly twice, once in each direction: closed and
/// consistently oriented.
void expectClosedAndConsistent(const Mesh& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (size_t f = 0; f < m.triangleCount(); ++f)
        for (int k = 0; k < 3; ++k)
            ++directed[{m.indices[3 * f + k], m.indices[3 * f + (k + 1) % 3]}];
    for (const auto& [e, n] : directed) {
        EXPECT_EQ(n, 1) << "edge " << e.first << "→" << e.second << " used " << n << " times";
        EXPECT_EQ(directed.count({e.second, e.first}), 1u)
            << "edge " << e.first << "→" << e.second << " has no opposite";
    }
}

/// For a star-shaped mesh around the origin: every face normal points away from the origin.
void expectFacesPointOutward(const Mesh& m) {
    for (size_t f = 0; f < m.triangleCount(); ++f) {
        Vec3 a = xyz(m.positions[m.indices[3 * f]]), b = xyz(m.positions[m.indices[3 * f + 1]]),
             c = xyz(m.positions[m.indices[3 * f + 2]]);
        EXPECT_GT(glm::dot(faceNormal(a, b, c), (a + b + c) / 3.0), 0.0) << "face " << f;
    }
}

TEST(Procedural, Cube) {
    Mesh m = makeCube(2.0);
    expectWellFormed(m);
    EXPECT_EQ(m.vertexCount(), 8u);
    EXPECT_EQ(m.triangleCount(), 12u);
    expectClosedAndConsistent(m);
    expectFacesPointOutward(m);
    EXPECT_DOUBLE_EQ(signedVolume(m), 8.0); // exact: edge 2
    for (const auto& p : m.positions)
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(std::abs(p[k]), 1.0);
}

TEST(Procedural, IcosphereCountsAndRadius) {
    for (int level = 0; level <= 3; ++level) {
        Mesh m = makeIcosphere(level, 2.5);
        expectWellFormed(m);
        const size_t f = 20u << (2 * level);
        EXPECT_EQ(m.triangleCount(), f);
        EXPECT_EQ(m.vertexCount(), f / 2 + 2); // Euler: V = F/2 + 2 for a closed triangle mesh
        expectClosedAndConsistent(m);
        expectFacesPointOutward(m);
        for (size_t v = 0; v < m.vertexCount(); ++v) {
            EXPECT_NEAR(glm::length(xyz(m.positions[v])), 2.5, 1e-14);
            EXPECT_NEAR(glm::length(m.normals[v]), 1.0, 1e-15);
            EXPECT_NEAR(glm::dot(m.normals[v], xyz(m.positions[v]) / 2.5), 1.0, 1e-14);
        }
    }
    // Volume approaches (4/3)πr³ from below as the level grows.
    const double sphere = 4.0 / 3.0 * std::numbers::pi;
    double v2 = signedVolume(makeIcosphere(2, 1.0)), v4 = signedVolume(makeIcosphere(4, 1.0));
    EXPECT_LT(v2, v4);
    EXPECT_LT(v4, sphere);
    EXPECT_NEAR(v4, sphere, 0.01 * sphere);
}

TEST(Procedural, GridCountsAndNormal) {
    Mesh m = makeGrid(3, 6.0);
    expectWellFormed(m);
    EXPECT_EQ(m.vertexCount(), 16u);
    EXPECT_EQ(m.triangleCount(), 18u); // 2n²
    double area = 0.0;
    for (size_t f = 0; f < m.triangleCount(); ++f) {
        Vec3 a = xyz(m.positions[m.indices[3 * f]]), b = xyz(m.positions[m.indices[3 * f + 1]]),
             c = xyz(m.positions[m.indices[3 * f + 2]]);
        EXPECT_EQ(faceNormal(a, b, c), Vec3(0, 0, 1)); // counter-clockwise seen from +z
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    EXPECT_DOUBLE_EQ(area, 36.0);
    EXPECT_EQ(m.positions.front(), Vec4(-3, -3, 0, 1));
    EXPECT_EQ(m.positions.back(), Vec4(3, 3, 0, 1));
}

TEST(Procedural, Torus) {
    Mesh m = makeTorus(3.0, 1.0, 48, 24);
    expectWellFormed(m);
    EXPECT_EQ(m.vertexCount(), 48u * 24u);
    EXPECT_EQ(m.triangleCount(), 2u * 48u * 24u);
    expectClosedAndConsistent(m);
    // Torus volume 2π²Rr²; the polyhedron is inside it, within a few per cent at 48 × 24.
    const double exact = 2.0 * std::numbers::pi * std::numbers::pi * 3.0 * 1.0;
    const double v = signedVolume(m);
    EXPECT_GT(v, 0.0);
    EXPECT_LT(v, exact);
    EXPECT_NEAR(v, exact, 0.02 * exact);
    // Each face normal agrees with the analytic normals of its corners.
    for (size_t f = 0; f < m.triangleCount(); ++f) {
        const uint32_t* t = &m.indices[3 * f];
        Vec3 n = faceNormal(xyz(m.positions[t[0]]), xyz(m.positions[t[1]]), xyz(m.positions[t[2]]));
        EXPECT_GT(glm::dot(n, m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]]), 0.0);
    }
}

TEST(Procedural, TriangleSoupIsDeterministic) {
    Mesh a = makeTriangleSoup(100, 42, 5.0);
    Mesh b = makeTriangleSoup(100, 42, 5.0);
    Mesh c = makeTriangleSoup(100, 43, 5.0);
    expectWellFormed(a);
    EXPECT_EQ(a.vertexCount(), 300u);
    EXPECT_EQ(a.triangleCount(), 100u);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_NE(a.positions, c.positions);
    for (const auto& p : a.positions)
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(p[k], -5.0);
            EXPECT_LT(p[k], 5.0);
        }
    // splitmix64 reference values (seed 0: the published first output).
    SplitMix64 rng(0);
    EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
    // The first coordinate is 5·(2u − 1) with u from the first draw of seed 42.
    SplitMix64 r42(42);
    EXPECT_EQ(a.positions[0].x, 5.0 * (2.0 * (double(r42.next() >> 11) * 0x1.0p-53) - 1.0));
}

TEST(Procedural, LimitsAreInputErrors) {
    EXPECT_THROW(makeCube(0.0), InputError);
    EXPECT_THROW(makeCube(-1.0), InputError);
    EXPECT_THROW(makeCube(std::nan("")), InputError);
    EXPECT_THROW(makeIcosphere(-1, 1.0), InputError);
    EXPECT_THROW(makeIcosphere(kMaxIcosphereLevel + 1, 1.0), InputError);
    EXPECT_THROW(makeIcosphere(1, 0.0), InputError);
    EXPECT_THROW(makeGrid(0, 1.0), InputError);
    EXPECT_THROW(makeGrid(kMaxGridCells + 1, 1.0), InputError);
    EXPECT_THROW(makeTorus(1.0, 1.0, 8, 8), InputError); // r must be < R
    EXPECT_THROW(makeTorus(2.0, 1.0, 2, 8), InputError);
    EXPECT_THROW(makeTorus(2.0, 1.0, 8, kMaxTorusSegments + 1), InputError);
    EXPECT_THROW(makeTriangleSoup(0, 1, 1.0), InputError);
    EXPECT_THROW(makeTriangleSoup(kMaxSoupTriangles + 1, 1, 1.0), InputError);
    EXPECT_THROW(makeTriangleSoup(10, 1, std::numeric_limits<double>::infinity()), InputError);
    try {
        makeIcosphere(9, 1.0);
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("level"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace rf
