// Line rasterization: DDA (incremental and closed form) and Bresenham in every octant, the tie
// convention, depth interpolation, special segments and bad input.
#include "core/raster/Lines.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <ostream>
#include <string>
#include <vector>

namespace rf {
namespace {

/// The window point at the centre of pixel (x, y) (pixel (i, j) covers [i, i+1) × [j, j+1)):
/// the lecture's examples, whose pixel centres are the integers, shifted by a half.
Vec3 centre(double x, double y, double depth = 0.0) { return Vec3(x + 0.5, y + 0.5, depth); }

} // namespace

void PrintTo(const LinePixel& p, std::ostream* os) {
    *os << "(" << p.x << ", " << p.y << ", " << p.depth << ")";
}

namespace {

std::vector<int> ys(const std::vector<LinePixel>& px) {
    std::vector<int> out;
    for (const LinePixel& p : px)
        out.push_back(p.y);
    return out;
}

TEST(RasterLine, SlopeThreeEighthsWithOneTie) {
    // y = 3x/8: 0, .375, .75, 1.125, 1.5 (tie), 1.875, 2.25, 2.625, 3.
    const Vec3 a = centre(0, 0, 0), b = centre(8, 3, 1);
    const std::vector<int> dda{0, 0, 1, 1, 2, 2, 2, 3, 3};  // floor(y + 0.5): the tie goes up
    const std::vector<int> bres{0, 0, 1, 1, 1, 2, 2, 3, 3}; // D = 0 → E: the tie stays
    EXPECT_EQ(ys(rasterLineDDA(a, b, DdaMinor::ClosedForm)), dda);
    EXPECT_EQ(ys(rasterLineDDA(a, b, DdaMinor::Incremental)), dda); // m = 0.375 is exact
    EXPECT_EQ(ys(rasterLineBresenham(a, b)), bres);
    EXPECT_TRUE(isTieColumn(a, b, 4));
    EXPECT_FALSE(isTieColumn(a, b, 3));
    EXPECT_EQ(countTieColumns(a, b), 1);
    EXPECT_EQ(countDdaBresenhamDifferences(a, b), 1);
    // Going down instead (minor decreasing along x): both keep the pixel nearer the start.
    const Vec3 c = centre(0, 3, 0), d = centre(8, 0, 1);
    EXPECT_EQ(ys(rasterLineDDA(c, d, DdaMinor::ClosedForm)), ys(rasterLineBresenham(c, d)));
    EXPECT_EQ(countDdaBresenhamDifferences(c, d), 0);
    // Reversing the endpoints reverses the pixel list; the pixel set is the same.
    std::vector<LinePixel> rev = rasterLineBresenham(b, a);
    std::reverse(rev.begin(), rev.end());
    EXPECT_EQ(ys(rev), bres);
}

TEST(RasterLine, DepthAlongTheMajorAxis) {
    const std::vector<LinePixel> px = rasterLineBresenham(centre(2, 1, 0.25), centre(10, 4, 0.75));
    ASSERT_EQ(px.size(), 9u);
    for (size_t i = 0; i < px.size(); ++i)
        EXPECT_DOUBLE_EQ(px[i].depth, 0.25 + 0.5 * double(i) / 8.0);
    EXPECT_EQ(px.front().depth, 0.25);
    EXPECT_EQ(px.back().depth, 0.75);
    const std::vector<LinePixel> dda = rasterLineDDA(centre(2, 1, 0.25), centre(10, 4, 0.75));
    EXPECT_EQ(dda.front().depth, 0.25);
    EXPECT_EQ(dda.back().depth, 0.75);
}

TEST(RasterLine, RealEndpointsDDA) {
    // In the lecture's integer-centred coordinates: v = 0.6 + 0.3·(x − 0.4) at x = 0..5:
    // 0.48, 0.78, 1.08, 1.38, 1.68, 1.98.
    const std::vector<LinePixel> px = rasterLineDDA(centre(0.4, 0.6, 0), centre(5.4, 2.1, 1));
    EXPECT_EQ(ys(px), (std::vector<int>{0, 1, 1, 1, 2, 2}));
    EXPECT_EQ(px.front().x, 0);
    EXPECT_EQ(px.back().x, 5);
    // s = (x − 0.4)/5 at the pixel centre, clamped to [0, 1]: −0.08 → 0 and 0.92.
    EXPECT_EQ(px.front().depth, 0.0);
    EXPECT_NEAR(px.back().depth, 0.92, 1e-15);
    // Bresenham rounds the endpoints first: (0, 1) → (5, 2).
    const std::vector<LinePixel> b = rasterLineBresenham(centre(0.4, 0.6, 0), centre(5.4, 2.1, 1));
    EXPECT_EQ(b.front(), (LinePixel{0, 1, 0.0}));
    EXPECT_EQ(b.back().y, 2);
}

TEST(RasterLine, HorizontalVerticalPointDiagonal) {
    for (auto fn : {+[](Vec3 a, Vec3 b) { return rasterLineDDA(a, b); },
                    +[](Vec3 a, Vec3 b) { return rasterLineBresenham(a, b); }}) {
        const std::vector<LinePixel> h = fn(centre(3, 2, 0), centre(-2, 2, 0));
        ASSERT_EQ(h.size(), 6u);
        for (size_t i = 0; i < h.size(); ++i)
            EXPECT_EQ(h[i], (LinePixel{3 - int(i), 2, 0.0}));
        const std::vector<LinePixel> v = fn(centre(1, -3, 1), centre(1, 3, 1));
        ASSERT_EQ(v.size(), 7u);
        for (size_t i = 0; i < v.size(); ++i)
            EXPECT_EQ(v[i], (LinePixel{1, -3 + int(i), 1.0}));
        const std::vector<LinePixel> p = fn(centre(4, 5, 0.5), centre(4, 5, 0.9));
        ASSERT_EQ(p.size(), 1u);
        EXPECT_EQ(p[0], (LinePixel{4, 5, 0.5}));
        const std::vector<LinePixel> d = fn(centre(0, 0, 0), centre(-4, 4, 0));
        ASSERT_EQ(d.size(), 5u);
        for (size_t i = 0; i < d.size(); ++i)
            EXPECT_EQ(d[i], (LinePixel{-int(i), int(i), 0.0}));
    }
}

TEST(RasterLine, BadInputIsInputError) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    try {
        rasterLineDDA({0, 0, 0}, {1, nan, 0});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("p1.y"), std::string::npos) << e.what();
    }
    EXPECT_THROW(rasterLineBresenham({inf, 0, 0}, {1, 1, 0}), InputError);
    EXPECT_THROW(rasterLineBresenham({0, 0, nan}, {1, 1, 0}), InputError);
    EXPECT_THROW(rasterLineDDA({0, 0, 0}, {1e30, 1, 0}), InputError);
    EXPECT_THROW(isTieColumn({0, 0, 0}, {1e30, 1, 0}, 3), InputError);
}

