// Unit vectors in float64: one normal at a time, and whole arrays four at a time.
#pragma once

#include "core/Math.h"

#include <cmath>
#include <cstddef>

namespace rf {

/// v / |v|, or 0 where |v| is 0 or not finite; |v| = sqrt((x·x + y·y) + z·z), as glm::length.
inline Vec3 normalizeOrZero(const Vec3& v) {
    const double len = glm::length(v);
    if (!(len > 0.0) || !std::isfinite(len))
        return Vec3(0.0);
    return v / len;
}

/// The same in float32: m · v with v rounded to float (m is float already), its length and the
/// divisions in float, the result widened to double.
inline Vec3 normalizeOrZeroFloat(const glm::mat3& m, const Vec3& v) {
    const glm::vec3 r = m * glm::vec3(v);
    const float len = glm::length(r);
    return len > 0.0f && std::isfinite(len) ? Vec3(r / len) : Vec3(0.0);
}

/// dst[i] = normalizeOrZero(m · src[i]) for i < n, or normalizeOrZero(src[i]) when m is null;
/// dst may be src. Four vectors at a time with AVX2 where the CPU has it, the same IEEE
/// operations per lane in the same order (no fused multiply-add), so the same bytes as one at
/// a time: the square roots and divisions then take a quarter of the issue slots.
void normalizeAll(const Mat3* m, const Vec3* src, Vec3* dst, size_t n);
/// dst[i] = normalizeOrZeroFloat(m, src[i]) for i < n, four at a time in the same way.
void normalizeAllFloat(const glm::mat3& m, const Vec3* src, Vec3* dst, size_t n);

} // namespace rf
