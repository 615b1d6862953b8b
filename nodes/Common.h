// Small helpers the built-in stages share: common params and JSON shape checks.
#pragma once

#include "core/engine/Node.h"

#include <string>

namespace rf::nodes {

/// The `precision` param every geometry stage takes.
inline ParamDecl precisionParam() {
    return ParamDecl::choiceOf("precision", Precision::Float32,
                               "arithmetic of this stage (float32 rounds every operation)");
}

/// The exact counterpart of a stage with a `precision` param: `type` ("" = itself) in float64.
inline ExactCounterpart float64Counterpart(std::string type = "") {
    return {std::move(type), Json{{"precision", "float64"}}};
}

/// "" when `v` is an array of three finite numbers, each within [lo, hi].
std::string checkVec3In(const Json& v, double lo, double hi);
/// null, or [x, y, width, height] of integers with width, height ≥ 1 and every value within
/// ±2^24 (a pixel rectangle).
std::string checkPixelRect(const Json& v);

inline Vec3 toVec3(const Json& v) {
    return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

} // namespace rf::nodes