// Pixel (i, j) covers [i, i+1) × [j, j+1), as for triangles: a point is in pixel
// (floor x, floor y), and a line through the centres of the last column lands in it.
TEST(RasterLine, WindowPixelGrid) {
    for (auto fn : {+[](Vec3 a, Vec3 b) { return rasterLineDDA(a, b); },
                    +[](Vec3 a, Vec3 b) { return rasterLineBresenham(a, b); }}) {
        const int w = 640, h = 480;
        const std::vector<LinePixel> last = fn({w - 0.5, 0.5, 0}, {w - 0.5, h - 0.5, 0});
        ASSERT_EQ(last.size(), size_t(h));
        for (size_t i = 0; i < last.size(); ++i)
            EXPECT_EQ(last[i], (LinePixel{w - 1, int(i), 0.0}));
        // Half-open pixels: 0.999… is still pixel 0, 1.0 is pixel 1.
        EXPECT_EQ(fn({0.999, 0.0, 0}, {0.999, 0.0, 0}).front(), (LinePixel{0, 0, 0.0}));
        EXPECT_EQ(fn({1.0, 2.0, 0}, {1.0, 2.0, 0}).front(), (LinePixel{1, 2, 0.0}));
        EXPECT_EQ(fn({-0.25, 3.75, 0}, {-0.25, 3.75, 0}).front(), (LinePixel{-1, 3, 0.0}));
        // The segment along the bottom edge of row 0, from corner to corner: pixels 0 … w − 1
        // and the corner at x = w, which is outside the framebuffer.
        const std::vector<LinePixel> edge = fn({0.0, 0.0, 0}, {double(w), 0.0, 0});
        ASSERT_EQ(edge.size(), size_t(w + 1));
        EXPECT_EQ(edge.front().x, 0);
        EXPECT_EQ(edge.back().x, w);
    }
}

