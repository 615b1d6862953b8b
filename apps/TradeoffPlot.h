// tradeoff.png: error against time, one point per variant, the Pareto front joined (VTK charts).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rf::cli {

struct TradeoffPoint {
    std::string label;
    double ms = 0;
    double error = 0;
    bool pareto = false;
    bool reference = false;
};

/// Renders the plot off-screen into `file`. Returns false, with the reason in *why, when it
/// cannot (built without VTK, or no X display: run under xvfb-run -a).
bool writeTradeoffPlot(const std::vector<TradeoffPoint>& points, const std::string& title,
                       const std::string& yLabel, const std::filesystem::path& file,
                       std::string* why);

} // namespace rf::cli
