// framebuffer → framebuffer: multiplies every colour by an RGB tint. A complete plugin: the
// node's declaration, its execute function, and the one exported registration function.
#include "core/engine/Registry.h"

namespace {

void registerNodes(rf::Registry& registry) {
    rf::NodeDecl d;
    d.type = "example.tint";
    d.brief = "framebuffer → framebuffer: colour multiplied by an RGB tint";
    d.inputs = {rf::inPort("framebuffer", "framebuffer", "the image to tint")};
    d.outputs = {rf::outPort("framebuffer", "framebuffer", "the tinted image")};
    d.params = {rf::ParamDecl::vec3("tint", rf::Vec3(1.0, 0.8, 0.6), "RGB multiplier, each >= 0")};
    d.checkParams = [](const rf::Json& params) {
        std::vector<std::string> problems;
        for (auto& c : params["tint"])
            if (c.get<double>() < 0)
                problems.push_back("param \"tint\": components must be >= 0");
        return problems;
    };
    d.execute = [](rf::NodeContext& ctx) {
        auto in = ctx.input<rf::Framebuffer>("framebuffer");
        auto out = std::make_shared<rf::Framebuffer>(*in);
        rf::Vec3f tint(ctx.vec3("tint"));
        for (auto& c : out->color)
            c *= tint;
        ctx.count("pixels", double(out->color.size()));
        ctx.setOutput("framebuffer", out);
    };
    registry.add(std::move(d));
}

} // namespace

RASTERFLOW_PLUGIN("example", registerNodes)
