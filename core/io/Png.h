// PNG files and the conversion of framebuffer planes to viewable images.
#pragma once

#include "core/Values.h"

#include <cmath>
#include <filesystem>
#include <string>

namespace rf {

/// zlib level of writePng by default: fast, files about a third larger than at level 9.
constexpr int kPngFastCompression = 1;

/// Writes an RGBA8 PNG (RGB when every pixel is opaque). `compression` is zlib's level,
/// 0 (stored) .. 9 (smallest, slowest). Up to 3 every row gets the cheap Up filter, and the
/// rows are deflated in strips of about 1 MiB on `threads` workers (0 = every core; the same
/// bytes for any count); above it libpng picks a filter per row, on one thread.
/// The pixels are the same at every level. Failure (folder missing, disk full, a level out
/// of range) throws RunError naming the file and the system's reason; the file is written
/// through CheckedFile after the whole PNG is encoded in memory.
void writePng(const std::filesystem::path& file, const Image& image,
              int compression = kPngFastCompression, int threads = 1);
/// The bytes of the PNG writePng writes (for files written otherwise, e.g. a data URI).
std::string encodePng(const Image& image, int compression = kPngFastCompression, int threads = 1);
/// Reads a PNG as RGBA8; a missing or broken file throws InputError naming it.
Image readPng(const std::filesystem::path& file);

enum class FramebufferPlane { Color, Depth, PrimitiveId, Overflow };
template <> struct ChoiceNames<FramebufferPlane> {
    static constexpr std::array<std::pair<FramebufferPlane, std::string_view>, 4> values{
        {{FramebufferPlane::Color, "color"},
         {FramebufferPlane::Depth, "depth"},
         {FramebufferPlane::PrimitiveId, "id"},
         {FramebufferPlane::Overflow, "overflow"}}};
};

/// How colour is written into 8 bits: as it is (linear, as GL writes a framebuffer without
/// GL_FRAMEBUFFER_SRGB) or through the sRGB transfer function, for display.
enum class ColorEncoding { Linear, Srgb };

/// Colour: round(255·c) per channel, c linear or sRGB-encoded (srgbFromLinear) by `encoding`.
/// Depth: grey, near = white, far and empty = black, stretched over the depth range present.
/// Primitive id: a distinct colour per id, black where nothing was drawn. Overflow: the colour
/// (encoded as the colour plane), with overflowed pixels magenta. Pixels are converted on
/// `threads` workers (0 = every core), the same bytes for any count.
Image imageFromFramebuffer(const Framebuffer& fb, FramebufferPlane plane, int threads = 1,
                           ColorEncoding encoding = ColorEncoding::Linear);

/// The sRGB transfer function (IEC 61966-2-1) of a linear value c, clamped to [0, 1] first:
/// 12.92·c for c ≤ 0.0031308, else 1.055·c^(1/2.4) − 0.055 (0.5 → 0.7353569830524495).
inline double srgbFromLinear(double c) {
    if (!(c > 0.0))
        return 0.0;
    if (c >= 1.0)
        return 1.0;
    return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

/// The 8-bit value a colour channel is written as: round(255·c), clamped to [0, 255].
inline uint8_t colorByte(double c) {
    if (!(c > 0.0))
        return 0;
    if (c >= 1.0)
        return 255;
    // lround(x) for 0 < x < 255, inline: x − trunc(x) is exact, and halves round up.
    const double x = c * 255.0;
    const int whole = int(x);
    return uint8_t(whole + (x - double(whole) >= 0.5 ? 1 : 0));
}

/// A stable, well-spread colour for an integer id.
Vec3f idColor(int32_t id);

} // namespace rf
