// normalizeAll and normalizeAllFloat (four at a time where the CPU has AVX2) against the
// one-at-a-time functions, bit for bit, and against unit length in long double.
#include "core/geometry/UnitVectors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace rf {
namespace {

// Random vectors of every scale, with the cases the test for a usable length decides: zero,
// signed zeros, a length that underflows or overflows, infinities and NaN.
std::vector<Vec3> awkwardVectors(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> e(-40, 40);
    std::vector<Vec3> v;
    for (size_t i = 0; i < n; ++i)
        v.push_back(Vec3(u(rng), u(rng), u(rng)) * std::ldexp(1.0, e(rng)));
    const double inf = std::numeric_limits<double>::infinity();
    const Vec3 special[] = {Vec3(0.0),
                            Vec3(-0.0, 0.0, -0.0),
                            Vec3(1e-170, -2e-170, 3e-170), // x·x underflows in double
                            Vec3(1e-30, 0.0, 2e-30),       // and in float
                            Vec3(1e160, -1e160, 1e160),    // x·x overflows in double
                            Vec3(3e20, -1e20, 1e20),       // and in float
                            Vec3(inf, 0.0, 0.0),
                            Vec3(-inf, 1.0, 2.0),
                            Vec3(std::nan(""), 0.0, 1.0),
                            Vec3(0.0, 0.0, -1.0),
                            Vec3(1.0, 1.0, 1.0),
                            Vec3(3e38, 3e38, 0.0)}; // beyond float
    for (size_t k = 0; k < std::size(special) && k < v.size(); ++k)
        v[(k * 7919) % v.size()] = special[k];
    return v;
}

bool sameBits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(UnitVectors, NormalizeAllGivesTheOneAtATimeBytes) {
    const Mat3 m =
        Mat3(glm::dvec3(0.3, -1.2, 0.5), glm::dvec3(2.0, 0.1, -0.7), glm::dvec3(-0.4, 0.9, 1.7));
    for (const size_t n : {size_t(0), size_t(1), size_t(3), size_t(4), size_t(5), size_t(1027)}) {
        const std::vector<Vec3> src = awkwardVectors(n, uint32_t(n) + 1);
        for (const Mat3* matrix : {static_cast<const Mat3*>(nullptr), &m}) {
            std::vector<Vec3> out(n, Vec3(7.0));
            normalizeAll(matrix, src.data(), out.data(), n);
            std::vector<Vec3> inPlace = src;
            normalizeAll(matrix, inPlace.data(), inPlace.data(), n);
            for (size_t i = 0; i < n; ++i) {
                const Vec3 want = normalizeOrZero(matrix ? *matrix * src[i] : src[i]);
                EXPECT_TRUE(sameBits(out[i], want))
                    << "n " << n << ", vector " << i << (matrix ? " with" : " without")
                    << " the matrix: " << out[i].x << " " << out[i].y << " " << out[i].z << " vs "
                    << want.x << " " << want.y << " " << want.z;
                EXPECT_TRUE(sameBits(inPlace[i], want)) << "in place, vector " << i;
            }
        }
    }
}

TEST(UnitVectors, NormalizeAllFloatGivesTheOneAtATimeBytes) {
    const glm::mat3 m(
        Mat3(glm::dvec3(0.3, -1.2, 0.5), glm::dvec3(2.0, 0.1, -0.7), glm::dvec3(-0.4, 0.9, 1.7)));
    for (const size_t n : {size_t(2), size_t(4), size_t(9), size_t(1030)}) {
        const std::vector<Vec3> src = awkwardVectors(n, uint32_t(n) + 100);
        std::vector<Vec3> out(n);
        normalizeAllFloat(m, src.data(), out.data(), n);
        for (size_t i = 0; i < n; ++i) {
            const Vec3 want = normalizeOrZeroFloat(m, src[i]);
            EXPECT_TRUE(sameBits(out[i], want))
                << "n " << n << ", vector " << i << ": " << out[i].x << " " << out[i].y << " "
                << out[i].z << " vs " << want.x << " " << want.y << " " << want.z;
        }
    }
}

TEST(UnitVectors, ResultsAreUnitOrZero) {
    const size_t n = 4096;
    const std::vector<Vec3> src = awkwardVectors(n, 5);
    std::vector<Vec3> out(n);
    normalizeAll(nullptr, src.data(), out.data(), n);
    size_t units = 0;
    for (size_t i = 0; i < n; ++i) {
        const long double x = out[i].x, y = out[i].y, z = out[i].z;
        const long double len = std::sqrt(x * x + y * y + z * z);
        if (out[i] == Vec3(0.0)) {
            const long double sx = src[i].x, sy = src[i].y, sz = src[i].z;
            const long double sourceLength = std::sqrt(sx * sx + sy * sy + sz * sz);
            // Only where the double length is 0 or not finite.
            EXPECT_TRUE(!(sourceLength > 1e-150L && sourceLength < 1e150L) ||
                        !std::isfinite(double(sourceLength)))
                << "vector " << i << " of length " << double(sourceLength) << " gave 0";
            continue;
        }
        ++units;
        EXPECT_NEAR(double(len), 1.0, 4e-16) << "vector " << i;
        // The same direction: the cross product with the source vanishes.
        const Vec3 c = glm::cross(out[i], src[i] / glm::length(src[i]));
        EXPECT_LT(glm::length(c), 1e-15) << "vector " << i;
    }
    EXPECT_GT(units, n - 20);
}

} // namespace
} // namespace rf
