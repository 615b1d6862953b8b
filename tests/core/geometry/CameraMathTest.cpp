// Camera basis u, v, n, the projections (x_p = x/(z/d), fovy, orthographic) and camera errors.
#include "core/geometry/CameraMath.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rf {
namespace {

void expectVecNear(const Vec3& a, const Vec3& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

Vec3 project(const Mat4& m, const Vec3& p) {
    const Vec4 c = m * Vec4(p, 1.0);
    return Vec3(c) / c.w;
}

Camera makeCamera(Vec3 eye, Vec3 target, Vec3 up) {
    Camera c;
    c.eye = eye;
    c.target = target;
    c.up = up;
    return c;
}

TEST(CameraMath, BasisDefaultCamera) {
    Camera c = makeCamera(Vec3(0, 0, 5), Vec3(0), Vec3(0, 1, 0));
    finalizeCamera(c);
    EXPECT_EQ(c.n, Vec3(0, 0, 1));
    EXPECT_EQ(c.u, Vec3(1, 0, 0));
    EXPECT_EQ(c.v, Vec3(0, 1, 0));
    // The eye goes to the origin, the target to (0, 0, −5).
    expectVecNear(Vec3(c.cameraFromWorld * Vec4(c.eye, 1)), Vec3(0), 0);
    expectVecNear(Vec3(c.cameraFromWorld * Vec4(c.target, 1)), Vec3(0, 0, -5), 0);
}

TEST(CameraMath, BasisLookingDownX) {
    // Eye on +x looking at the origin, up = z: n = +x, u = z × x = +y, v = x × y = +z.
    Camera c = makeCamera(Vec3(3, 0, 0), Vec3(0), Vec3(0, 0, 1));
    finalizeCamera(c);
    EXPECT_EQ(c.n, Vec3(1, 0, 0));
    EXPECT_EQ(c.u, Vec3(0, 1, 0));
    EXPECT_EQ(c.v, Vec3(0, 0, 1));
}

// An up vector almost, but not quite, along the view direction still defines the basis:
// (0, 1, 1e-9) looking down −y is 1e-9 rad from parallel, far above the rounding of the
// cross product; the tiny component alone gives the screen's up. The tolerance is relative.
TEST(CameraMath, UpNearlyAlongTheViewDirection) {
    for (double scale : {1.0, 1e6, 1e-6}) {
        Camera c = makeCamera(Vec3(0, 10, 0), Vec3(0), scale * Vec3(0, 1, 1e-9));
        finalizeCamera(c);
        EXPECT_EQ(c.n, Vec3(0, 1, 0));
        EXPECT_EQ(c.u, Vec3(-1, 0, 0));
        EXPECT_EQ(c.v, Vec3(0, 0, 1));
    }
    Camera tooClose = makeCamera(Vec3(0, 10, 0), Vec3(0), Vec3(0, 1, 1e-11));
    EXPECT_THROW(finalizeCamera(tooClose), InputError);
}

// Both sides of the tolerance, sin θ ≥ 1e-10 between up and the view direction, with sin θ
// taken from a long double evaluation of |up × d| / (|up| |d|) (independent of the code): a
// margin of 1 % either side of the boundary, in several directions and at magnitudes from
// 1e-300 to 1e300 of up and of eye − target (whose squares would underflow or overflow).
TEST(CameraMath, UpToleranceIsRelativeAndHoldsOnBothSides) {
    using LD = long double;
    const auto sine = [](const Vec3& a, const Vec3& b) {
        const LD ax = a.x, ay = a.y, az = a.z, bx = b.x, by = b.y, bz = b.z;
        const LD cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
        return std::sqrt(cx * cx + cy * cy + cz * cz) /
               (std::sqrt(ax * ax + ay * ay + az * az) * std::sqrt(bx * bx + by * by + bz * bz));
    };
    int accepted = 0, refused = 0;
    for (Vec3 dir : {Vec3(0, -1, 0), Vec3(0.6, 0, -0.8), Vec3(1, 2, -3)})
        for (Vec3 side : {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0.3, -0.4, 0.5)})
            for (double margin : {1.01, 0.99})
                for (double upScale : {1.0, 1e-300, 1e300, 3e-7})
                    for (double distScale : {1.0, 1e-290, 1e290}) {
                        const Vec3 d = glm::normalize(dir);
                        const Vec3 perp = glm::normalize(side - glm::dot(side, d) * d);
                        if (!isFinite(perp))
                            continue;
                        const Vec3 up = upScale * (-d + 1e-10 * margin * perp);
                        const Vec3 eye = distScale * Vec3(0.5, 0.25, 2.0);
                        const Vec3 target = eye + distScale * dir;
                        const LD sinTheta = sine(up, target - eye);
                        ASSERT_NEAR(double(sinTheta), 1e-10 * margin, 1e-13);
                        Camera c = makeCamera(eye, target, up);
                        if (margin > 1) {
                            EXPECT_NO_THROW(finalizeCamera(c))
                                << "sin " << double(sinTheta) << " scale " << upScale << ", "
                                << distScale;
                            // The basis is orthonormal and looks along dir.
                            EXPECT_NEAR(glm::dot(c.n, d), -1.0, 1e-15);
                            EXPECT_NEAR(glm::dot(c.u, c.n), 0.0, 1e-15);
                            EXPECT_NEAR(glm::length(c.u), 1.0, 1e-15);
                            ++accepted;
                        } else {
                            EXPECT_THROW(finalizeCamera(c), InputError)
                                << "sin " << double(sinTheta) << " scale " << upScale << ", "
                                << distScale;
                            ++refused;
                        }
                    }
    EXPECT_GT(accepted, 50);
    EXPECT_GT(refused, 50);
}

TEST(CameraMath, BasisOblique) {
    // eye (1,2,3), target (4,6,3): n = −(3,4,0)/5; up (0,0,1) not perpendicular to n is fine:
    // u = normalize(up × n) = (4,−3,0)/5, v = n × u = (0,0,1).
    Camera c = makeCamera(Vec3(1, 2, 3), Vec3(4, 6, 3), Vec3(0, 0.5, 2));
    finalizeCamera(c);
    expectVecNear(c.n, Vec3(-0.6, -0.8, 0), 1e-15);
    // up' = normalize(0, 0.5, 2); up' × n, normalized.
    const Vec3 u = glm::normalize(glm::cross(Vec3(0, 0.5, 2), Vec3(-0.6, -0.8, 0)));
    expectVecNear(c.u, u, 1e-15);
    expectVecNear(c.v, glm::cross(c.n, c.u), 1e-15);
    // Orthonormal and right-handed.
    EXPECT_NEAR(glm::dot(c.u, c.v), 0.0, 1e-15);
    EXPECT_NEAR(glm::dot(c.u, c.n), 0.0, 1e-15);
    EXPECT_NEAR(glm::dot(c.v, c.n), 0.0, 1e-15);
    expectVecNear(glm::cross(c.u, c.v), c.n, 1e-15);
    // The row form of the lecture: p_camera = (u·(p − eye), v·(p − eye), n·(p − eye)).
    const Vec3 p(7, -2, 9);
    expectVecNear(
        Vec3(c.cameraFromWorld * Vec4(p, 1)),
        Vec3(glm::dot(c.u, p - c.eye), glm::dot(c.v, p - c.eye), glm::dot(c.n, p - c.eye)), 1e-14);
    // The target is straight ahead.
    const Vec3 t(c.cameraFromWorld * Vec4(c.target, 1));
    expectVecNear(t, Vec3(0, 0, -5), 1e-14);
}

TEST(CameraMath, LectureProjectToPlane) {
    // x_p = x/(z/d): the point (2, 1) at distance 4 onto the plane d = 2 → (1, 0.5).
    EXPECT_EQ(projectToPlane(Vec3(2, 1, -4), 2.0), Vec3(1, 0.5, -2));
    // On the plane itself nothing moves; twice as far, half as big.
    EXPECT_EQ(projectToPlane(Vec3(3, -1, -2), 2.0), Vec3(3, -1, -2));
    EXPECT_EQ(projectToPlane(Vec3(3, -1, -4), 2.0), Vec3(1.5, -0.5, -2));
    EXPECT_THROW(projectToPlane(Vec3(1, 1, 0), 2.0), InputError);
    EXPECT_THROW(projectToPlane(Vec3(1, 1, -1), 0.0), InputError);
    EXPECT_THROW(projectToPlane(Vec3(1, std::nan(""), -1), 1.0), InputError);
}

TEST(CameraMath, PerspectiveByDMatchesProjectToPlane) {
    Camera c = makeCamera(Vec3(0, 0, 5), Vec3(0), Vec3(0, 1, 0));
    c.d = 2.0;
    c.left = -1.5;
    c.right = 2.5;
    c.bottom = -1.0;
    c.top = 1.0;
    c.near = 0.5;
    c.far = 50.0;
    finalizeCamera(c);
    for (const Vec3& p : {Vec3(0.3, -0.2, -3), Vec3(4, 2, -10), Vec3(-1, 1, -0.7)}) {
        const Vec3 ndc = project(c.clipFromCamera, p);
        const Vec3 onPlane = projectToPlane(p, c.d);
        // NDC back to the window on the plane z = −d.
        const double xp = c.left + (ndc.x + 1) / 2 * (c.right - c.left);
        const double yp = c.bottom + (ndc.y + 1) / 2 * (c.top - c.bottom);
        EXPECT_NEAR(xp, onPlane.x, 1e-14);
        EXPECT_NEAR(yp, onPlane.y, 1e-14);
    }
    // Window corners on the plane map to the NDC corners; near → −1, far → +1.
    const Vec3 low = project(c.clipFromCamera, Vec3(c.left, c.bottom, -c.d));
    EXPECT_NEAR(low.x, -1.0, 1e-15);
    EXPECT_NEAR(low.y, -1.0, 1e-15);
    const Vec3 corner = project(c.clipFromCamera, Vec3(c.right, c.top, -c.d));
    EXPECT_NEAR(corner.x, 1.0, 1e-15);
    EXPECT_NEAR(corner.y, 1.0, 1e-15);
    EXPECT_NEAR(project(c.clipFromCamera, Vec3(0, 0, -c.near)).z, -1.0, 1e-15);
    EXPECT_NEAR(project(c.clipFromCamera, Vec3(0, 0, -c.far)).z, 1.0, 1e-13);
}

TEST(CameraMath, PerspectiveByFovy) {
    Camera c = makeCamera(Vec3(0, 0, 5), Vec3(0), Vec3(0, 1, 0));
    c.fovyDeg = 90.0;
    c.width = 200;
    c.height = 100;
    c.near = 1.0;
    c.far = 10.0;
    finalizeCamera(c);
    // tan(45°) = 1: top = near = 1, right = 2 (aspect 2).
    EXPECT_NEAR(c.top, 1.0, 1e-15);
    EXPECT_NEAR(c.right, 2.0, 1e-15);
    EXPECT_EQ(c.bottom, -c.top);
    EXPECT_EQ(c.left, -c.right);
    // Against glm::perspective (the usual OpenGL matrix).
    const Mat4 ref = glm::perspective(glm::radians(90.0), 2.0, 1.0, 10.0);
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            EXPECT_NEAR(c.clipFromCamera[col][row], ref[col][row], 1e-15);
    // A point on the 45° edge of the view at any depth lands on NDC y = 1.
    EXPECT_NEAR(project(c.clipFromCamera, Vec3(0, 7, -7)).y, 1.0, 1e-15);
    EXPECT_NEAR(project(c.clipFromCamera, Vec3(14, 0, -7)).x, 1.0, 1e-15);
}

TEST(CameraMath, Orthographic) {
    Camera c = makeCamera(Vec3(0, 0, 5), Vec3(0), Vec3(0, 1, 0));
    c.projection = ProjectionKind::Orthographic;
    c.left = -4;
    c.right = 4;
    c.bottom = -3;
    c.top = 3;
    c.near = -1.0; // allowed for orthographic
    c.far = 9.0;
    finalizeCamera(c);
    const Mat4 ref = glm::ortho(-4.0, 4.0, -3.0, 3.0, -1.0, 9.0);
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row)
            EXPECT_NEAR(c.clipFromCamera[col][row], ref[col][row], 1e-15);
    // Parallel projection: x_ndc does not depend on depth.
    EXPECT_EQ(project(c.clipFromCamera, Vec3(2, 1.5, -1)).x, 0.5);
    EXPECT_EQ(project(c.clipFromCamera, Vec3(2, 1.5, -8)).x, 0.5);
    EXPECT_EQ(project(c.clipFromCamera, Vec3(2, 1.5, -8)).y, 0.5);
    EXPECT_NEAR(project(c.clipFromCamera, Vec3(0, 0, 1)).z, -1.0, 1e-15);
    EXPECT_NEAR(project(c.clipFromCamera, Vec3(0, 0, -9)).z, 1.0, 1e-15);
}

