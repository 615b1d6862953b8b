// Depth storage formats: names, exact encodings, round trips, error bounds against long
// double, ordering and the compare under reversed Z.
#include "core/raster/DepthFormat.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

namespace rf {
namespace {

constexpr DepthFormat kAll[] = {DepthFormat::Unorm16, DepthFormat::Unorm24, DepthFormat::Float32,
                                DepthFormat::Float32Reversed, DepthFormat::Decimal};

TEST(DepthFormat, NamesRoundTrip) {
    for (DepthFormat f : kAll)
        EXPECT_EQ(parseDepthFormat(depthFormatName(f)), f);
    EXPECT_STREQ(depthFormatName(DepthFormat::Float32Reversed), "float32_reversed");
    EXPECT_EQ(parseDepthFormat("unorm24"), DepthFormat::Unorm24);
    EXPECT_FALSE(parseDepthFormat("float16"));
    EXPECT_FALSE(parseDepthFormat("Unorm16"));
    EXPECT_EQ(parseDepthCompare("less"), DepthCompare::Less);
    EXPECT_EQ(parseDepthCompare("lequal"), DepthCompare::LessEqual);
    EXPECT_STREQ(depthCompareName(DepthCompare::LessEqual), "lequal");
    for (const char* name :
         {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"})
        EXPECT_STREQ(depthCompareName(*parseDepthCompare(name)), name);
    EXPECT_FALSE(parseDepthCompare("GL_LESS"));
    EXPECT_FALSE(parseDepthCompare("lessequal"));
}

// Every one of glDepthFunc's tests, on stored values, against the same test on the depths the
// stored values stand for (decodeDepth, exact in double): for reversed Z the stored order is
// inverted, the test in depth terms is not.
TEST(DepthFormat, EveryCompareAgreesWithTheDecodedDepths) {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const DepthCompare all[] = {DepthCompare::Never,        DepthCompare::Less,
                                DepthCompare::Equal,        DepthCompare::LessEqual,
                                DepthCompare::Greater,      DepthCompare::NotEqual,
                                DepthCompare::GreaterEqual, DepthCompare::Always};
    for (DepthFormat f : kAll)
        for (int i = 0; i < 4000; ++i) {
            const double a = u(rng), b = i % 4 == 0 ? a : u(rng); // a quarter equal
            const uint32_t ea = encodeDepth(f, a), eb = encodeDepth(f, b);
            const double da = decodeDepth(f, ea), db = decodeDepth(f, eb);
            const bool expected[] = {false, da<db, da == db, da <= db, da> db, da != db, da >= db,
                                     true};
            for (int c = 0; c < 8; ++c)
                ASSERT_EQ(depthPasses(f, all[c], ea, eb), expected[c])
                    << depthFormatName(f) << " " << depthCompareName(all[c]) << " " << a << " "
                    << b;
        }
}

TEST(DepthFormat, ExactEncodings) {
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm16, 0.0), 0u);
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm16, 1.0), 65535u);
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm16, 0.5), 32768u); // 32767.5 rounds away from 0
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm24, 1.0), 16777215u);
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm24, 0.25), 4194304u); // 4194303.75
    EXPECT_EQ(encodeDepth(DepthFormat::Float32, 0.5), 0x3F000000u);
    EXPECT_EQ(encodeDepth(DepthFormat::Float32Reversed, 0.0), 0x3F800000u);  // 1.0f
    EXPECT_EQ(encodeDepth(DepthFormat::Float32Reversed, 0.75), 0x3E800000u); // 0.25f
    EXPECT_EQ(encodeDepth(DepthFormat::Float32Reversed, 1.0), 0u);
    EXPECT_EQ(decodeDepth(DepthFormat::Unorm16, 65535u), 1.0);
    EXPECT_EQ(decodeDepth(DepthFormat::Float32Reversed, 0u), 1.0);
    EXPECT_EQ(decodeDepth(DepthFormat::Float32Reversed, 0x3E800000u), 0.75);
}

TEST(DepthFormat, ClampsOutOfRangeAndNaNToTheNearestEnd) {
    for (DepthFormat f : kAll) {
        EXPECT_EQ(encodeDepth(f, -0.25), encodeDepth(f, 0.0)) << depthFormatName(f);
        EXPECT_EQ(encodeDepth(f, -0.0), encodeDepth(f, 0.0)) << depthFormatName(f);
        EXPECT_EQ(encodeDepth(f, 7.0), encodeDepth(f, 1.0)) << depthFormatName(f);
        EXPECT_EQ(encodeDepth(f, std::nan("")), encodeDepth(f, 1.0)) << depthFormatName(f);
    }
}

