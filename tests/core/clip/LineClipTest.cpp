// Segment clippers (Cohen–Sutherland, Liang–Barsky) in 2-D, 3-D and clip space against the
// lecture's examples, invariants and a long double reference, float32 and float64.
#include "core/clip/LineClip.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace rf {
namespace {

const ClipWindow2D kLectureWindow{0.0, 10.0, 0.0, 10.0};

TEST(CohenSutherland2D, LectureExampleOrderLRBT) {
    // The lecture's example: a segment from a 1010 point to a 0101 point. Edges are visited in
    // the order l, r, b, t: left turns 0101 into 0100, right turns 1010 into 0000, bottom turns
    // 0100 into 0000 — every AND along the way is 0000, and the end is "both 0000: accepted".
    const Vec2 a(12, 11), b(-2, -6);
    const std::vector<OutcodePair> steps = cohenSutherland2DSteps(a, b, kLectureWindow);
    ASSERT_EQ(steps.size(), 4u);
    const char* expected[4][2] = {
        {"1010", "0101"}, {"1010", "0100"}, {"0000", "0100"}, {"0000", "0000"}};
    for (size_t i = 0; i < steps.size(); ++i) {
        EXPECT_EQ(outcodeString(steps[i].c0, 4), expected[i][0]) << "step " << i;
        EXPECT_EQ(outcodeString(steps[i].c1, 4), expected[i][1]) << "step " << i;
        EXPECT_EQ(steps[i].c0 & steps[i].c1, 0u);
    }
    const LineClip2D r = cohenSutherland2D(a, b, kLectureWindow);
    EXPECT_EQ(r.outcome, ClipOutcome::Clipped);
    // The line through (12, 11) and (−2, −6): y − 11 = 17/14·(x − 12).
    EXPECT_EQ(r.p0.x, 10.0);
    EXPECT_NEAR(r.p0.y, 11.0 - 2.0 * 17.0 / 14.0, 1e-14);
    EXPECT_EQ(r.p1.y, 0.0);
    EXPECT_NEAR(r.p1.x, -2.0 + 6.0 * 14.0 / 17.0, 1e-14);
    EXPECT_NEAR(r.t0, 2.0 / 14.0, 1e-15);
    EXPECT_NEAR(r.t1, 1.0 - 6.0 / 17.0, 1e-15);
}

TEST(CohenSutherland2D, TrivialCases) {
    const LineClip2D in = cohenSutherland2D({1, 1}, {9, 9}, kLectureWindow);
    EXPECT_EQ(in.outcome, ClipOutcome::TrivialAccept);
    EXPECT_EQ(in.p0, Vec2(1, 1));
    EXPECT_EQ(in.p1, Vec2(9, 9));
    EXPECT_EQ(in.t0, 0.0);
    EXPECT_EQ(in.t1, 1.0);
    // Both above (1000 AND 1010 ≠ 0).
    EXPECT_EQ(cohenSutherland2D({5, 11}, {12, 12}, kLectureWindow).outcome,
              ClipOutcome::TrivialReject);
    // Both outside, AND = 0, but the segment misses the window: rejected after subdivision.
    // (−2, 9) is 0001, (1, 12) is 1000; the line y = x + 11 passes above the corner (0, 10).
    const LineClip2D miss = cohenSutherland2D({-2, 9}, {1, 12}, kLectureWindow);
    EXPECT_EQ(miss.outcome, ClipOutcome::Rejected);
    EXPECT_FALSE(miss.visible());
    EXPECT_EQ(liangBarsky2D({-2, 9}, {1, 12}, kLectureWindow).outcome, ClipOutcome::Rejected);
}

TEST(LineClip3D, LectureNearFarExample) {
    // The lecture's P0P1 against the camera box near z = −1, far z = −2: the far cut is at
    // t = 0.75 (x = 1.375), the near cut at t = 0.25 (x = 1.125).
    const ClipBox3D box{-10, 10, -10, 10, -1, -2};
    const Vec3 p0(1.0, 0.0, -0.5), p1(1.5, 0.0, -2.5);
    for (const LineClip3D& r : {cohenSutherland3D(p0, p1, box), liangBarsky3D(p0, p1, box)}) {
        EXPECT_EQ(r.outcome, ClipOutcome::Clipped);
        EXPECT_EQ(r.t0, 0.25);
        EXPECT_EQ(r.t1, 0.75);
        EXPECT_EQ(r.p0, Vec3(1.125, 0.0, -1.0));
        EXPECT_EQ(r.p1, Vec3(1.375, 0.0, -2.0));
    }
}

// ---- every variant against a long double reference -------------------------------------

enum class Region { Window2D, Box3D, Homogeneous };
enum class Algo { CohenSutherland, LiangBarsky };

struct LineVariant {
    Region region;
    Algo algo;
    Precision precision;
    std::string name() const {
        const char* r = region == Region::Window2D ? "Window2D"
                        : region == Region::Box3D  ? "Box3D"
                                                   : "Homogeneous";
        return std::string(r) +
               (algo == Algo::CohenSutherland ? "CohenSutherland" : "LiangBarsky") +
               (precision == Precision::Float32 ? "Float32" : "Float64");
    }
};

// Bounds that are exact in float, so both paths clip against the same region.
const ClipWindow2D kWindow{-1.0, 2.0, -0.5, 1.5};
const ClipBox3D kBox{-1.0, 2.0, -0.5, 1.5, -1.0, -3.0};

int dims(Region r) { return r == Region::Window2D ? 2 : r == Region::Box3D ? 3 : 4; }

/// A clipper's answer with every point widened to Vec4 (unused coordinates 0).
struct AnyClip {
    ClipOutcome outcome;
    Vec4 p0, p1;
    double t0, t1;
    bool visible() const {
        return outcome == ClipOutcome::TrivialAccept || outcome == ClipOutcome::Clipped;
    }
};

AnyClip runClip(const LineVariant& v, const Vec4& a, const Vec4& b) {
    const bool cs = v.algo == Algo::CohenSutherland;
    switch (v.region) {
    case Region::Window2D: {
        const LineClip2D r = cs ? cohenSutherland2D(Vec2(a), Vec2(b), kWindow, v.precision)
                                : liangBarsky2D(Vec2(a), Vec2(b), kWindow, v.precision);
        return {r.outcome, Vec4(r.p0, 0, 0), Vec4(r.p1, 0, 0), r.t0, r.t1};
    }
    case Region::Box3D: {
        const LineClip3D r = cs ? cohenSutherland3D(Vec3(a), Vec3(b), kBox, v.precision)
                                : liangBarsky3D(Vec3(a), Vec3(b), kBox, v.precision);
        return {r.outcome, Vec4(r.p0, 0), Vec4(r.p1, 0), r.t0, r.t1};
    }
    case Region::Homogeneous: {
        const LineClipHomogeneous r =
            cs ? cohenSutherlandClip(a, b, v.precision) : liangBarskyClip(a, b, v.precision);
        return {r.outcome, r.p0, r.p1, r.t0, r.t1};
    }
    }
    return {};
}

using LD = long double;
using LD4 = std::array<LD, 4>;

/// Inside distances of the region in long double, written independently of the library.
std::vector<LD> distancesLD(Region region, const LD4& p) {
    const LD x = p[0], y = p[1], z = p[2], w = p[3];
    switch (region) {
    case Region::Window2D:
        return {x - LD(kWindow.l), LD(kWindow.r) - x, y - LD(kWindow.b), LD(kWindow.t) - y};
    case Region::Box3D:
        // near z = −1, far z = −3: inside −3 ≤ z ≤ −1.
        return {x - LD(kBox.l), LD(kBox.r) - x, y - LD(kBox.b),
                LD(kBox.t) - y, LD(kBox.n) - z, z - LD(kBox.f)};
    case Region::Homogeneous:
        return {w + x, w - x, w + y, w - y, w + z, w - z, w - LD(kDefaultWEpsilon)};
    }
    return {};
}

struct Reference {
    LD t0 = 0, t1 = 1;
    LD4 p0{}, p1{};
    bool visible() const { return t0 <= t1; }
};

/// Liang–Barsky in long double: t0 = max entering crossing, t1 = min leaving crossing.
Reference referenceClip(Region region, const Vec4& a, const Vec4& b) {
    const LD4 A{a.x, a.y, a.z, a.w}, B{b.x, b.y, b.z, b.w};
    const std::vector<LD> da = distancesLD(region, A), db = distancesLD(region, B);
    Reference ref;
    for (size_t k = 0; k < da.size(); ++k) {
        if (da[k] < 0 && db[k] < 0) {
            ref.t0 = 1, ref.t1 = 0;
            return ref;
        }
        if (da[k] < 0)
            ref.t0 = std::max(ref.t0, da[k] / (da[k] - db[k]));
        else if (db[k] < 0)
            ref.t1 = std::min(ref.t1, da[k] / (da[k] - db[k]));
    }
    for (int i = 0; i < 4; ++i) {
        ref.p0[size_t(i)] = (1 - ref.t0) * A[size_t(i)] + ref.t0 * B[size_t(i)];
        ref.p1[size_t(i)] = (1 - ref.t1) * A[size_t(i)] + ref.t1 * B[size_t(i)];
    }
    return ref;
}

/// Strictly inside the region (in double): the clippers snap and clamp, so no tolerance.
bool insideRegion(Region region, const Vec4& p) {
    switch (region) {
    case Region::Window2D: return insideWindow(Vec2(p), kWindow);
    case Region::Box3D: return insideBox(Vec3(p), kBox);
    case Region::Homogeneous: return insideClipVolume(p) && p.w >= kDefaultWEpsilon;
    }
    return false;
}

Vec4 roundToFloat(const Vec4& p) { return Vec4(Vec4f(p)); }

Vec4 randomPoint(std::mt19937_64& rng, Region region, double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    Vec4 p(u(rng), u(rng), u(rng), u(rng));
    if (region == Region::Window2D)
        p.z = p.w = 0;
    if (region == Region::Box3D)
        p.z = std::uniform_real_distribution<double>(-4.0, 0.0)(rng), p.w = 0;
    if (region == Region::Homogeneous)
        p.w = std::uniform_real_distribution<double>(-1.0, 3.0)(rng);
    return p;
}

/// Snaps some coordinates of p onto a boundary value so segments touch, start on, or run
/// along the region's faces.
Vec4 onBoundary(std::mt19937_64& rng, Region region, Vec4 p) {
    std::uniform_int_distribution<int> pick(0, 3);
    const int axis = pick(rng) % dims(region == Region::Homogeneous ? Region::Box3D : region);
    const bool high = pick(rng) % 2 == 0;
    if (region == Region::Window2D)
        p[axis] = axis == 0 ? (high ? kWindow.r : kWindow.l) : (high ? kWindow.t : kWindow.b);
    else if (region == Region::Box3D)
        p[axis] = axis == 0   ? (high ? kBox.r : kBox.l)
                  : axis == 1 ? (high ? kBox.t : kBox.b)
                              : (high ? kBox.n : kBox.f);
    else
        p[axis] = high ? p.w : -p.w;
    return p;
}

class LineClipVariant : public ::testing::TestWithParam<LineVariant> {};

TEST_P(LineClipVariant, MatchesLongDoubleReference) {
    const LineVariant v = GetParam();
    const bool f32 = v.precision == Precision::Float32;
    // Error bound relative to the segment's extent: the cut point moves along the segment by
    // |Δt|·|P1 − P0|, and Δt is a few roundings of t = d0 / (d0 − d1) (d is one subtraction).
    const double tol = f32 ? 1e-6 : 2e-15;
    std::mt19937_64 rng(20240611);
    double maxErr = 0;
    int visibleCount = 0, clippedCount = 0;
    for (int i = 0; i < 6000; ++i) {
        Vec4 a = randomPoint(rng, v.region, -3, 3), b = randomPoint(rng, v.region, -3, 3);
        if (i % 4 == 1)
            a = onBoundary(rng, v.region, a);
        if (i % 8 == 3)
            b = onBoundary(rng, v.region, onBoundary(rng, v.region, b));
        if (i % 16 == 5) { // along a face: both endpoints on the same boundary
            a = onBoundary(rng, v.region, a);
            b = onBoundary(rng, v.region, randomPoint(rng, v.region, -3, 3));
        }
        if (f32)
            a = roundToFloat(a), b = roundToFloat(b);
        const AnyClip r = runClip(v, a, b);
        const Reference ref = referenceClip(v.region, a, b);
        const Vec4 d = b - a;
        const double scale =
            std::max({1.0, std::abs(d.x), std::abs(d.y), std::abs(d.z), std::abs(d.w)});
        // Visible length (negative: gap) in units of the segment extent.
        const double margin = double(ref.t1 - ref.t0);
        if (margin > 10 * tol) {
            ASSERT_TRUE(r.visible()) << v.name() << " case " << i;
        } else if (margin < -10 * tol) {
            ASSERT_FALSE(r.visible()) << v.name() << " case " << i;
        }
        if (!r.visible() || !ref.visible())
            continue;
        ++visibleCount;
        clippedCount += r.outcome == ClipOutcome::Clipped;
        for (int k = 0; k < 4; ++k) {
            maxErr = std::max(maxErr, double(std::abs(LD(r.p0[k]) - ref.p0[size_t(k)])) / scale);
            maxErr = std::max(maxErr, double(std::abs(LD(r.p1[k]) - ref.p1[size_t(k)])) / scale);
        }
        ASSERT_TRUE(insideRegion(v.region, r.p0)) << v.name() << " case " << i;
        ASSERT_TRUE(insideRegion(v.region, r.p1)) << v.name() << " case " << i;
        ASSERT_LE(0.0, r.t0);
        ASSERT_LE(r.t0, r.t1 + tol);
        ASSERT_LE(r.t1, 1.0);
    }
    EXPECT_LE(maxErr, tol) << v.name();
    EXPECT_GT(visibleCount, 1000);
    EXPECT_GT(clippedCount, 500);
    std::ostringstream err;
    err << maxErr;
    RecordProperty("max_relative_error", err.str());
}

TEST_P(LineClipVariant, TrivialAcceptIsUnchangedAndTrivialRejectIsEmpty) {
    const LineVariant v = GetParam();
    std::mt19937_64 rng(7);
    for (int i = 0; i < 2000; ++i) {
        // Inside: convex combinations of the region's corners (the box in 2-D/3-D; points with
        // |x|,|y|,|z| ≤ w in clip space).
        std::uniform_real_distribution<double> u(0.0, 1.0);
        auto inside = [&]() {
            if (v.region == Region::Window2D)
                return Vec4(kWindow.l + u(rng) * (kWindow.r - kWindow.l),
                            kWindow.b + u(rng) * (kWindow.t - kWindow.b), 0, 0);
            if (v.region == Region::Box3D)
                return Vec4(kBox.l + u(rng) * (kBox.r - kBox.l),
                            kBox.b + u(rng) * (kBox.t - kBox.b),
                            kBox.f + u(rng) * (kBox.n - kBox.f), 0);
            const double w = 0.1 + 3 * u(rng);
            return Vec4((2 * u(rng) - 1) * w, (2 * u(rng) - 1) * w, (2 * u(rng) - 1) * w, w);
        };
        Vec4 a = inside(), b = inside();
        if (v.precision == Precision::Float32)
            a = roundToFloat(a), b = roundToFloat(b);
        const AnyClip r = runClip(v, a, b);
        ASSERT_EQ(r.outcome, ClipOutcome::TrivialAccept) << v.name() << " case " << i;
        ASSERT_EQ(r.p0, a);
        ASSERT_EQ(r.p1, b);
        // Outside: both endpoints beyond the same face (x above the right bound).
        Vec4 c = a, e = b;
        if (v.region == Region::Homogeneous)
            c.x = c.w * 1.5 + 0.1, e.x = e.w * 2 + 1;
        else
            c.x = kWindow.r + 0.5, e.x = kWindow.r + 3;
        const AnyClip o = runClip(v, c, e);
        ASSERT_EQ(o.outcome, ClipOutcome::TrivialReject) << v.name() << " case " << i;
        ASSERT_FALSE(o.visible());
    }
}

TEST_P(LineClipVariant, HardCases) {
    const LineVariant v = GetParam();
    const Region reg = v.region;
    // The region's right face x = r (clip space: x = w at w = 1).
    const double r = reg == Region::Homogeneous ? 1.0 : kWindow.r;
    const double yMid = reg == Region::Homogeneous ? 0.25 : 0.5;
    const double zMid = reg == Region::Box3D ? -2.0 : 0.0;
    const double w = reg == Region::Homogeneous ? 1.0 : 0.0;
    // Endpoint on the boundary, the other outside: a single visible point, exactly the endpoint.
    {
        const Vec4 a(r, yMid, zMid, w), b(r + 1, yMid + 0.25, zMid, w);
        const AnyClip c = runClip(v, a, b);
        ASSERT_TRUE(c.visible()) << v.name();
        EXPECT_EQ(c.p0, a);
        EXPECT_EQ(c.p1, a);
        EXPECT_EQ(c.t0, 0.0);
        EXPECT_EQ(c.t1, 0.0);
    }
    // Along the boundary: the segment lies in x = r and crosses the bottom and top faces.
    {
        const double b = reg == Region::Homogeneous ? -1.0 : kWindow.b;
        const double t = reg == Region::Homogeneous ? 1.0 : kWindow.t;
        const Vec4 a(r, b - 1, zMid, w), e(r, t + 1, zMid, w);
        const AnyClip c = runClip(v, a, e);
        ASSERT_TRUE(c.visible()) << v.name();
        EXPECT_EQ(c.p0, Vec4(r, b, zMid, w));
        EXPECT_EQ(c.p1, Vec4(r, t, zMid, w));
    }
    // Nearly parallel to the top face, crossing it in the middle of the window.
    {
        const double t = reg == Region::Homogeneous ? 1.0 : kWindow.t;
        const double xm = reg == Region::Homogeneous ? 0.0 : 0.5;
        // Offsets exact in the working precision: the crossing is exactly at t = 0.5.
        const double eps = std::ldexp(1.0, v.precision == Precision::Float32 ? -20 : -30);
        const Vec4 a(xm - 1, t - eps, zMid, w), e(xm + 1, t + eps, zMid, w);
        const AnyClip c = runClip(v, a, e);
        ASSERT_TRUE(c.visible()) << v.name();
        EXPECT_EQ(c.p1.x, xm);
        EXPECT_EQ(c.p1.y, t);
        EXPECT_EQ(c.t1, 0.5);
    }
    // Huge coordinates: finite, inside, and the snapped coordinates exact.
    {
        const Vec4 a(-1e30, yMid, zMid, w), e(1e30, yMid, zMid, w);
        const AnyClip c = runClip(v, a, e);
        ASSERT_TRUE(c.visible()) << v.name();
        const double l = reg == Region::Homogeneous ? -1.0 : kWindow.l;
        EXPECT_EQ(c.p0.x, l);
        EXPECT_EQ(c.p1.x, r);
        EXPECT_EQ(c.p0.y, yMid);
        EXPECT_EQ(c.p1.y, yMid);
        EXPECT_TRUE(std::isfinite(c.t0) && std::isfinite(c.t1));
        // A slanted 1e30 segment through the region: only its extent bounds the error.
        const Vec4 f(-1e30, -1e30, zMid, w), g(1e30, 1e30, zMid, w);
        const AnyClip s = runClip(v, f, g);
        ASSERT_TRUE(s.visible()) << v.name();
        EXPECT_TRUE(insideRegion(reg, s.p0) && insideRegion(reg, s.p1));
        EXPECT_NEAR(s.t0, 0.5, 1e-6);
        EXPECT_NEAR(s.t1, 0.5, 1e-6);
    }
    // Degenerate segment (a point) outside and inside.
    {
        const Vec4 in(0.5 * r, yMid, zMid, w), out(r + 1, yMid, zMid, w);
        EXPECT_EQ(runClip(v, in, in).outcome, ClipOutcome::TrivialAccept);
        EXPECT_FALSE(runClip(v, out, out).visible());
    }
    // NaN and inf endpoints: InputError naming the coordinate.
    const double bad[2] = {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()};
    for (double x : bad) {
        try {
            runClip(v, Vec4(0, x, zMid, w), Vec4(0, 0, zMid, w));
            ADD_FAILURE() << v.name() << ": no InputError";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("p0.y"), std::string::npos) << e.what();
        }
        EXPECT_THROW(runClip(v, Vec4(0, 0, zMid, w), Vec4(x, 0, zMid, w)), InputError);
    }
    if (v.precision == Precision::Float32) {
        EXPECT_THROW(runClip(v, Vec4(1e39, 0, zMid, w), Vec4(0, 0, zMid, w)), InputError);
    }
}