// ---- every octant ------------------------------------------------------------------------

class RasterLineOctant : public ::testing::TestWithParam<int> {};

/// (major, minor) = (a, b), a ≥ b ≥ 0, placed in octant o (counter-clockwise from +x).
Vec2 inOctant(int o, int a, int b) {
    switch (o) {
    case 0: return {a, b};
    case 1: return {b, a};
    case 2: return {-b, a};
    case 3: return {-a, b};
    case 4: return {-a, -b};
    case 5: return {-b, -a};
    case 6: return {b, -a};
    default: return {a, -b};
    }
}

void expectConnectedLine(const std::vector<LinePixel>& px, const Vec2& a, const Vec2& b) {
    const int dx = int(b.x - a.x), dy = int(b.y - a.y);
    ASSERT_EQ(px.size(), size_t(std::max(std::abs(dx), std::abs(dy)) + 1));
    EXPECT_EQ(px.front().x, int(a.x));
    EXPECT_EQ(px.front().y, int(a.y));
    EXPECT_EQ(px.back().x, int(b.x));
    EXPECT_EQ(px.back().y, int(b.y));
    const bool xMajor = std::abs(dx) >= std::abs(dy);
    for (size_t i = 1; i < px.size(); ++i) {
        const int sx = px[i].x - px[i - 1].x, sy = px[i].y - px[i - 1].y;
        // One pixel per major step, minor moves by at most one: 8-connected, no gaps.
        ASSERT_EQ(std::abs(xMajor ? sx : sy), 1);
        ASSERT_LE(std::abs(xMajor ? sy : sx), 1);
    }
}

TEST_P(RasterLineOctant, DdaAndBresenhamAgreeExceptAtTies) {
    const int octant = GetParam();
    std::mt19937 rng(1000 + unsigned(octant));
    std::uniform_int_distribution<int> major(1, 120), origin(-300, 300);
    int totalTies = 0, totalDiff = 0;
    for (int n = 0; n < 800; ++n) {
        const int a = major(rng);
        const int b = std::uniform_int_distribution<int>(0, a)(rng);
        const Vec2 p0(origin(rng), origin(rng));
        const Vec2 p1 = p0 + inOctant(octant, a, b);
        const Vec3 s0 = centre(p0.x, p0.y, 0.0), s1 = centre(p1.x, p1.y, 1.0);
        const std::vector<LinePixel> bres = rasterLineBresenham(s0, s1);
        const std::vector<LinePixel> closed = rasterLineDDA(s0, s1, DdaMinor::ClosedForm);
        const std::vector<LinePixel> incr = rasterLineDDA(s0, s1, DdaMinor::Incremental);
        expectConnectedLine(bres, p0, p1);
        expectConnectedLine(closed, p0, p1);
        expectConnectedLine(incr, p0, p1);

        // Independent tie count: walking from p0, step k of the major axis has the exact minor
        // offset k·b/a; it is a tie when its fractional part is exactly 1/2, i.e. 2·(k·b mod a)
        // = a. Bresenham walks from the lower-major end, which for a tie matters only through
        // the direction of the minor coordinate along increasing major: DDA rounds ties up,
        // Bresenham towards the lower-major end's minor value.
        const Vec2 d = p1 - p0;
        const bool xMajor = std::abs(d.x) >= std::abs(d.y);
        const double dMajor = xMajor ? d.x : d.y, dMinor = xMajor ? d.y : d.x;
        const bool minorRisesWithMajor = dMinor * dMajor > 0;
        int ties = 0, expectedDiff = 0;
        for (int k = 1; k < a; ++k) {
            const bool tie = 2 * ((k * b) % a) == a;
            ties += tie;
            const size_t i = size_t(k);
            const bool differs = !(closed[i] == bres[i]);
            const bool incrDiffers = !(incr[i] == bres[i]);
            if (tie && minorRisesWithMajor) {
                ++expectedDiff;
                EXPECT_TRUE(differs) << "tie at step " << k;
            }
            if (!tie) {
                EXPECT_FALSE(differs) << "octant " << octant << " step " << k;
                EXPECT_FALSE(incrDiffers) << "octant " << octant << " step " << k;
            }
            if (differs) { // only ever by one pixel along the minor axis
                EXPECT_EQ(std::abs(closed[i].x - bres[i].x) + std::abs(closed[i].y - bres[i].y), 1);
            }
            const int column = xMajor ? bres[i].x : bres[i].y;
            EXPECT_EQ(isTieColumn(s0, s1, column), tie);
        }
        int observed = 0;
        for (size_t i = 0; i < bres.size(); ++i)
            observed += !(closed[i] == bres[i]);
        EXPECT_EQ(observed, expectedDiff);
        EXPECT_EQ(countTieColumns(s0, s1), ties);
        EXPECT_EQ(countDdaBresenhamDifferences(s0, s1), expectedDiff);
        totalTies += ties;
        totalDiff += observed;
        // Depth is linear along the major axis, exactly at the ends.
        EXPECT_EQ(bres.front().depth, 0.0);
        EXPECT_EQ(bres.back().depth, 1.0);
        for (size_t i = 0; i < bres.size(); ++i) {
            EXPECT_NEAR(bres[i].depth, double(i) / a, 1e-15);
            EXPECT_NEAR(closed[i].depth, double(i) / a, 1e-15);
        }
    }
    EXPECT_GT(totalTies, 50); // the sample does exercise the tie rule
    const bool rising = octant == 0 || octant == 1 || octant == 4 || octant == 5;
    EXPECT_EQ(totalDiff > 0, rising) << "octant " << octant;
}

