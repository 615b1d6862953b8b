#include "core/io/Png.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/io/TextFile.h"

#include <libdeflate.h>
#include <png.h>
#include <zlib.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RF_PNG_SSSE3 1 // byte shuffles, chosen at run time when the CPU has SSSE3
#define RF_TARGET_SSSE3 __attribute__((target("ssse3")))
#else
#define RF_PNG_SSSE3 0
#endif

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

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

namespace {

void appendBigEndian(std::string& out, uint32_t v) {
    const char bytes[4] = {char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    out.append(bytes, 4);
}

// A PNG chunk: length, type, data, CRC-32 of type and data.
void appendChunk(std::string& out, const char type[4], const void* data, size_t size) {
    appendBigEndian(out, uint32_t(size));
    const size_t typeAt = out.size();
    out.append(type, 4);
    out.append(static_cast<const char*>(data), size);
    appendBigEndian(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(out.data() + typeAt),
                                        uInt(size + 4))));
}

// The first `C` channels of each RGBA pixel of `row` minus those of `above` (none: zeros).
template <size_t C>
void upFilteredRow(const uint8_t* row, const uint8_t* above, size_t width, uint8_t* out) {
    if (!above) {
        for (size_t x = 0; x < width; ++x)
            for (size_t c = 0; c < C; ++c)
                out[C * x + c] = row[4 * x + c];
        return;
    }
    for (size_t x = 0; x < width; ++x)
        for (size_t c = 0; c < C; ++c)
            out[C * x + c] = uint8_t(row[4 * x + c] - above[4 * x + c]);
}

#if RF_PNG_SSSE3
bool ssse3Available() {
    static const bool available = __builtin_cpu_supports("ssse3");
    return available;
}

// upFilteredRow<3> four pixels at a time: 16 bytes of RGBA (minus those above), their 12 RGB
// bytes picked by one shuffle. Each store writes four bytes past the group's twelve, which
// the next group (or the scalar tail) overwrites: the loop stops while they are still inside
// the row.
RF_TARGET_SSSE3 void upFilteredRgb(const uint8_t* row, const uint8_t* above, size_t width,
                                   uint8_t* out) {
    const __m128i pick = _mm_setr_epi8(0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14, -1, -1, -1, -1);
    size_t x = 0;
    for (; x + 6 <= width; x += 4) {
        __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 4 * x));
        if (above)
            v = _mm_sub_epi8(v, _mm_loadu_si128(reinterpret_cast<const __m128i*>(above + 4 * x)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + 3 * x), _mm_shuffle_epi8(v, pick));
    }
    for (; x < width; ++x)
        for (size_t c = 0; c < 3; ++c)
            out[3 * x + c] = uint8_t(row[4 * x + c] - (above ? above[4 * x + c] : 0));
}
#endif

// Whether every alpha byte of `rgba` (n pixels) is 255: the bytes ANDed a block at a time
// (a test per pixel, through a flag in memory, was a twentieth of the encoding).
bool allOpaque(const uint8_t* rgba, size_t n) {
    constexpr size_t kBlock = 4096;
    for (size_t b = 0; b < n; b += kBlock) {
        const size_t e = std::min(n, b + kBlock);
        uint8_t all = 255;
        for (size_t i = b; i < e; ++i)
            all &= rgba[4 * i + 3];
        if (all != 255)
            return false;
    }
    return true;
}

