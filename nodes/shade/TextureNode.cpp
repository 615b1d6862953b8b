// framebuffer + screen → framebuffer: texture mapping after visibility, from the G-buffer.
#include "nodes/shade/TextureNode.h"

#include "core/io/ImageFile.h"
#include "core/shade/Texture.h"

#include <algorithm>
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
        auto chain = std::make_shared<const MipChain>(buildMipChain(readImage(file)));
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
    d.brief = "framebuffer + screen → framebuffer: a texture (PNG or JPEG: `file`, or each "
              "material's map_Kd) looked up once per visible pixel at the mesh's texture "
              "coordinates (perspective-correct), nearest, bilinear, trilinear (mip-mapped) or "
              "anisotropic, wrapped by repeat, clamp or mirror";
    d.inputs = {inPort("framebuffer", "framebuffer",
                       "drawn with a G-buffer (visibility.zbuffer with \"gbuffer\": true)"),
                inPort("mesh", "mesh@screen", "the mesh the visibility drew, with texcoords")};
    d.outputs = {outPort("framebuffer", "framebuffer", "the textured image")};
    d.params = {
        ParamDecl::string("file", "",
                          "the texture of every triangle, a PNG or JPEG (relative to the graph "
                          "file); empty: each triangle's material's map_Kd (an OBJ's .mtl), "
                          "triangles of a material without one keep their colour")
            .readsFile(),
        ParamDecl::choiceOf("filter", TextureFilter::Trilinear,
                            "nearest: one texel; bilinear: four; trilinear: bilinear in the two "
                            "mip levels around the pixel's level of detail, blended; "
                            "anisotropic: up to max_anisotropy trilinear lookups along the "
                            "footprint's longer axis, at the level of its shorter one"),
        ParamDecl::integer("max_anisotropy", 16,
                           "anisotropic: the most lookups per pixel (GL's "
                           "MAX_TEXTURE_MAX_ANISOTROPY; 1 is trilinear)")
            .atLeast(1)
            .atMost(64)
            .readWhen("filter", {"anisotropic"}),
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
        const auto load = [&cache](const std::filesystem::path& file, const std::string& whose) {
            try {
                return cache->get(file);
            } catch (const InputError& e) { // name the file once
                const std::string what = e.what();
                throw InputError(whose + (what.rfind(file.string(), 0) == 0
                                              ? what
                                              : file.string() + ": " + what));
            }
        };
        // One chain per material: `file` for all, or each material's own map.
        std::vector<std::shared_ptr<const MipChain>> chains;
        if (!ctx.string("file").empty()) {
            chains.assign(std::max<size_t>(1, mesh->materials.size()),
                          load(ctx.resolvePath(ctx.string("file")), ""));
        } else {
            for (const Material& m : mesh->materials)
                chains.push_back(m.diffuseMap.empty()
                                     ? nullptr
                                     : load(m.diffuseMap, "material '" + m.name + "': "));
            if (std::none_of(chains.begin(), chains.end(), [](const auto& c) { return c; }))
                throw InputError("no \"file\" given, and no material of the mesh names a "
                                 "texture (map_Kd in an OBJ's .mtl): give \"file\"");
        }
        std::vector<const MipChain*> chainOf;
        for (const auto& c : chains)
            chainOf.push_back(c.get());
        TextureOptions options;
        options.filter = ctx.choice<TextureFilter>("filter");
        if (options.filter == TextureFilter::Anisotropic)
            options.maxAnisotropy = int(ctx.integer("max_anisotropy"));
        options.wrap = ctx.choice<TextureWrap>("wrap");
        options.modulate = ctx.string("mode") == "modulate";
        options.perspective = ctx.boolean("perspective_correct");
        auto out = std::make_shared<Framebuffer>(*in);
        DeferredCounters counters;
        textureGBuffer(*out, *mesh, chainOf, options, ctx.threads(), counters);
        ctx.count("textured_pixels", double(counters.textured));
        size_t levels = 0;
        for (const auto& c : chains)
            levels = std::max(levels, c ? c->levels.size() : 0);
        ctx.count("texture_levels", double(levels));
        ctx.setOutput("framebuffer", out);
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