TEST(DepthFormat, DecodeThenEncodeIsTheIdentity) {
    for (uint32_t v = 0; v <= 65535u; ++v)
        ASSERT_EQ(encodeDepth(DepthFormat::Unorm16, decodeDepth(DepthFormat::Unorm16, v)), v);
    for (uint32_t v = 0; v <= 16777215u; v += 997)
        ASSERT_EQ(encodeDepth(DepthFormat::Unorm24, decodeDepth(DepthFormat::Unorm24, v)), v);
    ASSERT_EQ(encodeDepth(DepthFormat::Unorm24, decodeDepth(DepthFormat::Unorm24, 16777215u)),
              16777215u);
    // Every 4099th float in [0, 1]; reversed holds float(1 − d), exact back for f ≥ 2^-30.
    const uint32_t one = std::bit_cast<uint32_t>(1.0f);
    const uint32_t minReversed = std::bit_cast<uint32_t>(std::ldexp(1.0f, -30));
    for (uint32_t v = 0; v <= one; v += 4099) {
        ASSERT_EQ(encodeDepth(DepthFormat::Float32, decodeDepth(DepthFormat::Float32, v)), v);
        if (v >= minReversed) {
            ASSERT_EQ(encodeDepth(DepthFormat::Float32Reversed,
                                  decodeDepth(DepthFormat::Float32Reversed, v)),
                      v);
        }
    }
}

// Half a step of each format around d, from the format's definition (not from the code).
long double halfStep(DepthFormat f, long double d) {
    switch (f) {
    case DepthFormat::Unorm16: return 0.5L / 65535.0L;
    case DepthFormat::Unorm24: return 0.5L / 16777215.0L;
    case DepthFormat::Float32: return d == 0 ? 0 : std::ldexp(1.0L, std::ilogb(double(d)) - 24);
    case DepthFormat::Float32Reversed:
        return d == 1 ? 0 : std::ldexp(1.0L, std::ilogb(double(1 - d)) - 24);
    case DepthFormat::Decimal: return 0.5L / 1000.0L; // the default three digits
    }
    return 0;
}

TEST(DepthFormat, RoundingErrorIsAtMostHalfAStepAgainstLongDouble) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (DepthFormat f : kAll) {
        long double worst = 0; // in units of the half step
        for (int i = 0; i < 20000; ++i) {
            // Half uniform, half crowded near the far plane like perspective depth.
            const double d = i % 2 ? u(rng) : 1.0 - std::pow(u(rng), 8.0);
            const long double err =
                std::abs((long double)decodeDepth(f, encodeDepth(f, d)) - (long double)d);
            const long double h = halfStep(f, d);
            if (h == 0) {
                ASSERT_EQ(err, 0) << depthFormatName(f) << " at " << d;
                continue;
            }
            worst = std::max(worst, err / h); // 1 − d in double adds < 4e-9 of a step
        }
        EXPECT_LE(worst, 1.0L + 1e-6L) << depthFormatName(f);
        EXPECT_GT(worst, 0.5L) << depthFormatName(f); // the bound is reached, not loose
    }
}

TEST(DepthFormat, StoredOrderFollowsDepthAndCompareHonoursReversedZ) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (DepthFormat f : kAll)
        for (int i = 0; i < 5000; ++i) {
            double a = u(rng), b = u(rng);
            if (a > b)
                std::swap(a, b);
            const uint32_t ea = encodeDepth(f, a), eb = encodeDepth(f, b);
            // Nearer-or-equal always passes lequal over the farther one; never the reverse
            // unless the format cannot tell them apart.
            ASSERT_TRUE(depthPasses(f, DepthCompare::LessEqual, ea, eb)) << depthFormatName(f);
            ASSERT_EQ(depthPasses(f, DepthCompare::Less, eb, ea), false) << depthFormatName(f);
            ASSERT_EQ(depthPasses(f, DepthCompare::Less, ea, eb), ea != eb) << depthFormatName(f);
        }
    // Reversed: nearer means a larger stored value.
    const uint32_t nearR = encodeDepth(DepthFormat::Float32Reversed, 0.1);
    const uint32_t farR = encodeDepth(DepthFormat::Float32Reversed, 0.9);
    EXPECT_GT(nearR, farR);
    EXPECT_TRUE(depthPasses(DepthFormat::Float32Reversed, DepthCompare::Less, nearR, farR));
    EXPECT_FALSE(depthPasses(DepthFormat::Float32Reversed, DepthCompare::Less, farR, nearR));
    EXPECT_FALSE(depthPasses(DepthFormat::Float32Reversed, DepthCompare::Less, nearR, nearR));
    EXPECT_TRUE(depthPasses(DepthFormat::Float32Reversed, DepthCompare::LessEqual, nearR, nearR));
}

