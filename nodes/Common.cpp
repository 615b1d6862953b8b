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

std::string checkPixelRect(const Json& v) {
    if (v.is_null())
        return "";
    const char* expected = "expected null or [x, y, width, height]: integers, width and height "
                           "at least 1, each within ±16777216";
    if (!v.is_array() || v.size() != 4)
        return expected;
    for (size_t k = 0; k < 4; ++k) {
        if (!v[k].is_number_integer())
            return expected;
        const long long x = v[k].get<long long>();
        if (x < -(1LL << 24) || x > (1LL << 24) || (k >= 2 && x < 1))
            return expected;
    }
    return "";
}

} // namespace rf::nodes
