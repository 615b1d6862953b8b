#include "core/compare/Timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rf {

double TimeInterval::relativeHalfWidth() const {
    return median > 0 ? (hi - lo) / 2 / median : 0.0;
}

std::string TimeInterval::str() const {
    char text[96];
    std::snprintf(text, sizeof text, "%.3g ms [%.3g, %.3g]", median, lo, hi);
    return text;
}

namespace {

/// P(B ≤ k) for B ~ Binomial(n, ½), summed in logs (n up to thousands).
double binomialCdfHalf(int n, int k) {
    if (k < 0)
        return 0.0;
    if (k >= n)
        return 1.0;
    double sum = 0.0;
    const double logHalfN = double(n) * std::log(0.5);
    for (int i = 0; i <= k; ++i)
        sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                        logHalfN);
    return std::min(1.0, sum);
}

} // namespace

TimeInterval medianInterval(std::vector<double> samples, double confidence) {
    TimeInterval t;
    const int n = int(samples.size());
    t.runs = n;
    if (n == 0)
        return t;
    std::sort(samples.begin(), samples.end());
    t.min = samples.front();
    t.median = n % 2 ? samples[size_t(n / 2)]
                     : 0.5 * (samples[size_t(n / 2 - 1)] + samples[size_t(n / 2)]);
    // Coverage of [x(j), x(n+1−j)] is 1 − 2·P(B ≤ j − 1); it falls as j grows.
    int j = 1;
    while (j + 1 <= n / 2 && 1.0 - 2.0 * binomialCdfHalf(n, j) >= confidence)
        ++j;
    t.confidence = std::max(0.0, 1.0 - 2.0 * binomialCdfHalf(n, j - 1));
    t.lo = samples[size_t(j - 1)];
    t.hi = samples[size_t(n - j)];
    return t;
}

TimeOrder compareTimes(const TimeInterval& a, const TimeInterval& b) {
    if (a.hi < b.lo)
        return TimeOrder::Faster;
    if (b.hi < a.lo)
        return TimeOrder::Slower;
    return TimeOrder::NoMeasurableDifference;
}

bool dominates(const TimeInterval& qTime, double qError, const TimeInterval& pTime,
               double pError) {
    const TimeOrder t = compareTimes(qTime, pTime);
    return t != TimeOrder::Slower && qError <= pError &&
           (t == TimeOrder::Faster || qError < pError);
}

const char* timeOrderName(TimeOrder order) {
    switch (order) {
    case TimeOrder::Faster: return "faster";
    case TimeOrder::Slower: return "slower";
    default: return "no measurable difference";
    }
}

} // namespace rf
