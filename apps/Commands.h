// The verbs of the rasterflow command line, callable from main and from tests.
#pragma once

#include "core/engine/Engine.h"

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace rf::cli {

/// Options shared by the verbs that read a graph.
struct GraphOptions {
    std::string graph;
    std::vector<std::string> sets;
    std::vector<std::string> swaps;
    std::vector<std::string> probes;
    std::vector<std::string> plugins;
    bool noPrune = false;
    std::string maxMemory; ///< --max-memory ("" = three quarters of physical memory)
};

struct RunOptions : GraphOptions {
    std::string outDir;
    int threads = 1;
    int repeat = 1;
    bool quiet = false;
};

/// Loads the built-in plugin and every plugin found next to the executable, in
/// RASTERFLOW_PLUGIN_PATH and given with --plugin.
void loadPlugins(Registry& registry, const std::vector<std::string>& extra);

/// A loaded, overridden and validated graph with its plan; throws InputError with every
/// problem found.
struct PreparedGraph {
    Graph graph;
    Plan plan;
};
PreparedGraph prepareGraph(const Registry& registry, const GraphOptions& options);

/// Refuses (InputError, exit 2) a graph whose memory estimate exceeds `maxMemory` (text of
/// --max-memory; "" = defaultMemoryBudget()), before anything runs.
void checkMemory(const Graph& graph, const Registry& registry, const Plan& plan,
                 const std::string& maxMemory);

/// A folder next to `target` that becomes `target` only when commit() is called; otherwise it
/// is removed. The target must be new, empty, or an earlier run's output (it has a
/// stats.json or compare.json): a run never replaces a folder of other files, nor the working
/// folder or one of its parents (InputError).
class StagingDir {
public:
    explicit StagingDir(const std::filesystem::path& target);
    ~StagingDir();
    StagingDir(const StagingDir&) = delete;
    StagingDir& operator=(const StagingDir&) = delete;
    const std::filesystem::path& path() const { return staging_; }
    const std::filesystem::path& target() const { return target_; }
    void commit();

private:
    std::filesystem::path target_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

/// `message` with each staging folder's name replaced by its target's, so an error names a
/// file as the user will look for it ("out/stats.json", not "out/.out.partial-123/...").
std::string withTargetPaths(std::string message);

int runCommand(const RunOptions& options, std::ostream& out);
int validateCommand(const GraphOptions& options, std::ostream& out);
/// Prints the plan; unless `staticOnly`, also runs the graph (outputs discarded) to report the
/// planner's data-dependent decisions.
int explainCommand(const GraphOptions& options, bool dot, bool staticOnly, std::ostream& out);
int nodesCommand(const std::vector<std::string>& plugins, bool json, std::ostream& out);

/// The folder the running executable is in.
std::filesystem::path executableDir();

} // namespace rf::cli
