// The command line's overrides of a graph: --set NODE.PARAM=JSON and --swap NODE=TYPE.
#pragma once

#include "core/engine/Graph.h"

namespace rf {

/// `--set NODE.PARAM=JSON`: replaces or adds a param. Problems go to diagnostics.
void applySet(Graph& graph, const std::string& assignment, std::vector<Diagnostic>& diagnostics);
/// `--swap NODE=TYPE`: changes a node's type; params the new type does not declare are dropped
/// and listed in the node's swapNotes.
void applySwap(Graph& graph, const Registry& registry, const std::string& assignment,
               std::vector<Diagnostic>& diagnostics);

} // namespace rf
