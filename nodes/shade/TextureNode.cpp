// framebuffer + screen → framebuffer: texture mapping after visibility, from the G-buffer.
#include "nodes/shade/TextureNode.h"

#include "core/io/Png.h"
#include "core/shade/Texture.h"

#include <filesystem>
#include <map>
#include <mutex>

namespace rf::nodes {

namespace {

/// Mip chains built once per file and kept while the file is unchanged (same size and time).
class MipChainCache {
public:
    std::shared_ptr<const MipChain> get(const std::filesystem::path& file) {
        std::error_code ec;
        const auto time = std::filesystem::last_write_time(file, ec);
        const auto size = std::filesystem::file_size(file, ec);
        const std::lock_guard<std::mutex> lock(mutex_);
        auto it = chains_.find(file.string());
        if (!ec && it != chains_.end() && it->second.time == time && it->second.size == size)
            return it->second.chain;
        auto chain = std::make_shared<const MipChain>(buildMipChain(readPng(file)));
        if (!ec)
            chains_[file.string()] = {time, size, chain};
        return chain;
    }

private:
    struct Entry {
        std::filesystem::file_time_type time;
        uintmax_t size = 0;
        std::shared_ptr<const MipChain> chain;
    };
    std::mutex mutex_;
    std::map<std::string, Entry> chains_;
};

} // namespace

void registerTexture(Registry& registry) {
    NodeDecl d;
    d.type = "shade.texture";
    d.brief = "framebuffer + screen → framebuffer: a PNG texture looked up once per visible "
              "pixel at the mesh's texture coordinates (perspective-correct), nearest, "
              "bilinear or trilinear (mip-mapped), wrapped by repeat, clamp or mirror";
    d.inputs = {inPort("framebuffer", "framebuffer",
                       "drawn with a G-buffer (visibility.zbuffer with \"gbuffer\": true)"),
                inPort("mesh", "mesh@screen", "the mesh the visibility drew, with texcoords")};
    d.outputs = {outPort("framebuffer", "framebuffer", "the textured image")};
    d.params = {
        ParamDecl::string("file", "", "the texture, a PNG (relative to the graph file)")
            .readsFile(),
        ParamDecl::choiceOf("filter", TextureFilter::Trilinear,
                            "nearest: one texel; bilinear: four; trilinear: bilinear in the two "
                            "mip levels around the pixel's level of detail, blended"),
        ParamDecl::choiceOf("wrap", TextureWrap::Repeat,
                            "outside [0, 1]: repeat, clamp to the edge, or mirror"),
        ParamDecl::choice("mode", "modulate", {"modulate", "replace"},
                          "modulate: the lit colour times the texel (the texture as kd); "
                          "replace: the texel alone"),
        ParamDecl::boolean("perspective_correct", true,
                           "interpolate (u, v) with 1/w (off: screen-linear, the affine "
                           "warp of early hardware)"),
    };
    auto cache = std::make_shared<MipChainCache>();
    d.execute = [cache](NodeContext& ctx) {
        auto in = ctx.input<Framebuffer>("framebuffer");
        auto mesh = ctx.input<Mesh>("mesh");
        const std::filesystem::path file = ctx.resolvePath(ctx.string("file"));
        std::shared_ptr<const MipChain> chain;
        try {
            chain = cache->get(file);
        } catch (const InputError& e) { // name the file once
            const std::string what = e.what();
            throw InputError(what.rfind(file.string(), 0) == 0 ? what
                                                               : file.string() + ": " + what);
        }
        TextureOptions options;
        options.filter = ctx.choice<TextureFilter>("filter");
        options.wrap = ctx.choice<TextureWrap>("wrap");
        options.modulate = ctx.string("mode") == "modulate";
        options.perspective = ctx.boolean("perspective_correct");
        auto out = std::make_shared<Framebuffer>(*in);
        DeferredCounters counters;
        textureGBuffer(*out, *mesh, *chain, options, ctx.threads(), counters);
        ctx.count("textured_pixels", double(counters.shaded));
        ctx.count("texture_levels", double(chain->levels.size()));
        ctx.setOutput("framebuffer", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
