// Planning (which nodes a sink or probe needs, in which order) and execution with timing and
// counters per node.
#pragma once

#include "core/engine/Graph.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rf {

struct Plan {
    std::vector<int> order;            ///< every node, dependency order
    std::vector<bool> runs;            ///< by node index
    std::vector<std::string> reasons;  ///< by node index: why it runs or why not
    std::vector<Endpoint> probes;      ///< resolved to output ports
};

/// Decides what runs. A probe names NODE.PORT (an output, or an input: then the output linked
/// to it). Unknown probe targets are diagnostics. `noPrune` runs every node.
Plan planGraph(const Graph& graph, const Registry& registry,
               const std::vector<std::string>& probes, bool noPrune,
               std::vector<Diagnostic>& diagnostics);

struct ExecOptions {
    int threads = 1;
    int repeat = 1;
    std::filesystem::path outputDir;
};

struct NodeRun {
    std::string id;
    std::string type;
    bool ran = false;
    std::string reason;
    std::vector<double> ms;            ///< one per repeat
    std::map<std::string, double> counters;
    std::vector<std::string> notes;
    std::vector<std::string> outputs;  ///< describe() of each output
};

struct RunResult {
    std::vector<NodeRun> nodes;        ///< file order
    std::map<std::string, ValuePtr> values; ///< by "node.port", from the last repeat
    std::vector<double> totalMs;       ///< one per repeat
    int threads = 1;
};

/// Runs the plan. A node's InputError comes back as an InputError naming the node; anything
/// else it throws as a RunError naming the node.
RunResult executeGraph(const Graph& graph, const Registry& registry, const Plan& plan,
                       const ExecOptions& options);

/// stats.json: per node type, milliseconds, whether it ran and why, counters.
Json statsJson(const Graph& graph, const Plan& plan, const RunResult& result);

/// Median of a list of timings (0 for an empty one).
double median(std::vector<double> values);

} // namespace rf