std::vector<LineVariant> allLineVariants() {
    std::vector<LineVariant> out;
    for (Region r : {Region::Window2D, Region::Box3D, Region::Homogeneous})
        for (Algo a : {Algo::CohenSutherland, Algo::LiangBarsky})
            for (Precision p : {Precision::Float64, Precision::Float32})
                out.push_back({r, a, p});
    return out;
}

INSTANTIATE_TEST_SUITE_P(All, LineClipVariant, ::testing::ValuesIn(allLineVariants()),
                         [](const ::testing::TestParamInfo<LineVariant>& p) {
                             return p.param.name();
                         });

TEST(LineClipHomogeneous, BehindTheEyeAndThroughW0) {
    // Both endpoints behind the eye (w < 0): nothing survives.
    EXPECT_FALSE(cohenSutherlandClip({0, 0, 0, -1}, {0.5, 0, 0, -2}).visible());
    EXPECT_FALSE(liangBarskyClip({0, 0, 0, -1}, {0.5, 0, 0, -2}).visible());
    // From inside to behind the eye: the visible part ends where w + z = 0 (near), before w = 0;
    // the divide never sees w ≤ 0.
    for (const LineClipHomogeneous& r : {cohenSutherlandClip({0, 0, 0.5, 1}, {0, 0, -3, -1}),
                                         liangBarskyClip({0, 0, 0.5, 1}, {0, 0, -3, -1})}) {
        ASSERT_TRUE(r.visible());
        EXPECT_EQ(r.p0, Vec4(0, 0, 0.5, 1));
        EXPECT_GT(r.p1.w, 0.0);
        EXPECT_EQ(r.p1.z, -r.p1.w);
        EXPECT_NEAR(r.t1, 3.0 / 11.0, 1e-16); // w + z = 1.5 − 5.5·t = 0
        EXPECT_NEAR(r.p1.w, 5.0 / 11.0, 1e-15);
    }
    // A vertex at w within 1e-7 of 0 (x = y = z = 0 there): the w ≥ ε plane keeps the divide
    // finite and the rest of the segment is kept.
    const LineClipHomogeneous r = liangBarskyClip({0, 0, 0, 1}, {0, 0, 0, 1e-8});
    EXPECT_EQ(r.outcome, ClipOutcome::TrivialAccept);
    const LineClipHomogeneous z = cohenSutherlandClip({0, 0, 0, 1}, {0, 0, 0, 0});
    ASSERT_TRUE(z.visible());
    EXPECT_EQ(z.p1.w, kDefaultWEpsilon);
    EXPECT_TRUE(std::isfinite(z.p1.x / z.p1.w));
}

} // namespace
} // namespace rf
