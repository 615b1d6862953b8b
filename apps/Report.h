// report.html: one self-contained page (inline CSS, SVG and PNG data URIs, no network) for a
// run folder (stats.json) or a compare folder (compare.json).
#pragma once

#include "apps/Commands.h"
#include "apps/PlotScale.h"

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace rf::cli {

/// RFC 4648 base64 of `bytes`, with padding.
std::string base64(std::string_view bytes);
/// Text for HTML (and SVG): & < > " ' escaped.
std::string htmlEscape(std::string_view text);

/// The command line as one line of shell words (each quoted when it needs it).
std::string commandLineText(int argc, const char* const* argv);

/// What a report embeds at most (bytes of data URIs); images beyond it are left out, noted.
inline constexpr size_t kReportImageBudget = size_t(20) << 20;

/// report.html of a run folder `dir` from its stats.json (`stats`). With the graph and its
/// registry, the page draws the links and ports and lists params that differ from their
/// defaults; with `result`, each node's min and max time too.
void writeRunReport(const std::filesystem::path& dir, const Json& stats, const Graph* graph,
                    const Registry* registry, const RunResult* result,
                    const std::string& commandLine);

/// report.html of a compare folder `dir` from its compare.json and the images under
/// variants/ and diff/.
void writeCompareReport(const std::filesystem::path& dir, const Json& compare,
                        const std::string& commandLine);

struct ReportOptions : PluginOptions {
    std::string dir;
    std::string commandLine;
};

/// rasterflow report DIR: report.html for an existing run or compare folder (the graph of a
/// run is loaded again from the file stats.json names, without the run's overrides).
int reportCommand(const ReportOptions& options, std::ostream& out);

} // namespace rf::cli
