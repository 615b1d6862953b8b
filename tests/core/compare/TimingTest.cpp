// The median's confidence interval on injected samples (seeded, no wall clock): it holds the
// true median at the stated rate for skewed and symmetric distributions; two identical
// variants are no measurable difference; separated ones are ordered.
#include "core/compare/Timing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace rf {
namespace {

TEST(Timing, OrderStatisticIntervalsOfSmallSamplesAreTheBinomialOnes) {
    // n = 5: even [min, max] covers the median only with 1 − 2/32 = 0.9375.
    TimeInterval five = medianInterval({5, 1, 4, 2, 3});
    EXPECT_EQ(five.median, 3);
    EXPECT_EQ(five.lo, 1);
    EXPECT_EQ(five.hi, 5);
    EXPECT_DOUBLE_EQ(five.confidence, 1.0 - 2.0 / 32.0);
    EXPECT_EQ(five.min, 1);
    // n = 6: [x(1), x(6)] covers 1 − 2/64 = 0.96875; [x(2), x(5)] only 1 − 14/64 = 0.78.
    TimeInterval six = medianInterval({6, 5, 4, 3, 2, 1});
    EXPECT_EQ(six.median, 3.5);
    EXPECT_EQ(six.lo, 1);
    EXPECT_EQ(six.hi, 6);
    EXPECT_DOUBLE_EQ(six.confidence, 1.0 - 2.0 / 64.0);
    // n = 20: the classic table gives ranks 6 and 15 (coverage 0.9586).
    std::vector<double> twenty;
    for (int i = 1; i <= 20; ++i)
        twenty.push_back(i);
    TimeInterval t = medianInterval(twenty);
    EXPECT_EQ(t.lo, 6);
    EXPECT_EQ(t.hi, 15);
    EXPECT_NEAR(t.confidence, 0.9586, 5e-5);
    EXPECT_EQ(medianInterval({}).runs, 0);
}

TEST(Timing, IntervalsHoldTheTrueMedianAtTheStatedRate) {
    std::mt19937_64 rng(20261223);
    struct Case {
        const char* name;
        std::function<double()> draw;
        double trueMedian;
    };
    std::lognormal_distribution<double> lognormal(std::log(10.0), 0.3); // median 10
    std::normal_distribution<double> normal(5.0, 0.5);                   // median 5
    std::exponential_distribution<double> exponential(1.0);             // median ln 2
    const std::vector<Case> cases = {
        {"lognormal", [&] { return lognormal(rng); }, 10.0},
        {"normal", [&] { return normal(rng); }, 5.0},
        {"exponential (skewed like timings)", [&] { return 1.0 + exponential(rng); },
         1.0 + std::log(2.0)},
    };
    for (const Case& c : cases)
        for (int n : {8, 15, 40}) {
            SCOPED_TRACE(std::string(c.name) + ", n = " + std::to_string(n));
            const int trials = 4000;
            int held = 0;
            double stated = 0;
            for (int trial = 0; trial < trials; ++trial) {
                std::vector<double> samples(static_cast<size_t>(n));
                for (double& s : samples)
                    s = c.draw();
                TimeInterval t = medianInterval(samples);
                stated = t.confidence;
                held += t.lo <= c.trueMedian && c.trueMedian <= t.hi;
            }
            const double rate = double(held) / trials;
            EXPECT_GE(stated, 0.95);
            // Binomial noise of 4000 trials: sd ≈ 0.0035.
            EXPECT_GE(rate, stated - 0.015);
            EXPECT_LE(rate, stated + 0.015);
        }
}

TEST(Timing, IdenticalVariantsAreNoMeasurableDifferenceAndSeparatedOnesAreOrdered) {
    std::mt19937_64 rng(7);
    std::lognormal_distribution<double> noise(0.0, 0.15); // ±15 % run-to-run, as on this machine
    auto sample = [&](double ms, int n) {
        std::vector<double> s(static_cast<size_t>(n));
        for (double& x : s)
            x = ms * noise(rng);
        return medianInterval(s);
    };
    int same = 0, ordered = 0, wrong = 0;
    const int trials = 2000;
    for (int trial = 0; trial < trials; ++trial) {
        same += compareTimes(sample(10.0, 20), sample(10.0, 20)) ==
                TimeOrder::NoMeasurableDifference;
        const TimeOrder o = compareTimes(sample(10.0, 20), sample(15.0, 20));
        ordered += o == TimeOrder::Faster;
        wrong += o == TimeOrder::Slower;
    }
    // Two 95 % intervals of the same median separate rarely (well under 5 % of the time).
    EXPECT_GE(double(same) / trials, 0.97);
    // 50 % apart with 15 % noise and 20 runs each: ordered nearly always, never reversed
    // (30 % apart they are ordered in about 91 % of trials: the rest say "no measurable
    // difference", never the wrong order).
    EXPECT_GE(double(ordered) / trials, 0.95);
    EXPECT_EQ(wrong, 0);
    EXPECT_STREQ(timeOrderName(TimeOrder::NoMeasurableDifference), "no measurable difference");
}

TEST(Timing, TheParetoFrontRestsOnlyOnSeparatedIntervals) {
    auto interval = [](double lo, double median, double hi) {
        TimeInterval t;
        t.lo = lo;
        t.median = median;
        t.hi = hi;
        t.runs = 20;
        return t;
    };
    const TimeInterval fast = interval(8, 9, 10), overlapping = interval(9.5, 10.3, 11),
                       slow = interval(12, 13, 14);
    // 8.9 ms against 10.3 ms with overlapping intervals: no measurable difference, so with
    // equal error neither dominates, and with less error the slower-looking one is on the
    // front too.
    EXPECT_EQ(compareTimes(fast, overlapping), TimeOrder::NoMeasurableDifference);
    EXPECT_FALSE(dominates(fast, 0.5, overlapping, 0.5));
    EXPECT_FALSE(dominates(overlapping, 0.5, fast, 0.5));
    EXPECT_FALSE(dominates(fast, 0.5, overlapping, 0.2));
    EXPECT_TRUE(dominates(overlapping, 0.2, fast, 0.5)); // as fast, measurably, and better
    // Separated: the faster one with no more error dominates; with more error neither does.
    EXPECT_EQ(compareTimes(fast, slow), TimeOrder::Faster);
    EXPECT_EQ(compareTimes(slow, fast), TimeOrder::Slower);
    EXPECT_TRUE(dominates(fast, 0.5, slow, 0.5));
    EXPECT_FALSE(dominates(fast, 0.6, slow, 0.5));
    EXPECT_FALSE(dominates(slow, 0.1, fast, 0.5));
}

} // namespace
} // namespace rf
