#include "core/io/Png.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/io/TextFile.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace rf {

namespace {
struct FileCloser {
    void operator()(FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<FILE, FileCloser>;
} // namespace

namespace {

struct PngBuffer {
    std::string bytes;
};

void appendToBuffer(png_structp png, png_bytep data, png_size_t size) {
    auto* buffer = static_cast<PngBuffer*>(png_get_io_ptr(png));
    try {
        buffer->bytes.append(reinterpret_cast<const char*>(data), size);
    } catch (const std::bad_alloc&) {
        png_error(png, "out of memory");
    }
}

void flushNothing(png_structp) {}

} // namespace

std::string encodePng(const Image& image, int compression) {
    if (compression < 0 || compression > 9)
        throw RunError("PNG compression must be in 0..9, got " + std::to_string(compression));
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw RunError("out of memory encoding a PNG");
    }
    PngBuffer buffer;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw RunError("cannot encode PNG (out of memory?)");
    }
    png_set_write_fn(png, &buffer, appendToBuffer, flushNothing);
    png_set_compression_level(png, compression);
    // Up (subtract the row above) is one pass and suits rendered images; trying every filter
    // on every row costs more than the fast zlib levels themselves.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, compression <= 3 ? PNG_FILTER_UP : PNG_ALL_FILTERS);
    png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
                 PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y)
        png_write_row(png, image.rgba.data() + size_t(y) * size_t(image.width) * 4);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return std::move(buffer.bytes);
}

void writePng(const std::filesystem::path& file, const Image& image, int compression) {
    std::string bytes;
    try {
        bytes = encodePng(image, compression);
    } catch (const RunError& e) {
        throw RunError(file.string() + ": " + e.what());
    }
    writeFileChecked(file, bytes);
}

Image readPng(const std::filesystem::path& file) {
    FilePtr f(std::fopen(file.c_str(), "rb"));
    if (!f)
        throw InputError(file.string() + ": cannot open PNG file");
    unsigned char signature[8] = {};
    if (std::fread(signature, 1, 8, f.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0)
        throw InputError(file.string() + ": not a PNG file");
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw RunError(file.string() + ": out of memory reading PNG");
    }
    Image image;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw InputError(file.string() + ": broken PNG file");
    }
    png_init_io(png, f.get());
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    png_set_expand(png);
    png_set_strip_16(png);
    png_set_gray_to_rgb(png);
    png_set_add_alpha(png, 0xFF, PNG_FILLER_AFTER);
    png_read_update_info(png, info);
    image.width = int(png_get_image_width(png, info));
    image.height = int(png_get_image_height(png, info));
    image.rgba.resize(size_t(image.width) * size_t(image.height) * 4);
    std::vector<png_bytep> rows(size_t(image.height));
    for (int y = 0; y < image.height; ++y)
        rows[size_t(y)] = image.rgba.data() + size_t(y) * size_t(image.width) * 4;
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return image;
}

Vec3f idColor(int32_t id) {
    // Golden-ratio hue walk: neighbouring ids get clearly different hues.
    double h = std::fmod(double(id) * 0.6180339887498949, 1.0) * 6.0;
    double s = 0.65 + 0.35 * double((id / 7) % 2), v = 0.95 - 0.3 * double((id / 3) % 2);
    int sector = int(h);
    double fraction = h - sector;
    double p = v * (1 - s), q = v * (1 - s * fraction), t = v * (1 - s * (1 - fraction));
    switch (sector % 6) {
    case 0: return Vec3f(float(v), float(t), float(p));
    case 1: return Vec3f(float(q), float(v), float(p));
    case 2: return Vec3f(float(p), float(v), float(t));
    case 3: return Vec3f(float(p), float(q), float(v));
    case 4: return Vec3f(float(t), float(p), float(v));
    default: return Vec3f(float(v), float(p), float(q));
    }
}

Image imageFromFramebuffer(const Framebuffer& fb, FramebufferPlane plane, int threads,
                           ColorEncoding encoding) {
    Image image;
    image.width = fb.width;
    image.height = fb.height;
    image.rgba.assign(size_t(fb.width) * size_t(fb.height) * 4, 255);
    double nearest = 1.0, farthest = 0.0;
    if (plane == FramebufferPlane::Depth)
        for (size_t i = 0; i < fb.depth.size(); ++i)
            if (fb.primId[i] >= 0) {
                nearest = std::min(nearest, fb.depth[i]);
                farthest = std::max(farthest, fb.depth[i]);
            }
    uint8_t* rgba = image.rgba.data();
    parallelFor(fb.color.size(), threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            Vec3 c(fb.color[i]);
            if (encoding == ColorEncoding::Srgb &&
                (plane == FramebufferPlane::Color || plane == FramebufferPlane::Overflow))
                c = Vec3(srgbFromLinear(c.x), srgbFromLinear(c.y), srgbFromLinear(c.z));
            switch (plane) {
            case FramebufferPlane::Color: break;
            case FramebufferPlane::Depth: {
                double span = farthest - nearest;
                double g = fb.primId[i] < 0 ? 0.0
                           : span > 0       ? 1.0 - 0.85 * (fb.depth[i] - nearest) / span
                                            : 1.0;
                c = Vec3(g);
                break;
            }
            case FramebufferPlane::PrimitiveId:
                c = fb.primId[i] < 0 ? Vec3(0.0) : Vec3(idColor(fb.primId[i]));
                break;
            case FramebufferPlane::Overflow:
                if (!fb.overflow.empty() && fb.overflow[i])
                    c = Vec3(1.0, 0.0, 1.0);
                break;
            }
            rgba[i * 4 + 0] = colorByte(c.x);
            rgba[i * 4 + 1] = colorByte(c.y);
            rgba[i * 4 + 2] = colorByte(c.z);
        }
    });
    return image;
}

} // namespace rf
