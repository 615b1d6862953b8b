// screen → framebuffer: the painter's algorithm, depth sort far to near with no depth test.
#include "nodes/visibility/PainterNode.h"

#include "core/raster/SurfaceShader.h"
#include "core/visibility/Painter.h"
#include "nodes/visibility/VisibilityCommon.h"

#include <iostream>

namespace rf::nodes {

void registerPainter(Registry& registry) {
    NodeDecl d;
    d.type = "visibility.painter";
    d.brief = "screen → framebuffer: sort triangles by depth and paint far to near with no "
              "depth test; counts the pairs the sort cannot order (cyclic overlaps)";
    d.inputs = visibilityInputs();
    d.outputs = {outPort("framebuffer", "framebuffer",
                         "colour, depth (of the last painted triangle) and primitive id")};
    d.params = {
        ParamDecl::choice("key", "max", {"max", "min", "centroid"},
                          "depth of a triangle for the sort: farthest vertex, nearest vertex "
                          "or centroid"),
        subpixelBitsParam(),
        perspectiveCorrectParam(),
        fillRuleParam(),
        cullBackfacesParam(),
        backgroundParam(),
        ParamDecl::boolean("analyze", true,
                           "find the pairs the sort cannot order (ambiguous, cyclic, misordered)"),
        ParamDecl::integer("max_pair_tests", 20000000,
                           "candidate pairs the analysis examines before it stops (capped)")
            .atLeast(0)
            .readIf("analyze is true",
                    [](const Json& p) -> std::string {
                        return p["analyze"] == true ? "" : "only read when analyze is true";
                    }),
    };
    d.execute = [](NodeContext& ctx) {
        auto mesh = withStandardDepth(ctx.input<Mesh>("mesh"));
        PainterSettings settings;
        settings.key = *parsePainterKey(ctx.string("key"));
        settings.raster = rasterSettings(ctx);
        settings.cullBackFaces = ctx.boolean("cull_backfaces");
        settings.analyze = ctx.boolean("analyze");
        settings.maxPairTests = uint64_t(ctx.integer("max_pair_tests"));
        settings.threads = ctx.threads();
        settings.warn = [&ctx](const std::string& message) {
            std::cerr << "warning: node \"" << ctx.nodeId() << "\" (" << ctx.decl().type
                      << "): " << message << "\n";
            ctx.note(message);
        };
        auto fb = clearedFramebuffer(ctx);
        PainterCounters c;
        renderPainter(*mesh, *fb, settings, surfaceShader(*mesh), c);
        ctx.count("triangles_in", double(c.trianglesIn));
        ctx.count("culled", double(c.culled));
        ctx.count("degenerate", double(c.degenerate));
        ctx.count("offscreen", double(c.offscreen));
        ctx.count("drawn", double(c.drawn));
        ctx.count("fragments", double(c.fragments));
        ctx.count("depth_clipped", double(c.depthClipped));
        ctx.count("overdraw", double(c.overdraw));
        if (settings.analyze) {
            ctx.count("candidate_pairs", double(c.candidatePairs));
            ctx.count("pair_tests", double(c.pairTests));
            ctx.count("overlapping_pairs", double(c.overlappingPairs));
            ctx.count("depth_overlap_pairs", double(c.depthOverlapPairs));
            ctx.count("ambiguous_pairs", double(c.ambiguousPairs));
            ctx.count("misordered_pairs", double(c.misorderedPairs));
            ctx.count("cyclic_pairs", double(c.cyclicPairs));
            ctx.count("cyclic_triples", double(c.cyclicTriples));
            ctx.count("cyclic_overlaps", double(c.cyclicOverlaps()));
            ctx.count("analysis_capped", c.capped ? 1.0 : 0.0);
            if (c.capped)
                ctx.note("overlap analysis stopped at its work cap (max_pair_tests): the pair "
                         "and cycle counts are partial");
        } else {
            ctx.note("overlap analysis off (analyze = false)");
        }
        ctx.setOutput("framebuffer", fb);
    };
    d.exact = ExactCounterpart{"visibility.raycast"};
    registry.add(std::move(d));
}

} // namespace rf::nodes