// Up to level 3. Every row is Up-filtered (each byte minus the one above it; the first row as
// it is), as RGB when every pixel is opaque (a quarter less to compress). The filtered rows go
// in strips of about 1 MiB, each deflated on its own (raw deflate, ended by a sync flush but
// the last) so that strips compress in parallel, and joined into one zlib stream whose
// Adler-32 is combined from the strips'. The strips are fixed by the image's size, so the
// bytes do not depend on `threads`.
std::string encodeUpFiltered(const Image& image, int compression, int threads) {
    const size_t width = size_t(image.width), rows = size_t(image.height);
    const uint8_t* px = image.rgba.data();
    const bool opaque = allOpaque(px, width * rows);
    const size_t channels = opaque ? 3 : 4;
    const size_t rowBytes = width * channels + 1; // the filter byte first
    const size_t rowsPerStrip = std::max<size_t>(1, (size_t(1) << 20) / rowBytes);
    const size_t strips = (rows + rowsPerStrip - 1) / rowsPerStrip;

    struct Strip {
        std::string deflated;
        uLong adler = 1;
        size_t inputBytes = 0;
        std::string error;
    };
    std::vector<Strip> out(strips);
    parallelFor(
        strips, threads,
        [&](size_t first, size_t last) {
            std::string filtered;
            for (size_t k = first; k < last; ++k) {
                const size_t y0 = k * rowsPerStrip, y1 = std::min(rows, y0 + rowsPerStrip);
                filtered.resize((y1 - y0) * rowBytes);
                for (size_t y = y0; y < y1; ++y) {
                    uint8_t* o = reinterpret_cast<uint8_t*>(filtered.data()) + (y - y0) * rowBytes;
                    *o = 2; // Up
                    const uint8_t* row = px + y * width * 4;
                    const uint8_t* above = y == 0 ? nullptr : row - width * 4;
                    if (opaque) {
#if RF_PNG_SSSE3
                        if (ssse3Available())
                            upFilteredRgb(row, above, width, o + 1);
                        else
#endif
                            upFilteredRow<3>(row, above, width, o + 1);
                    } else
                        upFilteredRow<4>(row, above, width, o + 1);
                }
                Strip& strip = out[k];
                strip.inputBytes = filtered.size();
                // (libdeflate's Adler-32, in vector registers: zlib's took a tenth of the
                // encoding.)
                strip.adler = libdeflate_adler32(1, filtered.data(), filtered.size());
                z_stream z{};
                if (deflateInit2(&z, compression, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
                    strip.error = "out of memory encoding a PNG";
                    continue;
                }
                // Room for the worst case, left unwritten: pages never touched cost nothing.
                const size_t room = deflateBound(&z, uLong(filtered.size())) + 16;
                const std::unique_ptr<Bytef[]> deflated(new Bytef[room]);
                z.next_in = reinterpret_cast<Bytef*>(filtered.data());
                z.avail_in = uInt(filtered.size());
                z.next_out = deflated.get();
                z.avail_out = uInt(room);
                const int done = deflate(&z, k + 1 == strips ? Z_FINISH : Z_SYNC_FLUSH);
                if (done != (k + 1 == strips ? Z_STREAM_END : Z_OK) || z.avail_in != 0)
                    strip.error = "cannot encode PNG: deflate failed";
                strip.deflated.assign(reinterpret_cast<const char*>(deflated.get()),
                                      size_t(z.total_out));
                deflateEnd(&z);
            }
        },
        1);

    std::string zlib("\x78\x01", 2); // deflate, 32 KiB window (FLEVEL, a hint, 0)
    size_t total = 6;
    for (const Strip& strip : out)
        total += strip.deflated.size();
    zlib.reserve(total);
    uLong adler = 1;
    for (const Strip& strip : out) {
        if (!strip.error.empty())
            throw RunError(strip.error);
        zlib += strip.deflated;
        adler = adler32_combine(adler, strip.adler, z_off_t(strip.inputBytes));
    }
    appendBigEndian(zlib, uint32_t(adler));
    out.clear();

    std::string png("\x89PNG\r\n\x1a\n", 8);
    png.reserve(zlib.size() + zlib.size() / (1 << 20) * 12 + 64);
    std::string header;
    appendBigEndian(header, uint32_t(image.width));
    appendBigEndian(header, uint32_t(image.height));
    // 8 bits per channel, RGB (2) or RGBA (6), deflate, adaptive filters, no interlace.
    header +=
        std::string(1, '\x08') + std::string(1, opaque ? '\x02' : '\x06') + std::string(3, '\0');
    appendChunk(png, "IHDR", header.data(), header.size());
    constexpr size_t kIdatBytes = size_t(1) << 20;
    for (size_t at = 0; at < zlib.size(); at += kIdatBytes)
        appendChunk(png, "IDAT", zlib.data() + at, std::min(kIdatBytes, zlib.size() - at));
    appendChunk(png, "IEND", nullptr, 0);
    return png;
}

} // namespace