struct CameraCase {
    const char* name;
    void (*edit)(Camera&);
    const char* reason;
};

class CameraErrors : public testing::TestWithParam<CameraCase> {};

TEST_P(CameraErrors, ThrowInputErrorWithClearMessage) {
    Camera c;
    GetParam().edit(c);
    try {
        finalizeCamera(c);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("camera: ", 0), 0u) << message;
        EXPECT_NE(message.find(GetParam().reason), std::string::npos) << message;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CameraErrors,
    testing::Values(
        CameraCase{"UpParallel", [](Camera& c) { c.up = Vec3(0, 0, 2); }, "parallel"},
        CameraCase{"UpAntiParallel", [](Camera& c) { c.up = Vec3(0, 0, -1); }, "parallel"},
        CameraCase{"UpZero", [](Camera& c) { c.up = Vec3(0); }, "zero vector"},
        CameraCase{"EyeIsTarget", [](Camera& c) { c.target = c.eye; }, "same point"},
        CameraCase{"NearZero", [](Camera& c) { c.near = 0.0; }, "near must be > 0"},
        CameraCase{"NearNegative", [](Camera& c) { c.near = -1.0; }, "near must be > 0"},
        CameraCase{"NearEqualsFar", [](Camera& c) { c.near = c.far = 10.0; }, "smaller than far"},
        CameraCase{"NearBeyondFar",
                   [](Camera& c) {
                       c.near = 20.0;
                       c.far = 10.0;
                   },
                   "smaller than far"},
        CameraCase{"OrthoNearBeyondFar",
                   [](Camera& c) {
                       c.projection = ProjectionKind::Orthographic;
                       c.near = 5;
                       c.far = -5;
                   },
                   "smaller than far"},
        CameraCase{"FovyZero", [](Camera& c) { c.fovyDeg = 0.0; }, "fovy must be in (0, 180)"},
        CameraCase{"Fovy180", [](Camera& c) { c.fovyDeg = 180.0; }, "fovy must be in (0, 180)"},
        CameraCase{"FovyNegative", [](Camera& c) { c.fovyDeg = -30.0; }, "fovy"},
        CameraCase{"DNegative", [](Camera& c) { c.d = -1.0; }, "d must be > 0"},
        CameraCase{"WidthZero", [](Camera& c) { c.width = 0; }, "at least 1 × 1"},
        CameraCase{"HeightNegative", [](Camera& c) { c.height = -4; }, "at least 1 × 1"},
        CameraCase{"EmptyWindow",
                   [](Camera& c) {
                       c.projection = ProjectionKind::Orthographic;
                       c.left = c.right = 1.0;
                   },
                   "is empty"},
        CameraCase{"NaNEye", [](Camera& c) { c.eye.x = std::nan(""); }, "finite"},
        CameraCase{"InfFar", [](Camera& c) { c.far = INFINITY; }, "finite"}),
    [](const testing::TestParamInfo<CameraCase>& p) { return std::string(p.param.name); });

} // namespace
} // namespace rf
