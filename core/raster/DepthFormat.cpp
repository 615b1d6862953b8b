#include "core/raster/DepthFormat.h"

#include <bit>
#include <cmath>

namespace rf {

namespace {

constexpr double kUnorm16Max = 65535.0;
constexpr double kUnorm24Max = 16777215.0;

double clampDepth(double d) {
    if (!(d > 0.0)) // NaN → far; −0 and below → +0, so float bits order like integers
        return std::isnan(d) ? 1.0 : 0.0;
    return d > 1.0 ? 1.0 : d;
}

double powerOfTen(int digits) { // exact in double for every allowed digit count
    double p = 1.0;
    for (int i = 0; i < digits; ++i)
        p *= 10.0;
    return p;
}

double floatSpacing(float f) { // distance to the next float up
    return double(std::nextafter(f, 2.0f)) - double(f);
}

} // namespace

const char* depthFormatName(DepthFormat format) {
    switch (format) {
    case DepthFormat::Unorm16: return "unorm16";
    case DepthFormat::Unorm24: return "unorm24";
    case DepthFormat::Float32: return "float32";
    case DepthFormat::Float32Reversed: return "float32_reversed";
    case DepthFormat::Decimal: return "decimal";
    }
    return "?";
}

std::optional<DepthFormat> parseDepthFormat(std::string_view name) {
    for (DepthFormat f : {DepthFormat::Unorm16, DepthFormat::Unorm24, DepthFormat::Float32,
                          DepthFormat::Float32Reversed, DepthFormat::Decimal})
        if (name == depthFormatName(f))
            return f;
    return std::nullopt;
}

const char* depthCompareName(DepthCompare compare) {
    switch (compare) {
    case DepthCompare::Never: return "never";
    case DepthCompare::Less: return "less";
    case DepthCompare::Equal: return "equal";
    case DepthCompare::LessEqual: return "lequal";
    case DepthCompare::Greater: return "greater";
    case DepthCompare::NotEqual: return "notequal";
    case DepthCompare::GreaterEqual: return "gequal";
    case DepthCompare::Always: return "always";
    }
    return "?";
}

std::optional<DepthCompare> parseDepthCompare(std::string_view name) {
    for (DepthCompare c : {DepthCompare::Never, DepthCompare::Less, DepthCompare::Equal,
                           DepthCompare::LessEqual, DepthCompare::Greater, DepthCompare::NotEqual,
                           DepthCompare::GreaterEqual, DepthCompare::Always})
        if (name == depthCompareName(c))
            return c;
    return std::nullopt;
}

uint32_t encodeDepth(DepthFormat format, double depth, int digits) {
    const double d = clampDepth(depth);
    switch (format) {
    case DepthFormat::Unorm16: return uint32_t(std::lround(d * kUnorm16Max));
    case DepthFormat::Unorm24: return uint32_t(std::lround(d * kUnorm24Max));
    case DepthFormat::Float32: return std::bit_cast<uint32_t>(float(d));
    // 1 − d is exact in double for d ∈ [0.5, 1] (Sterbenz), so only the float rounding remains.
    case DepthFormat::Float32Reversed: return std::bit_cast<uint32_t>(float(1.0 - d));
    case DepthFormat::Decimal: return uint32_t(std::lround(d * powerOfTen(digits)));
    }
    return 0;
}

double decodeDepth(DepthFormat format, uint32_t stored, int digits) {
    switch (format) {
    case DepthFormat::Unorm16: return double(stored) / kUnorm16Max;
    case DepthFormat::Unorm24: return double(stored) / kUnorm24Max;
    case DepthFormat::Float32: return double(std::bit_cast<float>(stored));
    case DepthFormat::Float32Reversed: return 1.0 - double(std::bit_cast<float>(stored));
    case DepthFormat::Decimal: return double(stored) / powerOfTen(digits);
    }
    return 1.0;
}

double depthStep(DepthFormat format, double depth, int digits) {
    const double d = clampDepth(depth);
    switch (format) {
    case DepthFormat::Unorm16: return 1.0 / kUnorm16Max;
    case DepthFormat::Unorm24: return 1.0 / kUnorm24Max;
    case DepthFormat::Float32: return floatSpacing(float(d));
    case DepthFormat::Float32Reversed: return floatSpacing(float(1.0 - d));
    case DepthFormat::Decimal: return 1.0 / powerOfTen(digits);
    }
    return 0.0;
}

double polygonOffset(DepthFormat format, double factor, double units, double slope, double zMin,
                     double zMax, int digits) {
    const double r =
        depthStep(format, format == DepthFormat::Float32Reversed ? zMin : zMax, digits);
    return factor * slope + units * r;
}

} // namespace rf
