// The planner: which nodes a run needs (sinks, probes and what feeds them) and, per node as
// it is about to run, whether a shortcut replaces its work. Every shortcut the engine takes is
// decided here, from the rules the node types declare (NodeDecl::shortcut) and the facts of
// the nodes that read their outputs.
#pragma once

#include "core/engine/Topology.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rf {

struct Plan {
    std::vector<int> order;           ///< every node, dependency order
    std::vector<bool> runs;           ///< by node index
    std::vector<std::string> reasons; ///< by node index: why it runs or why not
    std::vector<Endpoint> probes;     ///< resolved to output ports
};

/// Decides what runs. A probe names NODE.PORT (an output, or an input: then the output linked
/// to it). Unknown probe targets are diagnostics. `noPrune` runs every node.
Plan planGraph(const Graph& graph, const Registry& registry, const std::vector<std::string>& probes,
               bool noPrune, std::vector<Diagnostic>& diagnostics);

/// The running nodes that read node `node`'s outputs, each with its params and those of its
/// inputs already computed (by "node.port" in `values`), and one of type "probe" (id
/// "--probe", no params) per probe on its outputs: a probe reads everything the port holds.
/// Each consumer holds its own consumers in turn (Consumer::downstream), up to 256 in all.
std::vector<Consumer> consumersOf(const Graph& graph, const Registry& registry, const Plan& plan,
                                  const LinkIndex& links, int node,
                                  const std::map<std::string, ValuePtr>& values);

/// The shortcut node `ctx` takes in this run, or nullopt when it runs in full (no rule, the
/// rule does not apply, or `noPrune`). The rule sees the node's own params and inputs and the
/// consumers from consumersOf; its reason goes into the node's cache key.
std::optional<Shortcut> decideShortcut(const NodeDecl& decl, const NodeContext& ctx,
                                       const std::vector<Consumer>& consumers, bool noPrune);

} // namespace rf
