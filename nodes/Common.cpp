#include "nodes/Common.h"

#include <cmath>
#include <sstream>

namespace rf::nodes {

std::string checkVec3In(const Json& v, double lo, double hi) {
    std::ostringstream expected;
    expected << "expected [r, g, b] with each in [" << lo << ", " << hi << "]";
    if (!v.is_array() || v.size() != 3)
        return expected.str();
    for (auto& c : v)
        if (!c.is_number() || !std::isfinite(c.get<double>()) || c.get<double>() < lo ||
            c.get<double>() > hi)
            return expected.str();
    return "";
}

} // namespace rf::nodes