/// floor(n / d) for d > 0.
int64_t floorDiv(int64_t n, int64_t d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }

// Against an exact integer reference: for endpoints at pixel centres, walking from the
// lower-major end, step k's exact minor offset is k·dv/da. DDA takes floor(offset + ½) (a tie
// goes to larger v); Bresenham rounds a tie towards the lower-major end's minor value. The
// segment and its reverse give the same pixels.
TEST_P(RasterLineOctant, PixelsMatchAnExactIntegerReferenceBothWays) {
    const int octant = GetParam();
    std::mt19937 rng(2000 + unsigned(octant));
    std::uniform_int_distribution<int> major(0, 90), origin(-200, 200);
    for (int n = 0; n < 600; ++n) {
        const int a = major(rng);
        const int b = std::uniform_int_distribution<int>(0, a)(rng);
        const Vec2 p0(origin(rng), origin(rng));
        const Vec2 p1 = p0 + inOctant(octant, a, b);
        const Vec3 s0 = centre(p0.x, p0.y, 0.0), s1 = centre(p1.x, p1.y, 1.0);
        const bool xMajor = std::abs(p1.x - p0.x) >= std::abs(p1.y - p0.y);
        const Vec2& lo = (xMajor ? p1.x < p0.x : p1.y < p0.y) ? p1 : p0;
        const Vec2& hi = &lo == &p0 ? p1 : p0;
        const int64_t aLo = int64_t(xMajor ? lo.x : lo.y), vLo = int64_t(xMajor ? lo.y : lo.x);
        const int64_t da = int64_t(xMajor ? hi.x : hi.y) - aLo;
        const int64_t dv = int64_t(xMajor ? hi.y : hi.x) - vLo;
        std::vector<LinePixel> ddaRef, bresRef, halfDownRef;
        std::vector<bool> tie;
        for (int64_t k = 0; k <= da; ++k) {
            tie.push_back(da > 0 && (2 * k * std::abs(dv)) % (2 * da) == da);
            int64_t dda = vLo, bres = vLo, halfDown = vLo;
            if (da > 0) {
                halfDown += -floorDiv(-(2 * k * dv - da), 2 * da); // ceil(offset − ½)
                dda += floorDiv(2 * k * dv + da, 2 * da);
                const int64_t away = -floorDiv(-(2 * k * std::abs(dv) - da), 2 * da); // ceil
                bres += dv >= 0 ? away : -away;
            }
            const int64_t col = aLo + k;
            ddaRef.push_back(xMajor ? LinePixel{int(col), int(dda), 0}
                                    : LinePixel{int(dda), int(col), 0});
            bresRef.push_back(xMajor ? LinePixel{int(col), int(bres), 0}
                                     : LinePixel{int(bres), int(col), 0});
            halfDownRef.push_back(xMajor ? LinePixel{int(col), int(halfDown), 0}
                                         : LinePixel{int(halfDown), int(col), 0});
        }
        const auto positions = [](std::vector<LinePixel> px, bool reverse) {
            for (LinePixel& p : px)
                p.depth = 0.0;
            if (reverse)
                std::reverse(px.begin(), px.end());
            return px;
        };
        const bool fromHi = &lo == &p1; // the result lists p0 first
        for (bool swapped : {false, true}) {
            const Vec3 q0 = swapped ? s1 : s0, q1 = swapped ? s0 : s1;
            const bool reverse = fromHi != swapped;
            const std::string what = "octant " + std::to_string(octant) + " case " +
                                     std::to_string(n) + (swapped ? " reversed" : "");
            EXPECT_EQ(positions(rasterLineDDA(q0, q1, DdaMinor::ClosedForm), reverse), ddaRef)
                << what;
            // The incremental DDA accumulates rounding: equal except that at an exact tie it
            // may land on either pixel.
            const std::vector<LinePixel> incr =
                positions(rasterLineDDA(q0, q1, DdaMinor::Incremental), reverse);
            ASSERT_EQ(incr.size(), ddaRef.size()) << what;
            for (size_t k = 0; k < incr.size(); ++k)
                if (!tie[k])
                    EXPECT_EQ(incr[k], ddaRef[k]) << what << " step " << k;
                else
                    EXPECT_TRUE(incr[k] == ddaRef[k] || incr[k] == halfDownRef[k]) << what;
            EXPECT_EQ(positions(rasterLineBresenham(q0, q1), reverse), bresRef) << what;
        }
        if (::testing::Test::HasFailure())
            return;
    }
}

