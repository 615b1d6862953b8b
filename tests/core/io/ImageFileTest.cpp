// Texture images: JPEG decoded by libjpeg-turbo, PNG and JPEG told apart by their bytes, and
// every broken file refused with its name.
#include "core/Error.h"
#include "core/io/ImageFile.h"
#include "core/io/Png.h"
#include "tests/TempDirTest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <jpeglib.h>

namespace rf::test {
namespace {

using ::testing::HasSubstr;

class ImageFile : public TempDirTest {
protected:
    /// An RGB JPEG of `rgb` (width × height × 3 bytes) at quality 100 without chroma
    /// subsampling (4:4:4), written with libjpeg.
    std::string writeJpeg(const std::string& name, int width, int height,
                          const std::vector<uint8_t>& rgb) {
        const std::string path = tmp(name);
        std::FILE* f = std::fopen(path.c_str(), "wb");
        EXPECT_NE(f, nullptr);
        jpeg_compress_struct info;
        jpeg_error_mgr errors;
        info.err = jpeg_std_error(&errors);
        jpeg_create_compress(&info);
        jpeg_stdio_dest(&info, f);
        info.image_width = JDIMENSION(width);
        info.image_height = JDIMENSION(height);
        info.input_components = 3;
        info.in_color_space = JCS_RGB;
        jpeg_set_defaults(&info);
        jpeg_set_quality(&info, 100, TRUE);
        for (int c = 0; c < 3; ++c)
            info.comp_info[c].h_samp_factor = info.comp_info[c].v_samp_factor = 1;
        jpeg_start_compress(&info, TRUE);
        for (int y = 0; y < height; ++y) {
            JSAMPROW row = const_cast<uint8_t*>(&rgb[size_t(y) * size_t(width) * 3]);
            jpeg_write_scanlines(&info, &row, 1);
        }
        jpeg_finish_compress(&info);
        jpeg_destroy_compress(&info);
        std::fclose(f);
        return path;
    }
};

// Four flat 8×8 blocks (one JPEG block each: a flat block is its DC term alone) of red, green,
// blue and grey: decoded within 2 of each byte (the colour transform's rounding), alpha 255.
TEST_F(ImageFile, JpegIsDecodedToTheColoursItWasWrittenWith) {
    const int w = 16, h = 16;
    const uint8_t colours[4][3] = {{250, 10, 10}, {10, 250, 10}, {10, 10, 250}, {128, 128, 128}};
    std::vector<uint8_t> rgb(size_t(w) * h * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                rgb[(size_t(y) * w + x) * 3 + c] = colours[(y / 8) * 2 + x / 8][c];
    const std::string file = writeJpeg("four.jpg", w, h, rgb);
    for (const Image& image : {readJpeg(file), readImage(file)}) {
        ASSERT_EQ(image.width, w);
        ASSERT_EQ(image.height, h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 4; ++c) {
                    const int got = image.rgba[(size_t(y) * w + x) * 4 + c];
                    const int want = c == 3 ? 255 : rgb[(size_t(y) * w + x) * 3 + c];
                    ASSERT_LE(std::abs(got - want), 2) << x << "," << y << " channel " << c;
                }
    }
}

TEST_F(ImageFile, PngIsToldApartByItsBytesNotItsName) {
    Image image;
    image.width = 2;
    image.height = 1;
    image.rgba = {1, 2, 3, 255, 4, 5, 6, 255};
    writePng(tmp("really-a-png.jpg"), image);
    const Image back = readImage(tmp("really-a-png.jpg"));
    EXPECT_EQ(back.rgba, image.rgba);
}

TEST_F(ImageFile, BrokenFilesAreRefusedWithTheirName) {
    std::vector<uint8_t> rgb(64 * 64 * 3);
    for (size_t i = 0; i < rgb.size(); ++i)
        rgb[i] = uint8_t(i * 37 % 251); // detail, so that the scan data is long
    const std::string good = writeJpeg("good.jpg", 64, 64, rgb);
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const struct {
        std::string name, bytes, message;
    } cases[] = {
        {"header.jpg", bytes.substr(0, 40), "header.jpg: broken JPEG file"},
        {"truncated.jpg", bytes.substr(0, bytes.size() - 40), "truncated.jpg: broken JPEG file"},
        {"text.jpg", "not an image at all\n", "text.jpg: not a PNG or JPEG file"},
        {"empty.png", "", "empty.png: not a PNG or JPEG file"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        writeFile(c.name, c.bytes);
        try {
            readImage(tmp(c.name));
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_THAT(e.what(), HasSubstr(c.message));
        }
    }
    EXPECT_THROW(readImage(tmp("absent.jpg")), InputError);
}

} // namespace
} // namespace rf::test
