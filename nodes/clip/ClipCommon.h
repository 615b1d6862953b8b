// The counters every clipper reports in stats.json.
#pragma once

#include "core/clip/BatchClip.h"
#include "core/clip/VolumeTest.h"
#include "core/engine/Node.h"

namespace rf::nodes {

inline void countClip(NodeContext& ctx, const ClipCounters& c) {
    ctx.count("primitives_in", double(c.primitivesIn));
    ctx.count("trivially_accepted", double(c.triviallyAccepted));
    ctx.count("trivially_rejected", double(c.triviallyRejected));
    ctx.count("clipped", double(c.clipped));
    ctx.count("clipped_away", double(c.clippedAway));
    ctx.count("primitives_out", double(c.primitivesOut));
}

/// The planner's rule for clippers: a mesh entirely inside the volume passes through without
/// per-primitive tests; one entirely outside a single plane gives an empty mesh.
inline std::optional<Shortcut> clipShortcut(VolumeTest test) {
    if (test == VolumeTest::Straddles)
        return std::nullopt;
    if (test == VolumeTest::Inside)
        return Shortcut{"every vertex is inside the view volume: passed through without "
                        "per-primitive tests",
                        [](NodeContext& ctx) {
                            const auto mesh = ctx.input<Mesh>("mesh");
                            ClipCounters c;
                            c.primitivesIn = c.triviallyAccepted = c.primitivesOut =
                                mesh->triangleCount();
                            countClip(ctx, c);
                            ctx.setOutput("mesh", ctx.inputValue("mesh"));
                        }};
    return Shortcut{"every vertex is outside the same plane of the view volume: nothing "
                    "downstream has anything to draw",
                    [](NodeContext& ctx) {
                        const auto mesh = ctx.input<Mesh>("mesh");
                        ClipCounters c;
                        c.primitivesIn = c.triviallyRejected = mesh->triangleCount();
                        countClip(ctx, c);
                        auto empty = std::make_shared<Mesh>();
                        empty->space = mesh->space;
                        empty->materials = mesh->materials;
                        empty->shading = mesh->shading;
                        empty->pixelLighting = mesh->pixelLighting;
                        empty->depthRange = mesh->depthRange;
                        ctx.setOutput("mesh", empty);
                    }};
}

} // namespace rf::nodes
