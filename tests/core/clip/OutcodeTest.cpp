// Outcodes, point clipping and the parametric line–plane intersection (lecture "Recorte",
// "Cohen-Sutherland", "Recorte 3D", "Calculando as intersecções").
#include "core/clip/Outcode.h"
#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rf {
namespace {

const ClipWindow2D kWindow{0.0, 10.0, 0.0, 10.0};

TEST(Outcode2D, NineRegionsInLectureBitOrder) {
    // The lecture's picture: 1001 1000 1010 / 0001 0000 0010 / 0101 0100 0110.
    EXPECT_EQ(outcodeString(outcode2D({-1, 11}, kWindow), 4), "1001");
    EXPECT_EQ(outcodeString(outcode2D({5, 11}, kWindow), 4), "1000");
    EXPECT_EQ(outcodeString(outcode2D({11, 11}, kWindow), 4), "1010");
    EXPECT_EQ(outcodeString(outcode2D({-1, 5}, kWindow), 4), "0001");
    EXPECT_EQ(outcodeString(outcode2D({5, 5}, kWindow), 4), "0000");
    EXPECT_EQ(outcodeString(outcode2D({11, 5}, kWindow), 4), "0010");
    EXPECT_EQ(outcodeString(outcode2D({-1, -1}, kWindow), 4), "0101");
    EXPECT_EQ(outcodeString(outcode2D({5, -1}, kWindow), 4), "0100");
    EXPECT_EQ(outcodeString(outcode2D({11, -1}, kWindow), 4), "0110");
    EXPECT_EQ(outcode2D({-1, 11}, kWindow), kOutTop | kOutLeft);
}

TEST(Outcode2D, BoundaryIsInside) {
    for (Vec2 p : {Vec2(0, 0), Vec2(10, 10), Vec2(0, 5), Vec2(10, 0), Vec2(5, 10)}) {
        EXPECT_EQ(outcode2D(p, kWindow), 0u);
        EXPECT_TRUE(insideWindow(p, kWindow));
    }
    EXPECT_FALSE(insideWindow({std::nextafter(10.0, 11.0), 5}, kWindow));
    EXPECT_FALSE(insideWindow({5, std::nextafter(0.0, -1.0)}, kWindow));
}

TEST(Outcode2D, LectureTrivialTests) {
    // 1010 AND 0101 = 0000: not trivially rejected although both are outside.
    EXPECT_EQ(0b1010u & 0b0101u, 0u);
    const unsigned a = outcode2D({12, 11}, kWindow), b = outcode2D({-2, -6}, kWindow);
    EXPECT_EQ(outcodeString(a, 4), "1010");
    EXPECT_EQ(outcodeString(b, 4), "0101");
    EXPECT_EQ(a & b, 0u);
    // 1010 AND 0100 = 0000 as well; 1010 AND 1000 ≠ 0 is a trivial reject.
    EXPECT_EQ(a & outcode2D({5, -1}, kWindow), 0u);
    EXPECT_NE(a & outcode2D({5, 11}, kWindow), 0u);
    // Both 0000: trivially accepted.
    EXPECT_EQ(outcode2D({1, 1}, kWindow) | outcode2D({9, 9}, kWindow), 0u);
}

TEST(Outcode3D, SixBitsLectureOrderCameraBox) {
    // Camera-space box of the lecture's example: near z = −1, far z = −2.
    const ClipBox3D box{-1, 1, -1, 1, -1, -2};
    EXPECT_EQ(outcode3D({0, 0, -1.5}, box), 0u);
    EXPECT_EQ(outcode3D({0, 2, -1.5}, box), kOut3Top);
    EXPECT_EQ(outcode3D({0, -2, -1.5}, box), kOut3Bottom);
    EXPECT_EQ(outcode3D({2, 0, -1.5}, box), kOut3Right);
    EXPECT_EQ(outcode3D({-2, 0, -1.5}, box), kOut3Left);
    EXPECT_EQ(outcode3D({0, 0, -2.5}, box), kOut3Far);  // behind the volume
    EXPECT_EQ(outcode3D({0, 0, -0.5}, box), kOut3Near); // in front of the volume
    EXPECT_EQ(outcodeString(outcode3D({2, 2, -0.5}, box), 6), "101001");
    EXPECT_TRUE(insideBox({1, -1, -2}, box));
    // The same box written with n < f (z in [n, f]) flips which side is near.
    const ClipBox3D ndc{-1, 1, -1, 1, -1, 1};
    EXPECT_EQ(outcode3D({0, 0, 1.5}, ndc), kOut3Far);
    EXPECT_EQ(outcode3D({0, 0, -1.5}, ndc), kOut3Near);
    // 2-D code = 3-D code >> 2 for points inside in z.
    EXPECT_EQ(outcode3D({2, 2, -1.5}, box) >> 2, outcode2D({2, 2}, {-1, 1, -1, 1}));
}

TEST(OutcodeClip, OpenGLVolume) {
    EXPECT_EQ(outcodeClip({0, 0, 0, 1}), 0u);
    EXPECT_EQ(outcodeClip({1, -1, 1, 1}), 0u);
    EXPECT_EQ(outcodeClip({0, 0, -1.5, 1}), kOut3Near); // z < −w
    EXPECT_EQ(outcodeClip({0, 0, 1.5, 1}), kOut3Far);   // z > w
    EXPECT_EQ(outcodeClip({2, 3, 0, 1}), kOut3Right | kOut3Top);
    // Behind the eye (w < 0): outside both planes of some pair.
    const unsigned behind = outcodeClip({0, 0, 0, -1});
    EXPECT_EQ(behind, 0x3Fu);
    EXPECT_TRUE(insideClipVolume({0.5, -0.5, 0.5, 0.5}));
    EXPECT_FALSE(insideClipVolume({0.5, 0, 0, 0.25}));
}

TEST(Outcode, NonFiniteIsInputError) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_THROW(outcode2D({nan, 0}, kWindow), InputError);
    EXPECT_THROW(insideBox({0, 0, inf}, ClipBox3D{}), InputError);
    EXPECT_THROW(insideClipVolume({0, 0, 0, nan}), InputError);
    try {
        outcodeClip({0, inf, 0, 1});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("pClip.y"), std::string::npos) << e.what();
    }
    EXPECT_THROW(outcode2D({0, 0}, ClipWindow2D{1, 0, 0, 1}), InputError);
}

