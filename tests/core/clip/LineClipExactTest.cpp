// The segment clippers at every magnitude: cut points against an exact rational reference
// (__int128) on integer segments scaled by 2^-1000 … 2^960, the distance from the input line
// in long double for real segments from 1e-30 to 1e30 and mixed, and finite results for
// endpoints up to DBL_MAX. The bounds tested are the ones LineClip.h states.
#include "core/clip/LineClip.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <random>
#include <sstream>
#include <string>

namespace rf {
namespace {

__extension__ typedef __int128 I128;
using LD = long double;

/// LineClip.h: relative error of a cut's free coordinate.
constexpr double kTol64 = 5 * 0x1p-53;
constexpr double kTol32 = 0x1p-24 + 0x1p-50;

enum class Algo { CohenSutherland, LiangBarsky };

struct Variant {
    Algo algo;
    Precision precision;
    std::string name() const {
        return std::string(algo == Algo::CohenSutherland ? "CohenSutherland" : "LiangBarsky") +
               (precision == Precision::Float32 ? "Float32" : "Float64");
    }
};

/// x rounded to float, through memory: GCC 12's SLP vectorizer (-O2 and up) drops the float
/// rounding of a pair of (double)(float) conversions it vectorizes.
double toFloat(double x) {
    volatile float f = float(x);
    return f;
}
Vec2 toFloat(const Vec2& p) { return {toFloat(p.x), toFloat(p.y)}; }

LineClip2D clip(const Variant& v, Vec2 a, Vec2 b, const ClipWindow2D& w) {
    return v.algo == Algo::CohenSutherland ? cohenSutherland2D(a, b, w, v.precision)
                                           : liangBarsky2D(a, b, w, v.precision);
}

/// A rational number n/d with d > 0.
struct Q {
    I128 n, d;
};
bool less(const Q& a, const Q& b) { return a.n * b.d < b.n * a.d; }

/// An integer segment and window (every value an exact integer in the working precision).
struct IntCase {
    I128 x0, y0, x1, y1, l, r, b, t;
};

/// Liang–Barsky in exact rational arithmetic, written independently of the library: the
/// visible interval [t0, t1] of P0 + t·(P1 − P0) in the window, with the boundaries it ends on.
struct ExactClip {
    bool visible = false;
    Q t0{0, 1}, t1{1, 1};
};

ExactClip exactClip(const IntCase& c) {
    const I128 d0[4] = {c.x0 - c.l, c.r - c.x0, c.y0 - c.b, c.t - c.y0};
    const I128 d1[4] = {c.x1 - c.l, c.r - c.x1, c.y1 - c.b, c.t - c.y1};
    ExactClip e;
    for (int k = 0; k < 4; ++k) {
        if (d0[k] < 0 && d1[k] < 0)
            return e;
        if (d0[k] < 0) { // entering at t = −d0 / (d1 − d0)
            const Q t{-d0[k], d1[k] - d0[k]};
            if (less(e.t0, t))
                e.t0 = t;
        } else if (d1[k] < 0) { // leaving at t = d0 / (d0 − d1)
            const Q t{d0[k], d0[k] - d1[k]};
            if (less(t, e.t1))
                e.t1 = t;
        }
    }
    e.visible = !less(e.t1, e.t0);
    return e;
}

/// Coordinate P0 + t·(P1 − P0) as a rational.
Q along(I128 a0, I128 a1, const Q& t) { return {a0 * t.d + t.n * (a1 - a0), t.d}; }

LD toLD(const Q& q) { return LD(q.n) / LD(q.d); }
bool equals(double v, const Q& q, double scale) {
    // v / scale == q.n / q.d exactly: v/scale is exact (a power of two), an integer iff the
    // comparison can be exact; compare in I128 when v/scale is an integer of < 2^100.
    const double u = v / scale;
    if (u != std::floor(u) || std::abs(u) >= 0x1p100)
        return false;
    return I128(u) * q.d == q.n;
}

/// Random integer exactly representable with `mantissa` bits, of up to `bits` bits.
I128 randomInt(std::mt19937_64& rng, int bits, int mantissa) {
    const int nb = int(rng() % uint64_t(bits + 1));
    const int m = std::min(nb, mantissa);
    const uint64_t v = m == 0 ? 0 : rng() >> (64 - m);
    const I128 r = I128(v) << (nb - m);
    return (rng() & 1) ? -r : r;
}

IntCase randomCase(std::mt19937_64& rng, int bits, int mantissa, int kind) {
    IntCase c{};
    auto window = [&] {
        c.l = randomInt(rng, 20, mantissa), c.r = randomInt(rng, 20, mantissa);
        c.b = randomInt(rng, 20, mantissa), c.t = randomInt(rng, 20, mantissa);
        if (c.l > c.r)
            std::swap(c.l, c.r);
        if (c.b > c.t)
            std::swap(c.b, c.t);
    };
    window();
    c.x0 = randomInt(rng, bits, mantissa), c.y0 = randomInt(rng, bits, mantissa);
    c.x1 = randomInt(rng, bits, mantissa), c.y1 = randomInt(rng, bits, mantissa);
    // Exactly representable in the working precision.
    auto fits = [&](I128 v) { return mantissa == 24 ? I128(float(v)) == v : I128(double(v)) == v; };
    switch (kind) {
    case 1: { // through a window corner exactly: P1 = C + m·(C − P0)
        const I128 cx = rng() & 1 ? c.l : c.r, cy = rng() & 1 ? c.b : c.t;
        c.x0 = cx + randomInt(rng, 12, mantissa), c.y0 = cy + randomInt(rng, 12, mantissa);
        const I128 m = 1 + I128(rng() % 1000);
        c.x1 = cx + m * (cx - c.x0), c.y1 = cy + m * (cy - c.y0);
        break;
    }
    case 2: { // missing a corner by one unit (the line one unit off the corner)
        const I128 cx = c.r, cy = c.t;
        c.x0 = cx - (1 + I128(rng() % 4096)), c.y0 = cy + (1 + I128(rng() % 4096));
        const I128 m = 1 + I128(rng() % 4096);
        c.x1 = cx + m * (cx - c.x0), c.y1 = cy + m * (cy - c.y0) + (rng() & 1 ? 1 : -1);
        break;
    }
    case 3: // along a boundary
        c.x0 = c.x1 = rng() & 1 ? c.l : c.r;
        break;
    case 4: // a long, nearly horizontal segment across the window
        c.x0 = -(I128(1) << (bits - 1));
        c.x1 = 3 * (I128(1) << (bits - 2));
        c.y0 = (c.b + c.t) / 2 + randomInt(rng, 8, mantissa);
        c.y1 = (c.b + c.t) / 2 + randomInt(rng, 8, mantissa);
        break;
    case 5: // an endpoint on a boundary
        c.x0 = c.l;
        break;
    default: break;
    }
    for (I128 v : {c.x0, c.y0, c.x1, c.y1})
        if (!fits(v))
            return randomCase(rng, bits, mantissa, 0);
    return c;
}

class LineClipExact : public ::testing::TestWithParam<Variant> {};

// Every cut coordinate is exactly the boundary, every free one within the stated relative
// error of the exact crossing, the visible/invisible decision exact, for integer segments of up
// to 60 bits (float32: 24) with 20-bit windows, scaled by powers of two across double's range
// (float32: 2^-100 … 2^100), including segments through a corner, a unit off a corner, along a
// boundary, across the window from ±2^59 and from an endpoint on a boundary.
TEST_P(LineClipExact, CutPointsAreTheExactCrossingsRoundedAtEveryMagnitude) {
    const Variant v = GetParam();
    const bool f32 = v.precision == Precision::Float32;
    const int mantissa = f32 ? 24 : 53;
    const int bits = f32 ? 24 : 60;
    const double tol = f32 ? kTol32 : kTol64;
    const std::vector<int> scales =
        f32 ? std::vector<int>{-100, -60, -30, 0, 30, 60, 100}
            : std::vector<int>{-1000, -300, -100, -50, 0, 50, 100, 300, 900, 960};
    std::mt19937_64 rng(f32 ? 24 : 53);
    double worst = 0;
    int visible = 0, cut = 0, corners = 0;
    for (int k : scales) {
        const double s = std::ldexp(1.0, k);
        for (int i = 0; i < 4000; ++i) {
            const int kind = i % 7;
            const IntCase c = randomCase(rng, bits, mantissa, kind);
            const Vec2 a(double(c.x0) * s, double(c.y0) * s), b(double(c.x1) * s, double(c.y1) * s);
            const ClipWindow2D w{double(c.l) * s, double(c.r) * s, double(c.b) * s,
                                 double(c.t) * s};
            const LineClip2D r = clip(v, a, b, w);
            const ExactClip e = exactClip(c);
            std::ostringstream where;
            where << v.name() << " scale 2^" << k << " case " << i << ": (" << a.x << ", " << a.y
                  << ") → (" << b.x << ", " << b.y << ")";
            ASSERT_EQ(r.visible(), e.visible) << where.str();
            if (!e.visible)
                continue;
            ++visible;
            corners += kind == 1;
            const struct {
                Vec2 p;
                double t;
                Q te;
            } ends[2] = {{r.p0, r.t0, e.t0}, {r.p1, r.t1, e.t1}};
            for (const auto& end : ends) {
                ASSERT_TRUE(insideWindow(end.p, w)) << where.str();
                const Q xe = along(c.x0, c.x1, end.te), ye = along(c.y0, c.y1, end.te);
                // Not cut, or cut where an endpoint lies on the boundary: that endpoint, as given.
                if (end.te.n == 0 || end.te.n == end.te.d) {
                    ASSERT_EQ(end.p, end.te.n == 0 ? a : b) << where.str();
                    continue;
                }
                ++cut;
                // The cut coordinate: on a boundary the exact point lies on, exactly.
                const bool xCut = (equals(end.p.x, {c.l, 1}, s) || equals(end.p.x, {c.r, 1}, s)) &&
                                  equals(end.p.x, xe, s);
                const bool yCut = (equals(end.p.y, {c.b, 1}, s) || equals(end.p.y, {c.t, 1}, s)) &&
                                  equals(end.p.y, ye, s);
                ASSERT_TRUE(xCut || yCut) << where.str() << ": no coordinate on the boundary";
                // Every coordinate within the relative error of the exact crossing.
                for (auto [got, exact] : {std::pair{end.p.x, xe}, std::pair{end.p.y, ye}}) {
                    const LD x = toLD(exact);
                    if (x == 0) {
                        ASSERT_EQ(got, 0.0) << where.str();
                        continue;
                    }
                    // A result in the subnormal range is rounded there: half the smallest
                    // subnormal more (2^-1075, or 2^-150 in float, in unscaled units).
                    const LD sub = std::ldexp(LD(1), f32 ? -150 : -1075) / LD(s);
                    const LD diff = std::abs(LD(got / s) - x);
                    if (diff > sub)
                        worst = std::max(worst, double(diff / std::abs(x)));
                    ASSERT_LE(diff, LD(tol) * std::abs(x) + sub)
                        << where.str() << ": got " << got / s << ", exact " << double(x);
                }
                const double te = double(toLD(end.te));
                ASSERT_LE(std::abs(end.t - te), kTol64 * te) << where.str();
            }
        }
    }
    EXPECT_GT(visible, 1000);
    EXPECT_GT(cut, 1000);
    EXPECT_GT(corners, 100);
    std::ostringstream err;
    err << worst / (f32 ? 0x1p-24 : 0x1p-53);
    RecordProperty("max_error_units", err.str());
}

// The brief's measure: the distance of each returned endpoint from the input line, in long
// double, for real segments scaled by 10^-30 … 10^30 (with a window scaled alike) and with
// mixed magnitudes (one endpoint, or one coordinate of each, scaled by up to 10^±30 more).
// Bound: 2^-50 of the endpoint's own largest coordinate (the stated relative error), plus
// 2^-58 of the largest magnitude M, which covers the long double evaluation of the distance
// (its differences round at 2^-64 of M).
TEST_P(LineClipExact, EndpointsLieOnTheInputLineFrom1eMinus30To1e30) {
    const Variant v = GetParam();
    const bool f32 = v.precision == Precision::Float32;
    const double unit = f32 ? 0x1p-23 : 0x1p-50;
    std::mt19937_64 rng(1030);
    std::uniform_real_distribution<double> u(-3, 3), e(-30, 30);
    int checked = 0;
    for (int p = -30; p <= 30; p += 5) {
        const double s = std::pow(10.0, p);
        for (int i = 0; i < 3000; ++i) {
            Vec2 a0(u(rng), u(rng)), b0(u(rng), u(rng));
            if (i % 3 == 1)
                a0 *= std::pow(10.0, e(rng));
            if (i % 3 == 2) {
                a0.x *= std::pow(10.0, e(rng));
                b0.y *= std::pow(10.0, e(rng));
            }
            a0 *= s;
            b0 *= s;
            // The float path clips the rounded inputs (skipped when they overflow float).
            if (f32 &&
                std::max({std::abs(a0.x), std::abs(a0.y), std::abs(b0.x), std::abs(b0.y)}) > 1e38)
                continue;
            const Vec2 a = f32 ? toFloat(a0) : a0, b = f32 ? toFloat(b0) : b0;
            const ClipWindow2D w{-1 * s, 2 * s, -0.5 * s, 1.5 * s};
            const ClipWindow2D wr =
                f32 ? ClipWindow2D{toFloat(w.l), toFloat(w.r), toFloat(w.b), toFloat(w.t)} : w;
            const LineClip2D r = clip(v, a, b, w);
            if (!r.visible())
                continue;
            const double M = std::max({std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y),
                                       std::abs(wr.r), std::abs(wr.t)});
            for (const Vec2& q : {r.p0, r.p1}) {
                ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
                ASSERT_TRUE(insideWindow(q, wr)) << v.name();
                const LD dx = LD(b.x) - LD(a.x), dy = LD(b.y) - LD(a.y);
                const LD cross = dx * (LD(q.y) - LD(a.y)) - dy * (LD(q.x) - LD(a.x));
                const LD len = std::sqrt(dx * dx + dy * dy);
                if (len == 0)
                    continue;
                const double dist = double(std::abs(cross) / len);
                const double bound = unit * std::max(std::abs(q.x), std::abs(q.y)) + 0x1p-58 * M;
                ASSERT_LE(dist, bound)
                    << v.name() << " 1e" << p << " case " << i << std::hexfloat << " a " << a.x
                    << " " << a.y << " b " << b.x << " " << b.y << " q " << q.x << " " << q.y
                    << " p0 " << r.p0.x << " " << r.p0.y << " p1 " << r.p1.x << " " << r.p1.y;
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 20000);
}

// Endpoints anywhere up to ±DBL_MAX (float32: ±FLT_MAX), window bounds up to half of it: no
// overflow, the result finite and inside, the cut coordinate on the boundary.
TEST_P(LineClipExact, NoOverflowUpToTheLargestFiniteValue) {
    const Variant v = GetParam();
    const double big = v.precision == Precision::Float32 ? double(FLT_MAX) : DBL_MAX;
    const ClipWindow2D w{-big / 2, big / 4, -big / 4, big / 2};
    const Vec2 cases[][2] = {{{-big, -big}, {big, big}},
                             {{-big, big}, {big, -big}},
                             {{-big, 0}, {big, 1}},
                             {{big / 4, -big}, {-big / 4, big}},
                             {{-big, -big / 4 * 3}, {big, big / 4 * 3}}};
    for (const auto& c : cases) {
        const LineClip2D r = clip(v, c[0], c[1], w);
        ASSERT_TRUE(r.visible()) << v.name();
        for (const Vec2& q : {r.p0, r.p1}) {
            EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y)) << v.name();
            EXPECT_TRUE(insideWindow(q, w)) << v.name();
            EXPECT_TRUE(q.x == w.l || q.x == w.r || q.y == w.b || q.y == w.t) << v.name();
        }
        EXPECT_TRUE(std::isfinite(r.t0) && std::isfinite(r.t1));
    }
    // The diagonal of a square window through its corners: exactly the corners.
    const ClipWindow2D sq{-big / 4, big / 4, -big / 4, big / 4};
    const LineClip2D d = clip(v, {-big, -big}, {big, big}, sq);
    EXPECT_EQ(d.p0, Vec2(-big / 4, -big / 4));
    EXPECT_EQ(d.p1, Vec2(big / 4, big / 4));
}

std::vector<Variant> variants() {
    return {{Algo::CohenSutherland, Precision::Float64},
            {Algo::LiangBarsky, Precision::Float64},
            {Algo::CohenSutherland, Precision::Float32},
            {Algo::LiangBarsky, Precision::Float32}};
}

INSTANTIATE_TEST_SUITE_P(All, LineClipExact, ::testing::ValuesIn(variants()),
                         [](const ::testing::TestParamInfo<Variant>& p) { return p.param.name(); });

// Point clipping is comparisons only, exact at every magnitude: on the boundary is inside,
// the next double outside is outside.
TEST(PointClipExact, BoundaryAtEveryMagnitude) {
    for (double s : {0x1p-1070, 1e-300, 1e-30, 1.0, 1e30, 1e300, DBL_MAX / 2}) {
        const ClipWindow2D w{-s, s, -s, s};
        EXPECT_TRUE(insideWindow({s, -s}, w)) << s;
        EXPECT_FALSE(insideWindow({std::nextafter(s, DBL_MAX), 0}, w)) << s;
        EXPECT_FALSE(insideWindow({0, std::nextafter(-s, -DBL_MAX)}, w)) << s;
    }
}

} // namespace
} // namespace rf
