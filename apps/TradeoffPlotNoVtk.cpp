#include "apps/TradeoffPlot.h"

namespace rf::cli {

bool writeTradeoffPlot(const std::vector<TradeoffPoint>&, const std::string&, const std::string&,
                       const std::filesystem::path&, std::string* why) {
    if (why)
        *why = "this rasterflow was built without VTK (RASTERFLOW_WITH_VTK=OFF)";
    return false;
}

} // namespace rf::cli
