// depth in [0,1] → stored depth bits and back: unorm16/unorm24 fixed point, float32 and
// reversed float32 (stored = 1 − depth), with a compare that follows the storage order.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace rf {

/// How a z-buffer stores depth. Unorm: round(d·(2^n − 1)); Float32: float(d);
/// Float32Reversed: float(1 − d), which puts float's fine spacing near the far plane where
/// perspective depth crowds.
enum class DepthFormat { Unorm16, Unorm24, Float32, Float32Reversed };

/// The test a new fragment must pass against the stored depth (in depth terms: nearer wins).
enum class DepthCompare { Less, LessEqual };

/// "unorm16", "unorm24", "float32", "float32_reversed".
const char* depthFormatName(DepthFormat format);
std::optional<DepthFormat> parseDepthFormat(std::string_view name);
/// "less", "lequal".
const char* depthCompareName(DepthCompare compare);
std::optional<DepthCompare> parseDepthCompare(std::string_view name);

/// Stored bits of `depth` (0 = near, 1 = far). Depth is clamped to [0,1] first (NaN counts
/// as far); unorm values are integers, float formats hold the float's bit pattern. For every
/// format the stored values of non-negative floats order like unsigned integers, so
/// depthPasses compares bits directly.
uint32_t encodeDepth(DepthFormat format, double depth);

/// The depth a stored value stands for, in [0,1]: v / (2^n − 1), float(v), 1 − float(v).
/// encodeDepth(decodeDepth(v)) == v for unorm and float32; for reversed float32 whenever
/// float(v) ≥ 2^-30 (1 − f is exact in double there).
double decodeDepth(DepthFormat format, uint32_t stored);

/// Whether a fragment with stored value `incoming` replaces `stored`. Stored order follows
/// depth for unorm/float32 and is inverted for reversed float32 (Less becomes Greater).
inline bool depthPasses(DepthFormat format, DepthCompare compare, uint32_t incoming,
                        uint32_t stored) {
    if (format == DepthFormat::Float32Reversed)
        return compare == DepthCompare::Less ? incoming > stored : incoming >= stored;
    return compare == DepthCompare::Less ? incoming < stored : incoming <= stored;
}

/// Distance between adjacent stored values around `depth` (the depth resolution there):
/// 1/(2^n − 1) for unorm, the float spacing of d (or of 1 − d when reversed) for float.
double depthStep(DepthFormat format, double depth);

} // namespace rf
