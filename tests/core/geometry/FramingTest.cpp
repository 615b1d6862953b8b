// Framing: bounding boxes and spheres, the view direction of azimuth/elevation, and a camera
// placed so a model's bounding sphere fits the frustum exactly (checked by projecting it).
#include "core/geometry/Framing.h"

#include "core/Error.h"
#include "core/geometry/CameraMath.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rf {
namespace {

Mesh movedTorus(const Vec3& offset, double scale) {
    Mesh m = makeTorus(1.0, 0.4, 48, 24);
    std::vector<Vec4> p(m.positions.begin(), m.positions.end());
    for (Vec4& v : p)
        v = Vec4(offset + scale * Vec3(v), 1.0);
    m.positions = SharedArray<Vec4>(std::move(p));
    m.space = Space::World;
    return m;
}

TEST(Bounds, BoxAndSphereOfAMovedTorus) {
    const Mesh m = movedTorus(Vec3(140, -35, 60), 12.5);
    const Bounds b = boundsOf(m);
    // The torus R = 1, r = 0.4 about z spans ±1.4 in x and y (at the vertices on the axes) and
    // ±0.4 in z.
    EXPECT_NEAR(b.lo.x, 140 - 1.4 * 12.5, 1e-9);
    EXPECT_NEAR(b.hi.x, 140 + 1.4 * 12.5, 1e-9);
    EXPECT_NEAR(b.lo.z, 60 - 0.4 * 12.5, 1e-9);
    EXPECT_NEAR(b.hi.z, 60 + 0.4 * 12.5, 1e-9);
    EXPECT_NEAR(b.largestExtent(), 2.8 * 12.5, 1e-9);
    const Sphere s = boundingSphere(m);
    for (const Vec4& v : m.positions)
        EXPECT_LE(glm::length(Vec3(v) - s.centre), s.radius * (1 + 1e-15));
    EXPECT_NEAR(s.radius, 1.4 * 12.5, 1e-9); // the outer equator is farthest from the centre
    EXPECT_TRUE(Bounds{}.empty());
    EXPECT_EQ(boundsText(Bounds{}), "empty");
}

TEST(Framing, ViewDirectionOfAzimuthAndElevation) {
    const Vec3 front = viewDirection(0, 0), right = viewDirection(90, 0),
               top = viewDirection(0, 90);
    EXPECT_EQ(front, Vec3(0, 0, 1));
    EXPECT_NEAR(right.x, 1.0, 1e-15);
    EXPECT_NEAR(right.z, 0.0, 1e-15);
    EXPECT_NEAR(top.y, 1.0, 1e-15);
    EXPECT_NEAR(glm::length(viewDirection(30, 20)), 1.0, 1e-15);
}

// The sphere, enlarged by the margin, is tangent to the narrower pair of frustum planes: the
// half-angle it subtends from the eye equals the narrower half field of view, and every vertex
// projects inside the NDC cube.
TEST(Framing, PerspectiveFitTouchesTheNarrowerSide) {
    for (int width : {800, 400}) {
        const Mesh m = movedTorus(Vec3(140, -35, 60), 12.5);
        const Sphere s = boundingSphere(m);
        Camera c;
        c.fovyDeg = 40;
        c.width = width;
        c.height = 600;
        frameSphere(c, s, viewDirection(30, 20), 1.1);
        const double aspect = double(width) / 600.0;
        const double tanY = std::tan(glm::radians(40.0) / 2);
        const double half = std::atan(std::min(tanY, tanY * aspect));
        const double dist = glm::length(c.eye - s.centre);
        EXPECT_NEAR(std::asin(1.1 * s.radius / dist), half, 1e-12);
        EXPECT_EQ(c.target, s.centre);
        EXPECT_NEAR(c.near, dist - 1.02 * s.radius, 1e-9);
        EXPECT_NEAR(c.far, dist + 1.02 * s.radius, 1e-9);
        double maxX = 0, maxY = 0;
        for (const Vec4& v : m.positions) {
            const Vec4 clip = c.clipFromCamera * c.cameraFromWorld * v;
            ASSERT_GT(clip.w, 0);
            maxX = std::max(maxX, std::abs(clip.x / clip.w));
            maxY = std::max(maxY, std::abs(clip.y / clip.w));
            ASSERT_LT(std::abs(clip.z / clip.w), 1.0);
        }
        EXPECT_LT(std::max(maxX, maxY), 1.0 / 1.05); // inside, with the margin
        EXPECT_GT(std::max(maxX, maxY), 0.7);        // and not lost in the middle
    }
}

TEST(Framing, OrthographicFitSetsTheWindow) {
    const Mesh m = movedTorus(Vec3(-3, 2, 1), 0.5);
    const Sphere s = boundingSphere(m);
    Camera c;
    c.projection = ProjectionKind::Orthographic;
    c.width = 640;
    c.height = 480;
    frameSphere(c, s, viewDirection(0, 90), 1.0);
    EXPECT_NEAR(c.top, s.radius, 1e-12);
    EXPECT_NEAR(c.right, s.radius * 640.0 / 480.0, 1e-12);
    EXPECT_EQ(c.up, Vec3(0, 0, -1)); // looking straight down: +y is no up vector
    for (const Vec4& v : m.positions) {
        const Vec4 clip = c.clipFromCamera * c.cameraFromWorld * v;
        ASSERT_LE(std::abs(clip.y / clip.w), 1.0 + 1e-12);
        ASSERT_LT(std::abs(clip.z / clip.w), 1.0);
    }
}

TEST(Framing, APointCannotBeFramed) {
    Mesh m;
    m.positions = SharedArray<Vec4>(std::vector<Vec4>{Vec4(1, 2, 3, 1)});
    Camera c;
    EXPECT_THROW(frameSphere(c, boundingSphere(m), viewDirection(0, 0), 1.1), InputError);
    EXPECT_THROW(boundingSphere(Mesh{}), InputError);
}

} // namespace
} // namespace rf