// Real (not centred) endpoints: a segment and its reverse give the same pixels.
TEST_P(RasterLineOctant, ReversedRealSegmentsGiveTheSamePixels) {
    const int octant = GetParam();
    std::mt19937 rng(3000 + unsigned(octant));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int n = 0; n < 400; ++n) {
        const double a = 1 + u(rng) * 150, b = u(rng) * a;
        const Vec2 p0(u(rng) * 400 - 200, u(rng) * 400 - 200);
        const Vec2 p1 = p0 + inOctant(octant, 0, 0) + Vec2(0.0);
        Vec2 d;
        switch (octant) {
        case 0: d = {a, b}; break;
        case 1: d = {b, a}; break;
        case 2: d = {-b, a}; break;
        case 3: d = {-a, b}; break;
        case 4: d = {-a, -b}; break;
        case 5: d = {-b, -a}; break;
        case 6: d = {b, -a}; break;
        default: d = {a, -b}; break;
        }
        const Vec3 s0(p1, 0.25), s1(p1 + d, 0.75);
        for (int algorithm = 0; algorithm < 3; ++algorithm) {
            const auto run = [&](const Vec3& x, const Vec3& y) {
                std::vector<LinePixel> px =
                    algorithm == 0   ? rasterLineDDA(x, y, DdaMinor::Incremental)
                    : algorithm == 1 ? rasterLineDDA(x, y, DdaMinor::ClosedForm)
                                     : rasterLineBresenham(x, y);
                for (LinePixel& p : px)
                    p.depth = 0.0;
                return px;
            };
            std::vector<LinePixel> forward = run(s0, s1), backward = run(s1, s0);
            std::reverse(backward.begin(), backward.end());
            EXPECT_EQ(forward, backward)
                << "octant " << octant << " case " << n << " algorithm " << algorithm;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(AllOctants, RasterLineOctant, ::testing::Range(0, 8),
                         [](const ::testing::TestParamInfo<int>& p) {
                             return "Octant" + std::to_string(p.param);
                         });

} // namespace
} // namespace rf
