// rasterflow compare: every variant of a graph on the same inputs, timed, and measured
// against a reference variant.
#pragma once

#include "apps/Commands.h"

#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rf::cli {

struct CompareOptions : PluginOptions {
    std::string graph;
    std::vector<std::string> swaps;    ///< NODE=TYPE_A,TYPE_B,...
    std::vector<std::string> sets;     ///< NODE.PARAM=V1,V2,...
    std::vector<std::string> variants; ///< explicit: "NODE=TYPE; NODE.PARAM=JSON; ..."
    std::string maxMemory; ///< as GraphOptions::maxMemory, for each variant
    std::string reference = "exact";   ///< "exact", a variant number (1-based) or label
    int colorThreshold = 0;            ///< 8-bit levels a channel may differ by (diffs)
    double depthThreshold = 0.0;       ///< depth difference still counted as equal (diffs)
    std::string outDir;
    std::string metric = "auto"; ///< y axis of tradeoff.png
    int repeat = 5;          ///< the fewest timed rounds
    int maxRuns = 40;        ///< the most timed rounds
    double targetPercent = 3; ///< stop when every variant's interval is within ± this % of
                              ///< its median
    std::string pick;         ///< "METRIC>=VALUE": print the fastest variant meeting it
    int threads = 1;
    bool report = false;     ///< also write report.html
    bool quiet = false;      ///< no progress on stderr
    std::string commandLine; ///< shown in report.html
};

/// One variant: the overrides that make it, and its label ("vis=visibility.painter").
struct Variant {
    std::string label;
    std::vector<std::string> swaps; ///< NODE=TYPE
    std::vector<std::string> sets;  ///< NODE.PARAM=JSON
};

/// Splits "a,b,[1,2],{"k":3}" at the separators that are not inside brackets or strings.
std::vector<std::string> splitTopLevel(const std::string& text, char separator = ',');

/// The product of every --swap and --set list, in order (the last option varies fastest).
std::vector<Variant> expandVariants(const std::vector<std::string>& swaps,
                                    const std::vector<std::string>& sets,
                                    std::vector<Diagnostic>& diagnostics);

/// One explicit variant, "NODE=TYPE; NODE.PARAM=JSON; ...": swaps and sets that go together
/// (a guard-band size only with clip.guardband). Problems go to diagnostics.
std::optional<Variant> parseExplicitVariant(const std::string& text,
                                            std::vector<Diagnostic>& diagnostics);

/// The exact variant of a graph, from the exact counterpart each node type declares
/// (NodeDecl::exact): with the built-in nodes, float64 everywhere, analytic clipping (clip.none
/// and clip.guardband become clip.homogeneous), ray-cast visibility, per-pixel shading.
Variant exactVariant(const Graph& graph, const Registry& registry);

int compareCommand(const CompareOptions& options, std::ostream& out);

/// @brief A compare split into the steps a distributed compare spreads over processes: set up
/// (the graph loaded, every variant checked, the reference chosen; the same on every rank),
/// each variant run and timed on its own into a self-contained outcome (bytes that cross a
/// process boundary), and the outcomes taken back by one process, which measures every variant
/// against the reference and writes the files a single-process compare writes.
class CompareJob {
public:
    /// Everything compare checks before it runs anything; throws InputError for a bad command
    /// line, graph or override.
    explicit CompareJob(const CompareOptions& options);
    ~CompareJob();
    CompareJob(const CompareJob&) = delete;
    CompareJob& operator=(const CompareJob&) = delete;

    size_t variantCount() const;
    const std::filesystem::path& outDir() const;

    /// Runs variant `index` (0-based, in the order of compare.csv's rows) once through `cache`,
    /// its sinks writing under `scratch`, then times it in rounds of its own (at least
    /// --repeat, until its interval is within --target or --max-runs); returns what it drew,
    /// wrote, measured and counted, as bytes. A variant that fails is an outcome (its row says
    /// why); a WriteError is not the variant's fault and is thrown.
    std::string runVariant(size_t index, ValueCache& cache, const std::filesystem::path& scratch);

    /// Takes the outcome of runVariant (from any process), measured on rank `rank`: its files go
    /// into `staging`'s variants/ folder.
    void takeOutcome(const std::string& bytes, int rank, const std::filesystem::path& staging);

    /// The order a distributed compare hands the variants out in: slowest first, by the total
    /// time the compare.json already in the output folder (an earlier compare of the same graph
    /// and thread count) measured for the same variant (the same swaps and sets); a variant it
    /// did not measure counts as the slowest; ties in row order. Without such a file, or when
    /// it cannot be read, row order. `how` says which. Only the hand-out changes: the rows, the
    /// files and their bytes (but for the times) are the same.
    std::vector<size_t> handOutOrder(std::string& how) const;

    /// The distributed compare's note in compare.json ("mpi"): how many ranks, how the
    /// variants were handed out and in which order (indices as for runVariant).
    void setDistribution(int ranks, const std::string& assignment, std::vector<size_t> order);

    /// Once every variant's outcome was taken: the diffs against the reference, compare.csv,
    /// compare.json, tradeoff.png, report.html, the table on `out`; commits `staging`. Returns
    /// the exit code.
    int finish(StagingDir& staging, std::ostream& out);

private:
    friend int compareCommand(const CompareOptions& options, std::ostream& out);
    struct State;
    std::unique_ptr<State> state_;
};

} // namespace rf::cli