TEST(IntersectPlane, LectureExampleZMinus2) {
    // P0 = (1, ?, −0.5), P1 = (1.5, ?, −2.5), plane z = −2, i.e. (0, 0, 1, 2).
    const Vec3 p0(1.0, 0.0, -0.5), p1(1.5, 0.0, -2.5);
    const double t = intersectPlane(p0, p1, Vec4(0, 0, 1, 2));
    EXPECT_EQ(t, 0.75); // exact: 1.5 / 2
    const Vec3 l = (1.0 - t) * p0 + t * p1;
    EXPECT_EQ(l.x, 1.375);
    EXPECT_EQ(l.z, -2.0);
    // The same plane written with the other sign, and the segment reversed.
    EXPECT_EQ(intersectPlane(p0, p1, Vec4(0, 0, -1, -2)), 0.75);
    EXPECT_EQ(intersectPlane(p1, p0, Vec4(0, 0, 1, 2)), 0.25);
    // The near plane z = −1 of the same picture: t = 0.25, x = 1.125.
    EXPECT_EQ(intersectPlane(p0, p1, Vec4(0, 0, 1, 1)), 0.25);
}

TEST(IntersectPlane, HomogeneousAndParallelAndHuge) {
    // Left plane w + x = 0 between x = −3 and x = 1 at w = 1: d0 = −2, d1 = 2, t = 0.5.
    EXPECT_EQ(intersectPlaneHomogeneous({-3, 0, 0, 1}, {1, 0, 0, 1}, {1, 0, 0, 1}), 0.5);
    EXPECT_TRUE(std::isnan(intersectPlane({0, 0, 1}, {1, 1, 1}, {0, 0, 1, 0})));
    // 1e30 endpoints: t stays finite and correct.
    const double t = intersectPlane({-1e30, 0, 0}, {1e30, 0, 0}, {1, 0, 0, -1});
    EXPECT_NEAR(t, 0.5, 1e-15);
    // Distances near the top of the range: d0 − d1 overflows, t must not.
    const double big = 1.5e308;
    EXPECT_EQ(intersectPlane({-big, 0, 0}, {big, 0, 0}, {1, 0, 0, 0}), 0.5);
    EXPECT_THROW(intersectPlane({0, 0, std::nan("")}, {0, 0, 0}, {0, 0, 1, 0}), InputError);
}

} // namespace
} // namespace rf
