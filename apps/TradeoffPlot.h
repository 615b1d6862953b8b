// tradeoff.png: error against time, one point per variant with its time interval, the Pareto
// front joined; beside it each variant's time split into changed and shared stages (VTK charts).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rf::cli {

struct TradeoffPoint {
    std::string label;
    double ms = 0;    ///< median time per run
    double error = 0; ///< against the reference (exact: no interval)
    bool pareto = false;
    bool reference = false;
    double msLo = 0, msHi = 0; ///< the 95 % interval of the median time (0, 0: none)
    double changedMs = 0;      ///< median time of the stages the variant changes
    double sharedMs = 0;       ///< median time of the stages it shares with the others
};

/// Renders the plot off-screen into `file`: on the left error against time, each variant's
/// time interval drawn as a bar through its point (the error is computed exactly, so it has
/// none), the error axis on a log scale when the errors span more than two decades (a zero
/// error, the reference's, then sits on the axis' floor and its legend says so); on the right
/// one bar per variant, its changed stages and its shared stages stacked. Returns false, with the
/// reason in *why, when it cannot (built without VTK, or no X display: run under xvfb-run -a).
bool writeTradeoffPlot(const std::vector<TradeoffPoint>& points, const std::string& title,
                       const std::string& yLabel, const std::filesystem::path& file,
                       std::string* why);

} // namespace rf::cli
