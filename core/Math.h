// Vector and matrix types shared by every stage (GLM, double precision by default).
#pragma once

#include "core/Choices.h"

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdint>

namespace rf {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat3 = glm::dmat3;
using Mat4 = glm::dmat4;
using Vec2f = glm::vec2;
using Vec3f = glm::vec3;
using Vec4f = glm::vec4;
using Mat4f = glm::mat4;

/// Arithmetic the geometry stages can be asked to use (their `precision` param).
enum class Precision { Float32, Float64 };
template <> struct ChoiceNames<Precision> {
    static constexpr std::array<std::pair<Precision, std::string_view>, 2> values{
        {{Precision::Float32, "float32"}, {Precision::Float64, "float64"}}};
};

inline bool isFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
inline bool isFinite(const Vec4& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}

/// Applies `m` to `p` in the requested precision; the float32 path rounds inputs, matrix and
/// result through float so its error is the one a float pipeline would have.
inline Vec4 transformPoint(const Mat4& m, const Vec4& p, Precision precision) {
    if (precision == Precision::Float64)
        return m * p;
    return Vec4(Mat4f(m) * Vec4f(p));
}

} // namespace rf
