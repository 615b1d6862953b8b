// PNG writing: every zlib level gives the same pixels back; higher levels give smaller files.
#include "core/io/Png.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace rf {
namespace {

namespace fs = std::filesystem;

/// A shaded disc on a gradient: what a render looks like to zlib.
Image testImage() {
    Image image;
    image.width = 320;
    image.height = 200;
    image.rgba.resize(size_t(image.width) * size_t(image.height) * 4);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            uint8_t* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
            const double dx = x - 160.0, dy = y - 100.0;
            const bool disc = dx * dx + dy * dy < 80.0 * 80.0;
            p[0] = uint8_t(disc ? 200 - y / 2 : x * 255 / 320);
            p[1] = uint8_t(disc ? 90 + x / 4 : 40);
            p[2] = uint8_t(disc ? 255 - (x + y) / 3 : y);
            p[3] = 255;
        }
    return image;
}

TEST(Png, EveryCompressionLevelGivesTheSamePixels) {
    const Image image = testImage();
    const fs::path dir = fs::temp_directory_path() / "rasterflow-png-test";
    fs::create_directories(dir);
    uintmax_t fastSize = 0, smallSize = 0;
    for (int level = 0; level <= 9; ++level) {
        const fs::path file = dir / ("level" + std::to_string(level) + ".png");
        writePng(file, image, level);
        const Image back = readPng(file);
        EXPECT_EQ(back.width, image.width);
        EXPECT_EQ(back.height, image.height);
        EXPECT_EQ(back.rgba, image.rgba) << "level " << level;
        if (level == kPngFastCompression)
            fastSize = fs::file_size(file);
        if (level == 9)
            smallSize = fs::file_size(file);
    }
    EXPECT_LT(smallSize, fastSize);
    EXPECT_LT(fastSize, fs::file_size(dir / "level0.png"));
    fs::remove_all(dir);
}

TEST(Png, ColourBytesAreRoundedToNearestOnEveryThreadCount) {
    // Values at, just below and just above every half step, where rounding can go wrong.
    Framebuffer fb(64 * 256, 3);
    for (size_t i = 0; i < fb.color.size(); ++i) {
        const float half = (float(i % 256) + 0.5f) / 255.0f;
        const int side = int(i / 256) % 3;
        const float v = side == 0   ? half
                        : side == 1 ? std::nextafter(half, 0.0f)
                                    : std::nextafter(half, 1.0f);
        fb.color[i] = Vec3f(v, float(i % 1000) / 999.0f, 1.0f - v);
    }
    const Image one = imageFromFramebuffer(fb, FramebufferPlane::Color, 1);
    for (size_t i = 0; i < fb.color.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = double(fb.color[i][c]);
            const long expected = x <= 0.0 ? 0 : x >= 1.0 ? 255 : std::lround(x * 255.0);
            ASSERT_EQ(one.rgba[4 * i + size_t(c)], uint8_t(expected)) << i << " " << c;
        }
    for (int threads : {2, 4})
        EXPECT_EQ(imageFromFramebuffer(fb, FramebufferPlane::Color, threads).rgba, one.rgba);
}

