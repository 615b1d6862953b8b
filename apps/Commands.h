// The verbs of the rasterflow command line, callable from main and from tests.
#pragma once

#include "core/engine/Engine.h"
#include "core/engine/PluginPath.h"

#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace rf::cli {

/// The plugins a verb loads besides the default ones, and where names are looked up.
struct PluginOptions {
    std::vector<std::string> plugins;     ///< --plugin FILE or NAME
    std::vector<std::string> pluginPaths; ///< --plugin-path DIR, searched first
};

/// Options shared by the verbs that read a graph.
struct GraphOptions : PluginOptions {
    std::string graph;
    std::vector<std::string> sets;
    std::vector<std::string> swaps;
    std::vector<std::string> probes;
    bool noPrune = false;
    std::string maxMemory; ///< --max-memory ("" = three quarters of physical memory)
};

struct RunOptions : GraphOptions {
    std::string sweep; ///< --sweep NODE.PARAM=START:STOP:STEP or =V1,V2,...: one frame each
    std::string outDir;
    int threads = 1;
    int repeat = 1;
    bool quiet = false;
    bool report = false;     ///< also write report.html
    std::string commandLine; ///< shown in report.html
};

/// This executable's plugin search path: the --plugin-path folders, RASTERFLOW_PLUGIN_PATH,
/// the executable's folder and the installed plugin folder.
PluginPath pluginPath(const PluginOptions& options);

/// Loads every plugin of the default folders (the executable's and the installed plugin
/// folder), then each --plugin (a file, or a name looked up on the plugin path); returns the
/// plugin path.
PluginPath loadPlugins(Registry& registry, const PluginOptions& options);

/// Loads the plugins (as loadPlugins), then the graph file and the plugins it names; problems
/// in the graph go to `diagnostics`. Unknown node types are then hinted with the plugins on
/// the plugin path that may provide them.
Graph loadGraphAndPlugins(Registry& registry, const std::string& file, const PluginOptions& options,
                          std::vector<Diagnostic>& diagnostics);

/// A loaded, overridden and validated graph with its plan (plugins loaded into `registry` as
/// loadGraphAndPlugins does); throws InputError with every problem found.
struct PreparedGraph {
    Graph graph;
    Plan plan;
};
PreparedGraph prepareGraph(Registry& registry, const GraphOptions& options);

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

/// "wrote DIR/ (every file in it, sorted) in MS ms" plus `tail` (e.g. " on 4 ranks"), the line
/// a successful run prints once its output folder is in place.
void printWrote(std::ostream& out, const std::filesystem::path& outDir, double ms,
                const std::string& tail = "");

/// @brief Progress on stderr once a command has taken about a second: the stage, the share of
/// the stages done and an estimate of the time left, as one line redrawn when stderr is a
/// terminal, else as plain lines at most every two seconds. Disabled: prints nothing.
class Progress {
public:
    explicit Progress(bool enabled);
    ~Progress(); ///< clears the line on a terminal
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    void update(const std::string& what, double fraction);
    void clear();

private:
    bool enabled_;
    bool terminal_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_, lastLine_;
};

/// Ctrl-C (SIGINT) and SIGTERM stop the process cleanly: the unfinished staging folders are
/// removed (the previous output stays), a message says so, the exit code is 128 + the
/// signal's number. Call once, before any thread is started.
void installStopHandler();

struct ExplainOptions : GraphOptions {
    bool dot = false;        ///< print the graph as Graphviz DOT instead
    std::string svg;         ///< also write the graph as SVG here (Graphviz's dot)
    bool staticOnly = false; ///< do not run the graph
};

int runCommand(const RunOptions& options, std::ostream& out);

/// The values of --sweep's right-hand side: START:STOP:STEP (STOP left out, as a range:
/// 0:360:36 gives 0, 36, ..., 324) or a comma-separated list of JSON values; InputError when
/// it is neither, or would give no frame or more than 100000.
std::vector<std::string> sweepValues(const std::string& sweep);
int validateCommand(const GraphOptions& options, std::ostream& out);
/// Prints the plan; unless `staticOnly`, also runs the graph (outputs discarded) to report the
/// planner's data-dependent decisions. With `dot`, prints the graph as DOT instead; with
/// `svg`, writes it as SVG too.
int explainCommand(const ExplainOptions& options, std::ostream& out);
int nodesCommand(const PluginOptions& plugins, bool json, std::ostream& out);

/// The folder the running executable is in.
std::filesystem::path executableDir();

} // namespace rf::cli
