// The axes of report.html's SVG plots: data values to pixel coordinates, linear or log10.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace rf::cli {

/// @brief An axis of an SVG plot: data values to pixels, linear or log10. A log axis spans
/// whole decades (10^floor(log10 min) .. 10^ceil(log10 max)) and has its ticks at the powers
/// of ten; a linear one is widened to "nice" ticks (1, 2 or 5 × 10^k apart).
struct PlotScale {
    bool log = false;
    double lo = 0, hi = 1;             ///< the data domain (not log10)
    double pixelLo = 0, pixelHi = 100; ///< where lo and hi land (pixelHi < pixelLo for y)

    /// The pixel coordinate of v; on a log axis a value ≤ 0 lands on pixelLo.
    double operator()(double v) const;
    std::vector<double> ticks() const;
};

/// A scale for `values` (non-finite ones ignored) onto [pixelLo, pixelHi]: log when the
/// positive values span more than two decades (max / min > 100), else linear.
PlotScale makePlotScale(const std::vector<double>& values, double pixelLo, double pixelHi);

inline double PlotScale::operator()(double v) const {
    double t;
    if (log) {
        if (!(v > 0))
            return pixelLo;
        t = (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
    } else {
        t = (v - lo) / (hi - lo);
    }
    return pixelLo + t * (pixelHi - pixelLo);
}

inline std::vector<double> PlotScale::ticks() const {
    std::vector<double> out;
    if (log) {
        for (int e = int(std::lround(std::log10(lo))); e <= int(std::lround(std::log10(hi))); ++e)
            out.push_back(std::pow(10.0, e));
        return out;
    }
    const double step = (hi - lo) / 5.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(step)));
    double nice = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * magnitude >= step * 0.999) {
            nice = m * magnitude;
            break;
        }
    for (double v = std::ceil(lo / nice - 1e-9) * nice; v <= hi + nice * 1e-9; v += nice)
        out.push_back(std::abs(v) < nice * 1e-9 ? 0.0 : v);
    return out;
}

inline PlotScale makePlotScale(const std::vector<double>& values, double pixelLo, double pixelHi) {
    PlotScale s;
    s.pixelLo = pixelLo;
    s.pixelHi = pixelHi;
    double minAll = std::numeric_limits<double>::infinity(), maxAll = -minAll;
    double minPositive = std::numeric_limits<double>::infinity();
    for (double v : values) {
        if (!std::isfinite(v))
            continue;
        minAll = std::min(minAll, v);
        maxAll = std::max(maxAll, v);
        if (v > 0)
            minPositive = std::min(minPositive, v);
    }
    if (!std::isfinite(minAll)) {
        minAll = 0;
        maxAll = 1;
    }
    if (std::isfinite(minPositive) && maxAll / minPositive > 100.0) {
        s.log = true;
        s.lo = std::pow(10.0, std::floor(std::log10(minPositive)));
        s.hi = std::pow(10.0, std::ceil(std::log10(maxAll)));
        if (s.hi <= s.lo)
            s.hi = s.lo * 10;
        return s;
    }
    // Linear: from 0 when the values are all of one sign and near it, widened to nice ticks.
    double lo = minAll >= 0 && minAll < maxAll * 0.5 ? 0.0 : minAll;
    double hi = maxAll;
    if (hi <= lo) {
        const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
        lo = lo == 0 ? 0.0 : lo - pad;
        hi = hi + pad;
    }
    s.lo = lo;
    s.hi = hi;
    auto t = s.ticks();
    const double step = t.size() > 1 ? t[1] - t[0] : (hi - lo);
    s.lo = std::floor(lo / step + 1e-9) * step;
    s.hi = std::ceil(hi / step - 1e-9) * step;
    if (s.hi <= s.lo)
        s.hi = s.lo + step;
    return s;
}

} // namespace rf::cli
