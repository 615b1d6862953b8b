// graph → the plan of a sort-last run over several ranks: where each rank keeps its share of
// the triangles, which visibility outputs are depth-composited, and what runs on rank 0 alone.
#pragma once

#include "core/engine/Planner.h"
#include "core/raster/Composite.h"

#include <map>
#include <string>
#include <vector>

namespace rf {

/// @brief One chain per composited visibility node: the mesh inputs, top to bottom, at which
/// a rank may cut its share of the faces; the first that accepts the mesh arriving there cuts
/// it (the visibility node's own input always does). Every stage between the cut and the
/// visibility maps each triangle on its own, in order (transforms, clippers, lighting of a
/// mesh that has its normals), so rank r's triangles come, in the same order, right after rank
/// r − 1's in the screen mesh one process would draw, with the same face ids.
struct DistributedPlan {
    struct Cut {
        int node = -1;
        std::string port;
        /// Accepts only a mesh whose stage needs nothing beyond each face (see acceptsCut).
        bool conditional = false;
    };
    struct Chain {
        int visibility = -1;
        CompositeRule rule;
        std::vector<Cut> cuts; ///< top to bottom; the last is the visibility's "mesh"
        /// The source that makes each rank's share of the faces alone (with the halo its
        /// vertex normals need; Mesh::Share), or −1: then the stages above the first cut run
        /// whole on every rank. Between it and the first cut run only per-vertex transforms
        /// and geometry.normals without creases or orientation walk (haloPath, top to bottom),
        /// each feeding only the next.
        int shareSource = -1;
        std::vector<int> haloPath;
    };
    std::vector<Chain> chains;
    /// By node index: runs on every rank (what the composited visibility nodes read); the
    /// other nodes run on rank 0 alone, after the composite.
    std::vector<bool> everyRank;
    /// What runs whole on rank 0 and why, for stats.json and the log.
    std::vector<std::string> notes;
};

/// The distribution of `plan` over `ranks` ranks. Visibility by z-buffer and by ray casting is
/// composited (a z-buffer whose compare cannot be, or that keeps a G-buffer, runs whole on rank
/// 0, as do painter's, BSP and every other stage that draws triangles in an order of its own).
DistributedPlan planDistribution(const Graph& graph, const Registry& registry, const Plan& plan,
                                 int ranks);

/// Whether a conditional cut of node type `type` may cut `mesh`: shade.lighting when the mesh
/// has its vertex normals and one material per vertex needs no face (no per-face materials),
/// so the lighting of each vertex is the same in a share as in the whole mesh.
bool acceptsCut(const std::string& type, const Mesh& mesh);

} // namespace rf
