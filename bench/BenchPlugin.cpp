// The nodes the benchmark scenes need beyond the built-in ones (plugin rfplugin_bench, next to
// the executable so `rasterflow run bench/scenes/*.json` finds it).
#include "bench/ShrinkTriangles.h"
#include "core/engine/Registry.h"

namespace {

void registerNodes(rf::Registry& registry) {
    rf::NodeDecl d;
    d.type = "bench.shrink";
    d.brief = "mesh@object → mesh@object: every triangle scaled about its centroid by `factor`";
    d.inputs = {rf::inPort("mesh", "mesh@object", "triangles (a soup, or any mesh)")};
    d.outputs = {rf::outPort("mesh", "mesh@object",
                             "the same triangles, smaller, each with its own three vertices")};
    d.params = {rf::ParamDecl::number("factor", 0.5, "edge length multiplier, in (0, 1]")
                    .above(0)
                    .atMost(1)};
    d.execute = [](rf::NodeContext& ctx) {
        auto mesh = ctx.input<rf::Mesh>("mesh");
        auto out =
            std::make_shared<rf::Mesh>(rf::bench::shrinkTriangles(*mesh, ctx.number("factor")));
        ctx.count("triangles", double(out->triangleCount()));
        ctx.setOutput("mesh", out);
    };
    registry.add(std::move(d));
}

} // namespace

RASTERFLOW_PLUGIN("bench", registerNodes)
