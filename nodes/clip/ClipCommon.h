// The counters every clipper reports in stats.json.
#pragma once

#include "core/clip/BatchClip.h"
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

} // namespace rf::nodes
