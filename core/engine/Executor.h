// Execution of a plan with timing and counters per node, and the value cache that lets
// another run (a compare variant) reuse what an earlier run computed.
#pragma once

#include "core/engine/Planner.h"

#include <cstdint>
#include <functional>
#include <list>

#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

namespace rf {

/// What a node produced, kept so that another run with the same node key reuses it.
struct CachedNode {
    std::map<std::string, ValuePtr> outputs;
    std::map<std::string, double> counters;
    std::vector<std::string> notes;
    std::vector<double> ms;
    std::string shortcut;
};

/// Results of earlier runs by node key, so stages upstream of what changed between two runs
/// run once (compare). A key is the full text of everything a node's computation read: its
/// type, effective params, graph folder, the planner's decision (a shortcut's reason, or
/// "full") and the keys of its inputs. Key texts are compared in full: each distinct text gets
/// an id on first sight, and an input's key enters its reader's text as that id. Values are
/// kept up to `maxBytes` (Value::bytes()); beyond it the least recently used are dropped,
/// which only costs a recomputation. Sinks are never cached.
class ValueCache {
public:
    explicit ValueCache(size_t maxBytes = size_t(4) << 30) : maxBytes_(maxBytes) {}
    ValueCache(const ValueCache&) = delete; // entries point into their own use list
    ValueCache& operator=(const ValueCache&) = delete;

    /// The id of a key text, the same for the same text in every run through this cache.
    uint64_t intern(const std::string& keyText);
    /// The entry stored under `key`, or nullptr; a hit counts as a use.
    const CachedNode* find(uint64_t key);
    void store(uint64_t key, CachedNode node);

    size_t bytes() const { return bytes_; }
    size_t entryCount() const { return entries_.size(); }

private:
    struct Entry {
        CachedNode node;
        size_t bytes = 0;
        std::list<uint64_t>::iterator use;
    };
    size_t maxBytes_;
    size_t bytes_ = 0;
    std::map<std::string, uint64_t> ids_;
    std::map<uint64_t, Entry> entries_;
    std::list<uint64_t> uses_; ///< most recent first
};

struct ExecOptions {
    int threads = 1;
    int repeat = 1; ///< each node that runs runs this many times (for timing)
    std::filesystem::path outputDir;
    ValueCache* cache = nullptr;
    /// Which nodes use the cache (unset: every node but sinks, which never do).
    std::function<bool(const GraphNode&)> cacheable;
    bool noPrune = false; ///< never take a planner shortcut
    /// When set, true for the nodes (by index) whose outputs the caller reads itself, beyond
    /// the graph's links and probes (compare's diffs of what reaches a sink, a sort-last
    /// composite): the planner's rules then see a consumer of type "caller" there, which reads
    /// everything.
    std::function<bool(int node)> readByCaller;
    /// Called before each node that runs: how many of the `total` running nodes are done.
    std::function<void(size_t done, size_t total, const GraphNode& node)> progress;
    /// When set, the value a link brings to input `port` of node `node` (its index) is
    /// replaced by what this returns, before the node runs (a sort-last run cuts each rank's
    /// share of the faces here).
    std::function<ValuePtr(int node, const std::string& port, ValuePtr value)> adaptInput;
    /// When set, called with a node's outputs after it ran, before anything reads them (a
    /// sort-last run composites framebuffers here); it may replace them.
    std::function<void(int node, std::map<std::string, ValuePtr>& outputs)> adaptOutputs;
    /// When set, a node's output is let go as soon as every node that reads it has run,
    /// unless it is one of these ("node.port"), so a run holds only the values still to be
    /// read: RunResult::values then keeps just these. Unset: every output is kept.
    std::optional<std::set<std::string>> keepOnly;
    /// By node index: the share of its faces a source makes instead of its whole mesh (a
    /// sort-last run's; NodeDecl::faceShares). Such a node does not use the cache.
    std::map<int, FaceSharePart> faceShares;
};

struct NodeRun {
    std::string id;
    std::string type;
    bool ran = false;
    std::string reason;
    std::vector<double> ms; ///< one per repeat
    bool cached = false;    ///< reused from the cache, not run
    std::string shortcut;   ///< the planner's reason, when a shortcut replaced the work
    std::map<std::string, double> counters;
    std::vector<std::string> notes;
    std::vector<std::string> outputs; ///< describe() of each output (and a mesh's box)
    /// Per output port of a mesh, lines or points: {"space", "min": [x, y, z], "max": […]}.
    std::map<std::string, Json> bounds;
};

struct RunResult {
    std::vector<NodeRun> nodes;             ///< file order
    std::map<std::string, ValuePtr> values; ///< by "node.port", from the last repeat
    double totalMs = 0;                     ///< sum over nodes of their median time
    double wallMs = 0;                      ///< the whole execution, repeats included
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