TEST(Png, ColourBytesOutsideTheUnitRangeAreClampedAsColorByteDoes) {
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> values{std::nanf(""),
                                    -inf,
                                    -1.0f,
                                    -0.0f,
                                    0.0f,
                                    std::numeric_limits<float>::denorm_min(),
                                    std::nextafter(0.5f / 255.0f, 0.0f),
                                    0.5f / 255.0f,
                                    std::nextafter(1.0f, 0.0f),
                                    1.0f,
                                    1.5f,
                                    inf};
    Framebuffer fb(int(values.size()), 1);
    for (size_t i = 0; i < values.size(); ++i)
        fb.color[i] = Vec3f(values[i], values[values.size() - 1 - i], 0.25f);
    const Image image = imageFromFramebuffer(fb, FramebufferPlane::Color, 1);
    for (size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(image.rgba[4 * i + size_t(c)], colorByte(double(fb.color[i][c])))
                << "pixel " << i << " channel " << c << " value " << fb.color[i][c];
    EXPECT_EQ(image.rgba[0], 0);       // NaN
    EXPECT_EQ(image.rgba[4 * 6], 0);   // just below half a step
    EXPECT_EQ(image.rgba[4 * 7], 1);   // half a step rounds up
    EXPECT_EQ(image.rgba[4 * 8], 255); // just below 1
    EXPECT_EQ(image.rgba[4 * 11], 255);
}

// An image of `width` × `height` whose alpha is 255 unless `translucent`.
Image patternImage(int width, int height, bool translucent) {
    Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(size_t(width) * size_t(height) * 4);
    for (size_t i = 0; i < image.rgba.size(); ++i)
        image.rgba[i] = uint8_t((i * 2654435761u) >> 24 & ((i / 4) % 97 < 60 ? 0x0f : 0xff));
    for (size_t p = 0; p < size_t(width) * size_t(height); ++p)
        image.rgba[4 * p + 3] = translucent ? uint8_t(p % 251) : 255;
    return image;
}

// PNG bytes 25: IHDR's colour type.
int colourType(const std::string& png) { return png.size() > 25 ? uint8_t(png[25]) : -1; }

TEST(Png, FastLevelsSplitIntoStripsGiveTheSameBytesOnEveryThreadCount) {
    // 1000 × 1200: 3001 bytes per RGB row, 349 rows per 1 MiB strip, so four strips.
    for (const bool translucent : {false, true}) {
        SCOPED_TRACE(translucent ? "RGBA" : "RGB");
        const Image image = patternImage(1000, 1200, translucent);
        for (int level = 0; level <= 3; ++level) {
            const std::string one = encodePng(image, level, 1);
            EXPECT_EQ(colourType(one), translucent ? 6 : 2) << "level " << level;
            for (int threads : {2, 4, 0})
                EXPECT_EQ(encodePng(image, level, threads), one)
                    << "level " << level << ", " << threads << " threads";
            const fs::path file =
                fs::temp_directory_path() / ("rasterflow-png-strips-" + std::to_string(level) +
                                             (translucent ? "a" : "") + ".png");
            writePng(file, image, level, 2);
            const Image back = readPng(file); // libpng reads what the strips made
            fs::remove(file);
            EXPECT_EQ(back.width, image.width);
            EXPECT_EQ(back.height, image.height);
            EXPECT_EQ(back.rgba, image.rgba) << "level " << level;
        }
    }
}

// `image` written with writePng's defaults and read back by libpng.
Image writtenAndRead(const Image& image) {
    // One file per test: ctest runs the tests that call this in parallel.
    const fs::path file =
        fs::temp_directory_path() /
        ("rasterflow-png-round-trip-" +
         std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".png");
    writePng(file, image);
    Image back = readPng(file);
    fs::remove(file);
    return back;
}

TEST(Png, RowsOfEveryWidthUpToThirteenRoundTrip) {
    // The RGB rows are filtered four pixels at a time with a tail of one to five pixels.
    for (int w = 1; w <= 13; ++w) {
        const Image image = patternImage(w, 7, false);
        EXPECT_EQ(colourType(encodePng(image, kPngFastCompression, 1)), 2) << w;
        EXPECT_EQ(writtenAndRead(image).rgba, image.rgba) << "width " << w;
    }
}

TEST(Png, OneTranslucentPixelAnywhereKeepsTheAlphaChannel) {
    // The alpha test goes 4096 pixels at a time: the pixels at and around a block's edge,
    // the first and the last.
    const int w = 100, h = 50;
    for (const size_t at :
         {size_t(0), size_t(4095), size_t(4096), size_t(4097), size_t(w * h - 1)}) {
        Image image = patternImage(w, h, false);
        image.rgba[4 * at + 3] = 254;
        EXPECT_EQ(colourType(encodePng(image, kPngFastCompression, 1)), 6) << "pixel " << at;
        EXPECT_EQ(writtenAndRead(image).rgba, image.rgba) << "pixel " << at;
    }
}

TEST(Png, AnImageOfOnePixelAndOneOfOneRowRoundTrip) {
    for (const auto& [w, h] : {std::pair{1, 1}, std::pair{5000, 1}, std::pair{1, 3000}}) {
        const Image image = patternImage(w, h, w == 1 && h == 1);
        EXPECT_EQ(writtenAndRead(image).rgba, image.rgba) << w << "x" << h;
    }
}

TEST(Png, SrgbColourBytesAreTheTransferFunctionRounded) {
    // Every float where the byte goes up (found here by bisection of the direct formula), a
    // hundred floats either side of it, every 997th float of [0, 1], and the special values:
    // the sRGB conversion gives colorByte(srgbFromLinear(c)) for each.
    const auto exact = [](float c) { return colorByte(srgbFromLinear(double(c))); };
    std::vector<float> values;
    for (int k = 1; k <= 255; ++k) {
        uint32_t below = 0, at = std::bit_cast<uint32_t>(1.0f);
        while (at - below > 1) {
            const uint32_t mid = below + (at - below) / 2;
            (exact(std::bit_cast<float>(mid)) < k ? below : at) = mid;
        }
        for (uint32_t b = at - 100; b <= at + 100; ++b)
            values.push_back(std::bit_cast<float>(b));
    }
    for (uint32_t b = 0; b <= std::bit_cast<uint32_t>(1.0f); b += 997)
        values.push_back(std::bit_cast<float>(b));
    const float inf = std::numeric_limits<float>::infinity();
    for (const float v : {std::nanf(""), -std::nanf(""), -inf, -1.0f, -0.0f, 0.0f,
                          std::numeric_limits<float>::denorm_min(), 0.0031308f,
                          std::nextafter(1.0f, 0.0f), 1.0f, 1.5f, inf})
        values.push_back(v);
    while (values.size() % 3 != 0)
        values.push_back(0.5f);
    Framebuffer fb(int(values.size() / 3), 1);
    for (size_t i = 0; i < fb.color.size(); ++i)
        fb.color[i] = Vec3f(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
    fb.overflow.assign(fb.color.size(), 0);
    for (size_t i = 0; i < fb.overflow.size(); i += 7)
        fb.overflow[i] = 1;
    for (const FramebufferPlane plane : {FramebufferPlane::Color, FramebufferPlane::Overflow}) {
        const Image image = imageFromFramebuffer(fb, plane, 2, ColorEncoding::Srgb);
        size_t wrong = 0;
        for (size_t i = 0; i < fb.color.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const bool over = plane == FramebufferPlane::Overflow && fb.overflow[i];
                const uint8_t expected = over ? (c == 1 ? 0 : 255) : exact(fb.color[i][c]);
                if (image.rgba[4 * i + size_t(c)] != expected && ++wrong <= 5)
                    ADD_FAILURE() << "value " << fb.color[i][c] << " (bits 0x" << std::hex
                                  << std::bit_cast<uint32_t>(fb.color[i][c]) << std::dec
                                  << "): " << int(image.rgba[4 * i + size_t(c)]) << ", expected "
                                  << int(expected);
            }
        EXPECT_EQ(wrong, 0u);
    }
}

TEST(Png, SrgbTransferFunctionAtKnownValues) {
    // IEC 61966-2-1: 12.92·c up to 0.0031308, 1.055·c^(1/2.4) − 0.055 above.
    EXPECT_EQ(srgbFromLinear(0.0), 0.0);
    EXPECT_EQ(srgbFromLinear(1.0), 1.0);
    EXPECT_EQ(srgbFromLinear(-0.5), 0.0);
    EXPECT_EQ(srgbFromLinear(2.0), 1.0);
    EXPECT_EQ(srgbFromLinear(std::nan("")), 0.0);
    EXPECT_DOUBLE_EQ(srgbFromLinear(0.001), 0.01292);
    EXPECT_NEAR(srgbFromLinear(0.5), 0.7353569830524495, 1e-15);
    EXPECT_NEAR(srgbFromLinear(0.18), 0.46135612950044164, 1e-15); // photographic mid grey
    EXPECT_NEAR(srgbFromLinear(0.214041140482232), 0.5, 1e-12);
    // The two pieces meet at the threshold (to the 1e-7 the standard's constants give).
    EXPECT_NEAR(srgbFromLinear(0.0031308), 1.055 * std::pow(0.0031308, 1 / 2.4) - 0.055, 1e-7);
    EXPECT_EQ(colorByte(srgbFromLinear(0.5)), 188);
    EXPECT_EQ(colorByte(0.5), 128);
}

TEST(Png, SrgbEncodingChangesColourNotDepthOrIds) {
    Framebuffer fb(3, 1);
    fb.color = {Vec3f(0.5f, 0.18f, 0.0f), Vec3f(1.0f, 0.001f, 0.25f), Vec3f(0.0f)};
    fb.depth = {0.2, 0.4, 1.0};
    fb.primId = {0, 1, -1};
    const Image linear = imageFromFramebuffer(fb, FramebufferPlane::Color);
    const Image srgb = imageFromFramebuffer(fb, FramebufferPlane::Color, 1, ColorEncoding::Srgb);
    EXPECT_EQ(std::vector<uint8_t>(linear.rgba.begin(), linear.rgba.begin() + 8),
              (std::vector<uint8_t>{128, 46, 0, 255, 255, 0, 64, 255}));
    // 0.18 → 0.46136 → 117.65 → 118; 0.25 → 0.53715 → 136.97 → 137.
    EXPECT_EQ(std::vector<uint8_t>(srgb.rgba.begin(), srgb.rgba.begin() + 8),
              (std::vector<uint8_t>{188, 118, 0, 255, 255, 3, 137, 255}));
    for (auto plane : {FramebufferPlane::Depth, FramebufferPlane::PrimitiveId})
        EXPECT_EQ(imageFromFramebuffer(fb, plane, 1, ColorEncoding::Srgb).rgba,
                  imageFromFramebuffer(fb, plane, 1).rgba);
}

TEST(Png, CompressionOutOfRangeIsAnError) {
    const fs::path file = fs::temp_directory_path() / "rasterflow-png-level.png";
    EXPECT_THROW(writePng(file, testImage(), 10), RunError);
    EXPECT_THROW(writePng(file, testImage(), -1), RunError);
}

} // namespace
} // namespace rf