// The lecture's example: faces A = 0.89485 and B = 0.89501 round to the same 0.895 with three
// digits, so the test cannot tell them apart; five digits can.
TEST(DepthFormat, DecimalDigitsAsInTheLecture) {
    const DepthFormat d = DepthFormat::Decimal;
    EXPECT_EQ(encodeDepth(d, 0.89485, 3), 895u);
    EXPECT_EQ(encodeDepth(d, 0.89501, 3), 895u);
    EXPECT_EQ(decodeDepth(d, 895u, 3), 0.895);
    EXPECT_FALSE(depthPasses(d, DepthCompare::Less, encodeDepth(d, 0.89485, 3),
                             encodeDepth(d, 0.89501, 3))); // A cannot win against B
    EXPECT_EQ(encodeDepth(d, 0.89485, 5), 89485u);
    EXPECT_EQ(encodeDepth(d, 0.89501, 5), 89501u);
    EXPECT_TRUE(depthPasses(d, DepthCompare::Less, 89485u, 89501u));
    EXPECT_EQ(encodeDepth(d, 1.0, 9), 1000000000u);
    EXPECT_EQ(encodeDepth(d, 0.0, 1), 0u);
    EXPECT_EQ(encodeDepth(d, 0.25, 1), 3u); // 2.5 rounds half away from zero
    EXPECT_EQ(depthStep(d, 0.5, 4), 1e-4);
    for (int digits = 1; digits <= kMaxDecimalDigits; ++digits) {
        for (uint32_t v : {0u, 1u, 7u, 999u}) {
            if (v <= uint32_t(std::pow(10.0, digits))) {
                EXPECT_EQ(encodeDepth(d, decodeDepth(d, v, digits), digits), v) << digits;
            }
        }
    }
    EXPECT_EQ(parseDepthFormat("decimal"), DepthFormat::Decimal);
}

// r, the units of glPolygonOffset, is the format's resolution where the triangle's stored
// values are coarsest.
TEST(DepthFormat, PolygonOffsetUnitsAreTheResolution) {
    EXPECT_EQ(polygonOffset(DepthFormat::Unorm24, 0.0, 1.0, 0.5, 0.2, 0.9), 1.0 / 16777215.0);
    EXPECT_EQ(polygonOffset(DepthFormat::Unorm16, 0.0, -2.0, 0.5, 0.2, 0.9), -2.0 / 65535.0);
    EXPECT_EQ(polygonOffset(DepthFormat::Float32, 0.0, 1.0, 0.5, 0.2, 0.75), 0x1p-24);
    EXPECT_EQ(polygonOffset(DepthFormat::Float32, 0.0, 1.0, 0.5, 0.2, 0.3), 0x1p-25);
    // Reversed: stored 1 − z, coarsest at the nearest vertex: 1 − 0.25 = 0.75, 1 − 0.9 = 0.1.
    EXPECT_EQ(polygonOffset(DepthFormat::Float32Reversed, 0.0, 1.0, 0.5, 0.25, 0.9), 0x1p-24);
    EXPECT_EQ(polygonOffset(DepthFormat::Float32Reversed, 0.0, 1.0, 0.5, 0.9, 0.95), 0x1p-27);
    // factor · slope + units · r.
    EXPECT_EQ(polygonOffset(DepthFormat::Unorm24, 2.0, 0.0, 0.125, 0.2, 0.9), 0.25);
}

TEST(DepthFormat, TheLecturesDepthsAtSixteenBits) {
    // A = 0.89485, B = 0.89501: 58643.995 and 58654.48 steps of 1/65535 — unorm16 keeps them
    // apart; 0.894855 (58644.32) lands on A's code.
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm16, 0.89485), 58644u);
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm16, 0.89501), 58654u);
    EXPECT_EQ(encodeDepth(DepthFormat::Unorm16, 0.894855), 58644u);
    EXPECT_NE(encodeDepth(DepthFormat::Float32, 0.894855),
              encodeDepth(DepthFormat::Float32, 0.89485));
}

TEST(DepthFormat, StepSizes) {
    EXPECT_EQ(depthStep(DepthFormat::Unorm16, 0.3), 1.0 / 65535.0);
    EXPECT_EQ(depthStep(DepthFormat::Unorm24, 0.3), 1.0 / 16777215.0);
    EXPECT_EQ(depthStep(DepthFormat::Float32, 0.75), std::ldexp(1.0, -24));
    EXPECT_EQ(depthStep(DepthFormat::Float32, 0.125), std::ldexp(1.0, -26));
    // Reversed at 31/32: float(1/32) has spacing 2^-28, 16× finer than float32 there.
    EXPECT_EQ(depthStep(DepthFormat::Float32Reversed, 0.96875), std::ldexp(1.0, -28));
    EXPECT_EQ(depthStep(DepthFormat::Float32, 0.96875), std::ldexp(1.0, -24));
}

} // namespace
} // namespace rf
