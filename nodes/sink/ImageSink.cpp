// framebuffer or image → PNG file: colour, depth, primitive id or overflow plane.
#include "nodes/sink/ImageSink.h"

#include "core/io/Png.h"

#include "core/io/TextFile.h"

namespace rf::nodes {

namespace {

std::string checkFileName(const Json& v) {
    if (!v.is_string() || v.get<std::string>().empty())
        return "expected a file name ending in .png";
    std::filesystem::path p(v.get<std::string>());
    if (p.is_absolute() || p.extension() != ".png" ||
        p.lexically_normal().string().rfind("..", 0) == 0)
        return "expected a relative file name ending in .png, inside the output folder";
    return "";
}

void checkRawPlanes(const Framebuffer& fb) {
    const size_t pixels = size_t(fb.width) * size_t(fb.height);
    if (fb.depth.size() != pixels || fb.primId.size() != pixels)
        throw InputError("the framebuffer on \"image\" has no depth and id planes for the raw "
                         "file (its visibility leaves out the planes nothing reads)");
}

void writeRaw(const std::filesystem::path& file, const Framebuffer& fb) {
    // Little-endian planes after a one-line text header, for scripts that want exact values.
    checkRawPlanes(fb);
    CheckedFile out(file);
    out.write("RFBUF1 " + std::to_string(fb.width) + " " + std::to_string(fb.height) +
              " depth:f64 primid:i32\n");
    out.write(fb.depth.data(), fb.depth.size() * sizeof(double));
    out.write(fb.primId.data(), fb.primId.size() * sizeof(int32_t));
    out.close();
}

} // namespace

void registerImageSink(Registry& registry) {
    NodeDecl d;
    d.type = "sink.image";
    d.brief = "framebuffer or image → PNG in the output folder (colour, depth, id or overflow)";
    d.sink = true;
    d.inputs = {inPort("image", "any", "a framebuffer or an image")};
    d.params = {
        ParamDecl::json("file", "image.png", "file name", "PNG file name inside the output folder",
                        checkFileName),
        ParamDecl::choiceOf("buffer", FramebufferPlane::Color,
                            "which plane of a framebuffer to write (depth and id in false colour)"),
        ParamDecl::boolean("raw", false,
                           "also write FILE.raw with the exact depth (f64) and id (i32) planes"),
        ParamDecl::boolean("srgb", false,
                           "write colour through the sRGB transfer function (for display; "
                           "linear 0.5 → 188) instead of linear, as GL writes (0.5 → 128)")
            .readWhen("buffer", {"color", "overflow"}),
        ParamDecl::integer("compression", kPngFastCompression,
                           "zlib level of the PNG: 1 fast, 9 smallest file, 0 uncompressed "
                           "(the pixels are the same)")
            .atLeast(0)
            .atMost(9),
    };
    d.execute = [](NodeContext& ctx) {
        auto value = ctx.inputValue("image");
        auto file = ctx.outputDir() / ctx.string("file");
        const int compression = int(ctx.integer("compression"));
        std::filesystem::create_directories(file.parent_path());
        if (auto fb = std::dynamic_pointer_cast<const Framebuffer>(value)) {
            if (ctx.boolean("raw"))
                checkRawPlanes(*fb); // before the picture is written
            const ColorEncoding encoding =
                ctx.boolean("srgb") ? ColorEncoding::Srgb : ColorEncoding::Linear;
            writePng(file,
                     imageFromFramebuffer(*fb, ctx.choice<FramebufferPlane>("buffer"),
                                          ctx.threads(), encoding),
                     compression, ctx.threads());
            if (ctx.boolean("raw"))
                writeRaw(file.string() + ".raw", *fb);
            ctx.count("pixels", double(fb->width) * fb->height);
        } else if (auto image = std::dynamic_pointer_cast<const Image>(value)) {
            if (ctx.boolean("srgb"))
                throw InputError("param \"srgb\" encodes a framebuffer's linear colour; the "
                                 "image on \"image\" is already 8-bit");
            writePng(file, *image, compression, ctx.threads());
            ctx.count("pixels", double(image->width) * image->height);
        } else {
            throw InputError("expected a framebuffer or an image on \"image\", got " +
                             value->type().str());
        }
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
