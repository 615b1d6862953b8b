#include "core/geometry/UnitVectors.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#if (defined(__x86_64__) || defined(__i386__)) && !defined(RF_NO_AVX2_PATH)
#include <immintrin.h>
#define RF_UNIT_LANES 1
#else
#define RF_UNIT_LANES 0
#endif

namespace rf {

namespace {

inline Vec3 unitOf(const Mat3* m, const Vec3& v) { return normalizeOrZero(m ? *m * v : v); }

#if RF_UNIT_LANES
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi" // internal and inlined: no vector crosses an ABI
typedef double D4 __attribute__((vector_size(32)));
typedef float F4 __attribute__((vector_size(16)));
#define RF_UNIT_TARGET __attribute__((target("avx2")))

// Four vectors (12 doubles, x y z x y z ...) as their x, y and z lanes, and back.
[[gnu::always_inline]] RF_UNIT_TARGET inline void loadFour(const Vec3* p, D4& x, D4& y, D4& z) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    D4 a, b, c;
    std::memcpy(&a, reinterpret_cast<const double*>(p), sizeof a);
    std::memcpy(&b, reinterpret_cast<const double*>(p) + 4, sizeof b);
    std::memcpy(&c, reinterpret_cast<const double*>(p) + 8, sizeof c);
    x = __builtin_shufflevector(__builtin_shufflevector(a, b, 0, 3, 6, 7), c, 0, 1, 2, 5);
    y = __builtin_shufflevector(__builtin_shufflevector(a, b, 1, 4, 7, 7), c, 0, 1, 2, 6);
    z = __builtin_shufflevector(__builtin_shufflevector(a, b, 2, 5, 5, 5), c, 0, 1, 4, 7);
}

[[gnu::always_inline]] RF_UNIT_TARGET inline void storeFour(Vec3* p, D4 x, D4 y, D4 z) {
    const D4 a = __builtin_shufflevector(__builtin_shufflevector(x, y, 0, 4, 1, 5), z, 0, 1, 4, 2);
    const D4 b = __builtin_shufflevector(__builtin_shufflevector(y, z, 1, 5, 2, 6), x, 0, 1, 6, 2);
    const D4 c = __builtin_shufflevector(__builtin_shufflevector(x, y, 3, 7, 3, 7), z, 6, 0, 1, 7);
    std::memcpy(reinterpret_cast<double*>(p), &a, sizeof a);
    std::memcpy(reinterpret_cast<double*>(p) + 4, &b, sizeof b);
    std::memcpy(reinterpret_cast<double*>(p) + 8, &c, sizeof c);
}

[[gnu::always_inline]] RF_UNIT_TARGET inline D4 sqrtLanes(D4 v) {
    return D4(_mm256_sqrt_pd(__m256d(v)));
}
[[gnu::always_inline]] RF_UNIT_TARGET inline F4 sqrtLanes(F4 v) {
    return F4(_mm_sqrt_ps(__m128(v)));
}
[[gnu::always_inline]] RF_UNIT_TARGET inline F4 toFloat(D4 v) {
    return F4(_mm256_cvtpd_ps(__m256d(v)));
}
[[gnu::always_inline]] RF_UNIT_TARGET inline D4 toDouble(F4 v) {
    return D4(_mm256_cvtps_pd(__m128(v)));
}

// normalizeOrZero(m · v) in lanes of double or float (V), m's elements of the same type (or
// no m): per lane glm's m · v ((m0·x + m1·y) + m2·z per row), the length
// sqrt((x·x + y·y) + z·z), the test len > 0 and finite (len ≤ the type's max: a NaN fails)
// and the three divisions.
template <class V, class Mat>
[[gnu::always_inline]] RF_UNIT_TARGET inline void unitLanes(const Mat* m, V& x, V& y, V& z) {
    using T = std::remove_reference_t<decltype(x[0])>;
    if (m) {
        const Mat& a = *m;
        const V rx = (a[0][0] * x + a[1][0] * y) + a[2][0] * z;
        const V ry = (a[0][1] * x + a[1][1] * y) + a[2][1] * z;
        const V rz = (a[0][2] * x + a[1][2] * y) + a[2][2] * z;
        x = rx;
        y = ry;
        z = rz;
    }
    const V len = sqrtLanes((x * x + y * y) + z * z);
    const auto ok = (len > V{}) & (len <= V{} + std::numeric_limits<T>::max());
    using M = decltype(ok);
    x = (V)((M)(x / len) & ok);
    y = (V)((M)(y / len) & ok);
    z = (V)((M)(z / len) & ok);
}

RF_UNIT_TARGET void normalizeLanes(const Mat3* m, const Vec3* src, Vec3* dst, size_t n) {
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        D4 x, y, z;
        loadFour(src + i, x, y, z);
        unitLanes(m, x, y, z);
        storeFour(dst + i, x, y, z);
    }
    for (; i < n; ++i)
        dst[i] = unitOf(m, src[i]);
}

// normalizeAllFloat four at a time: the lanes rounded to float (vcvtpd2ps, as glm::vec3(v)),
// made unit in float, widened back (vcvtps2pd).
RF_UNIT_TARGET void normalizeLanesFloat(const glm::mat3& a, const Vec3* src, Vec3* dst, size_t n) {
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        D4 dx, dy, dz;
        loadFour(src + i, dx, dy, dz);
        F4 x = toFloat(dx), y = toFloat(dy), z = toFloat(dz);
        unitLanes(&a, x, y, z);
        storeFour(dst + i, toDouble(x), toDouble(y), toDouble(z));
    }
    for (; i < n; ++i)
        dst[i] = normalizeOrZeroFloat(a, src[i]);
}
#pragma GCC diagnostic pop

bool lanesAvailable() {
    static const bool lanes = __builtin_cpu_supports("avx2");
    return lanes;
}
#endif

} // namespace

void normalizeAll(const Mat3* m, const Vec3* src, Vec3* dst, size_t n) {
#if RF_UNIT_LANES
    if (lanesAvailable())
        return normalizeLanes(m, src, dst, n);
#endif
    for (size_t i = 0; i < n; ++i)
        dst[i] = unitOf(m, src[i]);
}

void normalizeAllFloat(const glm::mat3& m, const Vec3* src, Vec3* dst, size_t n) {
#if RF_UNIT_LANES
    if (lanesAvailable())
        return normalizeLanesFloat(m, src, dst, n);
#endif
    for (size_t i = 0; i < n; ++i)
        dst[i] = normalizeOrZeroFloat(m, src[i]);
}

} // namespace rf
