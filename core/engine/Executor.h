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

/// What a node produced, kept so that another run with the same node key reuses it.
struct CachedNode {
    std::map<std::string, ValuePtr> outputs;
    std::map<std::string, double> counters;
    std::vector<std::string> notes;
    std::vector<double> ms;
};

/// Results of earlier runs, by node key (type, params and the keys of its inputs), so stages
/// upstream of what changed between two runs run once (compare). Sinks are never cached.
struct ValueCache {
    std::map<std::string, CachedNode> entries;
};

/// A key per node (by index): equal keys mean equal outputs. It hashes the node's type, its
/// effective params and, recursively, the keys and ports of its inputs.
std::vector<std::string> nodeKeys(const Graph& graph, const Registry& registry);

struct ExecOptions {
    int threads = 1;
    int repeat = 1;            ///< each node that runs runs this many times (for timing)
    std::filesystem::path outputDir;
    ValueCache* cache = nullptr;
    bool noPrune = false;      ///< never take a planner shortcut
};

struct NodeRun {
    std::string id;
    std::string type;
    bool ran = false;
    std::string reason;
    std::vector<double> ms;            ///< one per repeat
    bool cached = false;               ///< reused from the cache, not run
    std::string shortcut;              ///< the planner's reason, when a shortcut replaced the work
    std::map<std::string, double> counters;
    std::vector<std::string> notes;
    std::vector<std::string> outputs;  ///< describe() of each output
};

struct RunResult {
    std::vector<NodeRun> nodes;        ///< file order
    std::map<std::string, ValuePtr> values; ///< by "node.port", from the last repeat
    double totalMs = 0;                ///< sum over nodes of their median time
    double wallMs = 0;                 ///< the whole execution, repeats included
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
