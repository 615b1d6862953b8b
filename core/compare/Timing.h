// Timing that holds up: the median of repeated runs with a distribution-free confidence
// interval, and the verdict "faster", "slower" or "no measurable difference" between two.
#pragma once

#include <string>
#include <vector>

namespace rf {

/// @brief The median of a variant's run times and a confidence interval for it.
struct TimeInterval {
    double median = 0;
    double lo = 0, hi = 0;   ///< the interval [x(j), x(n+1−j)] of the sorted samples
    double min = 0;          ///< the fastest run
    int runs = 0;            ///< samples it is made from
    double confidence = 0;   ///< the interval's coverage of the true median (≤ asked for
                             ///< only when there are too few samples: 5 give at most 0.9375)
    /// Half the interval's width relative to the median (0 when the median is 0).
    double relativeHalfWidth() const;
    /// "4.12 ms [3.98, 4.30]".
    std::string str() const;
};

/// The sample median and the order-statistic interval for the population median: with the
/// samples sorted, [x(j), x(n+1−j)] for the largest j whose coverage
/// P(j ≤ B ≤ n−j), B ~ Binomial(n, ½), is at least `confidence` (for any continuous
/// distribution, with no assumption of normality); when even j = 1 falls short, [min, max]
/// and the coverage it has. No samples: all zero.
TimeInterval medianInterval(std::vector<double> samples, double confidence = 0.95);

enum class TimeOrder { Faster, Slower, NoMeasurableDifference };

/// `a` against `b`: faster only when a's interval lies wholly below b's (a.hi < b.lo), slower
/// when wholly above; overlapping intervals are no measurable difference.
TimeOrder compareTimes(const TimeInterval& a, const TimeInterval& b);

const char* timeOrderName(TimeOrder order); ///< "faster", "slower", "no measurable difference"

/// Pareto dominance with measured times: q (time, error) dominates p when q is not slower
/// (faster, or no measurable difference) and has no more error, and is better in one of the
/// two: faster, or with less error. Overlapping times with equal error dominate neither way.
bool dominates(const TimeInterval& qTime, double qError, const TimeInterval& pTime,
               double pError);

} // namespace rf
