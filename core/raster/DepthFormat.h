// depth in [0,1] → stored depth bits and back: unorm16/unorm24 fixed point, float32 and
// reversed float32 (stored = 1 − depth), with a compare that follows the storage order.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace rf {

/// How a z-buffer stores depth. Unorm: round(d·(2^n − 1)); Float32: float(d);
/// Float32Reversed: float(1 − d), which puts float's fine spacing near the far plane where
/// perspective depth crowds; Decimal: round(d·10^k) with k decimal digits (1..9), the
/// lecture's example of a depth buffer cut short (0.89485 and 0.89501 both store as 0.895).
enum class DepthFormat { Unorm16, Unorm24, Float32, Float32Reversed, Decimal };

/// Decimal digits of DepthFormat::Decimal: 1 … kMaxDecimalDigits (10^9 < 2^32). The other
/// formats ignore the digits argument of the functions below.
constexpr int kMaxDecimalDigits = 9;
constexpr int kDefaultDecimalDigits = 3;

/// The test a new fragment must pass against the stored depth, in depth terms (Less: the
/// incoming fragment is nearer), as glDepthFunc's eight functions.
enum class DepthCompare { Never, Less, Equal, LessEqual, Greater, NotEqual, GreaterEqual, Always };

/// "unorm16", "unorm24", "float32", "float32_reversed", "decimal".
const char* depthFormatName(DepthFormat format);
std::optional<DepthFormat> parseDepthFormat(std::string_view name);
/// "never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always".
const char* depthCompareName(DepthCompare compare);
std::optional<DepthCompare> parseDepthCompare(std::string_view name);

/// Stored bits of `depth` (0 = near, 1 = far). Depth is clamped to [0,1] first (NaN counts
/// as far); unorm values are integers, float formats hold the float's bit pattern. For every
/// format the stored values of non-negative floats order like unsigned integers, so
/// depthPasses compares bits directly.
uint32_t encodeDepth(DepthFormat format, double depth, int digits = kDefaultDecimalDigits);

/// The depth a stored value stands for, in [0,1]: v / (2^n − 1), float(v), 1 − float(v),
/// v / 10^k.
/// encodeDepth(decodeDepth(v)) == v for unorm and float32; for reversed float32 whenever
/// float(v) ≥ 2^-30 (1 − f is exact in double there).
double decodeDepth(DepthFormat format, uint32_t stored, int digits = kDefaultDecimalDigits);

/// a `compare` b in the order of T (stored values: unsigned; decoded depths: 0 near).
template <class T> constexpr bool compareInOrder(DepthCompare compare, T a, T b) {
    switch (compare) {
    case DepthCompare::Never: return false;
    case DepthCompare::Less: return a < b;
    case DepthCompare::Equal: return a == b;
    case DepthCompare::LessEqual: return a <= b;
    case DepthCompare::Greater: return a > b;
    case DepthCompare::NotEqual: return a != b;
    case DepthCompare::GreaterEqual: return a >= b;
    case DepthCompare::Always: return true;
    }
    return false;
}

/// a `compare` b on stored values, in their own (unsigned) order.
constexpr bool compareStored(DepthCompare compare, uint32_t a, uint32_t b) {
    return compareInOrder(compare, a, b);
}

/// Whether a fragment with stored value `incoming` passes against `stored`. Stored order
/// follows depth for unorm/float32 and is inverted for reversed float32 (depth a < depth b ⇔
/// bits a > bits b), so there the operands are exchanged.
constexpr bool depthPasses(DepthFormat format, DepthCompare compare, uint32_t incoming,
                           uint32_t stored) {
    return format == DepthFormat::Float32Reversed ? compareStored(compare, stored, incoming)
                                                  : compareStored(compare, incoming, stored);
}

/// The compare with its operands exchanged (less ↔ greater, lequal ↔ gequal; the symmetric ones
/// unchanged): a test in depth terms on depths stored in reversed order (1 near, 0 far).
constexpr DepthCompare mirrored(DepthCompare compare) {
    switch (compare) {
    case DepthCompare::Less: return DepthCompare::Greater;
    case DepthCompare::LessEqual: return DepthCompare::GreaterEqual;
    case DepthCompare::Greater: return DepthCompare::Less;
    case DepthCompare::GreaterEqual: return DepthCompare::LessEqual;
    default: return compare;
    }
}

/// Distance between adjacent stored values around `depth` (the depth resolution there):
/// 1/(2^n − 1) for unorm, the float spacing of d (or of 1 − d when reversed) for float.
double depthStep(DepthFormat format, double depth, int digits = kDefaultDecimalDigits);

/// glPolygonOffset's offset of a triangle, in depth terms (positive: farther, in every format):
/// factor·slope + units·r, where slope = max(|∂z/∂x|, |∂z/∂y|) per pixel over the triangle and
/// r = the depth resolution where the triangle's stored values are coarsest (depthStep at the
/// vertex depth zMax, or zMin for reversed float32, whose stored value is 1 − z). Added to
/// each fragment's depth after depth clipping, the sum clamped to [0, 1], as in GL.
double polygonOffset(DepthFormat format, double factor, double units, double slope, double zMin,
                     double zMax, int digits = kDefaultDecimalDigits);

} // namespace rf