std::string encodePng(const Image& image, int compression, int threads) {
    if (compression < 0 || compression > 9)
        throw RunError("PNG compression must be in 0..9, got " + std::to_string(compression));
    if (image.width <= 0 || image.height <= 0 ||
        size_t(image.width) * 4 + 1 > size_t(0x7fffffff) || // a row is one deflate input
        image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
        throw RunError("cannot encode a PNG of " + std::to_string(image.width) + "x" +
                       std::to_string(image.height) + " pixels");
    if (compression <= 3)
        return encodeUpFiltered(image, compression, threads);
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
    // libpng tries every filter on every row and keeps the one that looks smallest.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_ALL_FILTERS);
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

void writePng(const std::filesystem::path& file, const Image& image, int compression, int threads) {
    std::string bytes;
    try {
        bytes = encodePng(image, compression, threads);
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

namespace {

// colorByte(srgbFromLinear(c)) for a float c, from a table. The function is non-decreasing
// in c (glibc's pow is within a unit in the last place, while one float step of c moves
// c^(1/2.4) by millions of them), so over c ∈ (0, 1) it is a staircase of 255 steps. The
// table holds, per run of the floats that share their top 16 bits (a "bucket", 2^16 of
// them), the value at the bucket's first float and the first float of the bucket where it
// goes one up (2, none, when it does not): the steepest the curve gets, 255·12.92 per unit,
// climbs less than one step within a bucket. A bucket where it climbs more (none, by that
// bound) is computed per value.
class SrgbBytes {
public:
    SrgbBytes() {
        for (uint32_t b = 0; b < kBuckets; ++b) {
            const uint32_t first = b << 16, last = first | 0xffff;
            const uint8_t lo = exact(first), hi = exact(last);
            base_[b] = lo;
            up_[b] = 2.0f;
            if (hi == lo)
                continue;
            if (hi != lo + 1) {
                up_[b] = -1.0f; // per value
                continue;
            }
            uint32_t below = first, at = last; // exact(below) = lo, exact(at) = lo + 1
            while (at - below > 1) {
                const uint32_t mid = below + (at - below) / 2;
                (exact(mid) == lo ? below : at) = mid;
            }
            up_[b] = std::bit_cast<float>(at);
        }
    }
    uint8_t operator()(float c) const {
        if (!(c > 0.0f))
            return 0;
        if (c >= 1.0f)
            return 255;
        const uint32_t b = std::bit_cast<uint32_t>(c) >> 16; // < kBuckets
        const float up = up_[b];
        if (up < 0.0f) [[unlikely]]
            return colorByte(srgbFromLinear(double(c)));
        return uint8_t(base_[b] + (c >= up ? 1 : 0));
    }

private:
    static constexpr uint32_t kBuckets = 0x3f80; // the floats below 1.0f
    static uint8_t exact(uint32_t bits) {
        return colorByte(srgbFromLinear(double(std::bit_cast<float>(bits))));
    }
    uint8_t base_[kBuckets];
    float up_[kBuckets];
};

const SrgbBytes& srgbBytes() {
    static const SrgbBytes table;
    return table;
}

} // namespace

#if defined(__SSE2__)
// colorByte of the four floats at c, as int32 lanes: 255·c is exact in double; maxpd gives its
// second operand, 0, for NaN; where x + 0.5 is not exact it is far from an integer, so
// truncating it rounds half up as colorByte does.
inline __m128i colorBytes4(const float* c) {
    const __m128 f = _mm_loadu_ps(c);
    const __m128d scale = _mm_set1_pd(255.0), zero = _mm_setzero_pd(), half = _mm_set1_pd(0.5);
    const __m128d lo = _mm_min_pd(_mm_max_pd(_mm_mul_pd(_mm_cvtps_pd(f), scale), zero), scale);
    const __m128d hi =
        _mm_min_pd(_mm_max_pd(_mm_mul_pd(_mm_cvtps_pd(_mm_movehl_ps(f, f)), scale), zero), scale);
    return _mm_unpacklo_epi64(_mm_cvttpd_epi32(_mm_add_pd(lo, half)),
                              _mm_cvttpd_epi32(_mm_add_pd(hi, half)));
}
#if RF_PNG_SSSE3
// Pixels [begin, end) of the linear colour plane as RGBA, four at a time (the caller does
// the rest): the twelve channel bytes of colorBytes4, spread to four pixels by one shuffle,
// with alpha 255. Returns where it stopped.
RF_TARGET_SSSE3 size_t linearColorBytes(const float* color, size_t begin, size_t end,
                                        uint8_t* rgba) {
    const __m128i spread = _mm_setr_epi8(0, 1, 2, -1, 3, 4, 5, -1, 6, 7, 8, -1, 9, 10, 11, -1);
    const __m128i alpha = _mm_set1_epi32(int(0xff000000u));
    size_t i = begin;
    for (; i + 4 <= end; i += 4) {
        const __m128i rg =
            _mm_packs_epi32(colorBytes4(color + 3 * i), colorBytes4(color + 3 * i + 4));
        const __m128i b = _mm_packs_epi32(colorBytes4(color + 3 * i + 8), _mm_setzero_si128());
        const __m128i bytes = _mm_shuffle_epi8(_mm_packus_epi16(rg, b), spread);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(rgba + 4 * i), _mm_or_si128(bytes, alpha));
    }
    return i;
}
#endif
#endif

Image imageFromFramebuffer(const Framebuffer& fb, FramebufferPlane plane, int threads,
                           ColorEncoding encoding) {
    const size_t pixels = size_t(std::max(0, fb.width)) * size_t(std::max(0, fb.height));
    if (fb.color.size() != pixels ||
        (plane == FramebufferPlane::Depth && fb.depth.size() != pixels) ||
        ((plane == FramebufferPlane::Depth || plane == FramebufferPlane::PrimitiveId) &&
         fb.primId.size() != pixels))
        throw InputError("the framebuffer has no " +
                         std::string(plane == FramebufferPlane::Depth ? "depth and id planes"
                                     : plane == FramebufferPlane::PrimitiveId ? "id plane"
                                                                              : "colour plane") +
                         " to write (its visibility leaves out the planes nothing reads)");
    Image image;
    image.width = fb.width;
    image.height = fb.height;
    image.rgba.assign(pixels * 4, 255);
    double nearest = 1.0, farthest = 0.0;
    if (plane == FramebufferPlane::Depth)
        for (size_t i = 0; i < fb.depth.size(); ++i)
            if (fb.primId[i] >= 0) {
                nearest = std::min(nearest, fb.depth[i]);
                farthest = std::max(farthest, fb.depth[i]);
            }
    uint8_t* rgba = image.rgba.data();
    if (plane == FramebufferPlane::Color && encoding == ColorEncoding::Linear) {
        // The common case, without the per-pixel choices of the loop below.
        static_assert(sizeof(Vec3f) == 3 * sizeof(float));
        const float* color = reinterpret_cast<const float*>(fb.color.data());
        parallelFor(fb.color.size(), threads, [&](size_t begin, size_t end) {
            size_t i = begin;
#if RF_PNG_SSSE3 && defined(__SSE2__)
            if (ssse3Available())
                i = linearColorBytes(color, begin, end, rgba);
#endif
#if defined(__SSE2__)
            for (; i + 4 <= end; i += 4) { // four pixels: twelve channels
                alignas(16) uint8_t bytes[16];
                const __m128i rg =
                    _mm_packs_epi32(colorBytes4(color + 3 * i), colorBytes4(color + 3 * i + 4));
                const __m128i b =
                    _mm_packs_epi32(colorBytes4(color + 3 * i + 8), _mm_setzero_si128());
                _mm_store_si128(reinterpret_cast<__m128i*>(bytes), _mm_packus_epi16(rg, b));
                for (size_t k = 0; k < 4; ++k) {
                    const uint32_t pixel = uint32_t(bytes[3 * k]) |
                                           uint32_t(bytes[3 * k + 1]) << 8 |
                                           uint32_t(bytes[3 * k + 2]) << 16 | 0xff000000u;
                    std::memcpy(rgba + 4 * (i + k), &pixel, 4); // the bytes R, G, B, A in order
                }
            }
#endif
            for (; i < end; ++i) {
                rgba[4 * i] = colorByte(double(color[3 * i]));
                rgba[4 * i + 1] = colorByte(double(color[3 * i + 1]));
                rgba[4 * i + 2] = colorByte(double(color[3 * i + 2]));
            }
        });
        return image;
    }
    if (encoding == ColorEncoding::Srgb &&
        (plane == FramebufferPlane::Color || plane == FramebufferPlane::Overflow)) {
        // colorByte(srgbFromLinear(c)) per channel from the table; magenta (255, 0, 255,
        // which the transfer function keeps) where the overflow plane marks a pixel.
        const SrgbBytes& srgb = srgbBytes();
        const bool marks = plane == FramebufferPlane::Overflow && !fb.overflow.empty();
        parallelFor(fb.color.size(), threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                const Vec3f c = fb.color[i];
                const bool over = marks && fb.overflow[i];
                rgba[i * 4 + 0] = over ? 255 : srgb(c.x);
                rgba[i * 4 + 1] = over ? 0 : srgb(c.y);
                rgba[i * 4 + 2] = over ? 255 : srgb(c.z);
            }
        });
        return image;
    }
    parallelFor(fb.color.size(), threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            Vec3 c(fb.color[i]);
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
