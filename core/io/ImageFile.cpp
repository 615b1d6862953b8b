// Texture images from files: PNG (libpng) and JPEG (libjpeg-turbo), told apart by their bytes.
#include "core/io/ImageFile.h"

#include "core/Error.h"
#include "core/io/Png.h"

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <jpeglib.h>
#include <jerror.h>

namespace rf {

namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

/// libjpeg's error manager, leaving through longjmp with the library's message kept.
struct JpegErrors {
    jpeg_error_mgr manager;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX] = {};
    bool truncated = false; ///< the data ended early (libjpeg warns and fills the rest grey)
};

[[noreturn]] void jpegErrorExit(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    (*info->err->format_message)(info, errors->message);
    std::longjmp(errors->jump, 1);
}

// Warnings (extraneous bytes, a corrupt but decodable stream) are not printed; the one that
// says the file ended early is kept, so a truncated file is refused, not drawn half grey.
void jpegWarning(j_common_ptr info, int level) {
    if (level < 0 && info->err->msg_code == JWRN_JPEG_EOF)
        reinterpret_cast<JpegErrors*>(info->err)->truncated = true;
}

/// Decodes into `image` (sized by the caller's pointer once the header is read); false with
/// errors.message on a libjpeg error. No C++ object with a destructor lives between setjmp
/// and the calls that may longjmp.
bool decodeJpeg(std::FILE* f, Image& image, JpegErrors& errors, std::string& refused) {
    jpeg_decompress_struct info;
    info.err = jpeg_std_error(&errors.manager);
    errors.manager.error_exit = jpegErrorExit;
    errors.manager.emit_message = jpegWarning;
    if (setjmp(errors.jump)) {
        jpeg_destroy_decompress(&info);
        return false;
    }
    jpeg_create_decompress(&info);
    jpeg_stdio_src(&info, f);
    jpeg_read_header(&info, TRUE);
    info.dct_method = JDCT_ISLOW; // the accurate integer IDCT: the same bytes with or without SIMD
    if (info.jpeg_color_space == JCS_CMYK || info.jpeg_color_space == JCS_YCCK) {
        jpeg_destroy_decompress(&info);
        refused = "CMYK JPEG is not read; save it as RGB";
        return false;
    }
    info.out_color_space = JCS_EXT_RGBA;
    jpeg_start_decompress(&info);
    image.width = int(info.output_width);
    image.height = int(info.output_height);
    image.rgba.resize(size_t(image.width) * size_t(image.height) * 4);
    while (info.output_scanline < info.output_height) {
        JSAMPROW row = image.rgba.data() + size_t(info.output_scanline) * size_t(image.width) * 4;
        jpeg_read_scanlines(&info, &row, 1);
    }
    jpeg_finish_decompress(&info);
    jpeg_destroy_decompress(&info);
    return true;
}

} // namespace

Image readJpeg(const std::filesystem::path& file) {
    FilePtr f(std::fopen(file.c_str(), "rb"));
    if (!f)
        throw InputError(file.string() + ": cannot open JPEG file");
    Image image;
    JpegErrors errors;
    std::string refused;
    if (!decodeJpeg(f.get(), image, errors, refused))
        throw InputError(
            file.string() + ": " +
            (refused.empty() ? "broken JPEG file (" + std::string(errors.message) + ")" : refused));
    if (errors.truncated)
        throw InputError(file.string() + ": broken JPEG file (it ends before its last row)");
    if (image.width <= 0 || image.height <= 0)
        throw InputError(file.string() + ": JPEG file has no pixels");
    return image;
}

Image readImage(const std::filesystem::path& file) {
    unsigned char head[8] = {};
    size_t got = 0;
    {
        FilePtr f(std::fopen(file.c_str(), "rb"));
        if (!f) {
            std::error_code ec;
            throw InputError(file.string() + (std::filesystem::exists(file, ec)
                                                  ? ": cannot open the image file"
                                                  : ": image file not found"));
        }
        got = std::fread(head, 1, sizeof head, f.get());
    }
    static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (got == 8 && std::equal(head, head + 8, kPng))
        return readPng(file);
    if (got >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF)
        return readJpeg(file);
    throw InputError(file.string() + ": not a PNG or JPEG file (the image formats read)");
}

} // namespace rf
