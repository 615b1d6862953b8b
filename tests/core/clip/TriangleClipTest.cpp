// Sutherland–Hodgman triangle clipping in clip space (full volume, guard band) and camera space
// (perspective and orthographic frusta): invariants, analytic cases, long double reference.
#include "core/clip/TriangleClip.h"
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

using Tri4 = std::array<Vec4, 3>;
using Tri3 = std::array<Vec3, 3>;

// ---- analytic cases ----------------------------------------------------------------------

TEST(ClipTriangleHomogeneous, InsideIsUnchangedAndSharesCorners) {
    const Tri4 t{Vec4(-0.5, -0.5, 0, 1), Vec4(0.5, -0.5, 0.2, 1), Vec4(0, 1, -1, 1)};
    const ClippedPolygon p = clipTriangleHomogeneous(t);
    EXPECT_EQ(p.outcome, ClipOutcome::TrivialAccept);
    ASSERT_EQ(p.count, 3);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(p.vertices[size_t(i)].position, t[size_t(i)]);
        EXPECT_EQ(p.vertices[size_t(i)].corner, i);
        EXPECT_EQ(p.vertices[size_t(i)].bary[i], 1.0);
    }
}

TEST(ClipTriangleHomogeneous, RightPlaneCutExact) {
    // (0,0) (3,0) (0,1) at w = 1, z = 0, cut by x = w = 1: the edges from (3,0) meet x = 1 at
    // t = 2/3 towards (0,0) → (1, 0), and towards (0,1) → (1, 2/3). Weights follow.
    const Tri4 t{Vec4(0, 0, 0, 1), Vec4(3, 0, 0, 1), Vec4(0, 1, 0, 1)};
    const ClippedPolygon p = clipTriangleHomogeneous(t);
    EXPECT_EQ(p.outcome, ClipOutcome::Clipped);
    ASSERT_EQ(p.count, 4);
    EXPECT_EQ(p.vertices[0].position, t[0]);
    EXPECT_EQ(p.vertices[0].corner, 0);
    EXPECT_EQ(p.vertices[1].position.x, 1.0);
    EXPECT_EQ(p.vertices[1].position.y, 0.0);
    // Tolerance: one rounding of t = 2/3 and one of the lerp (2 ulp at 2/3).
    const double ulp2 = 2.3e-16;
    EXPECT_NEAR(p.vertices[1].bary.x, 2.0 / 3.0, ulp2);
    EXPECT_NEAR(p.vertices[1].bary.y, 1.0 / 3.0, ulp2);
    EXPECT_EQ(p.vertices[2].position.x, 1.0);
    EXPECT_NEAR(p.vertices[2].position.y, 2.0 / 3.0, ulp2);
    EXPECT_NEAR(p.vertices[2].bary.y, 1.0 / 3.0, ulp2);
    EXPECT_NEAR(p.vertices[2].bary.z, 2.0 / 3.0, ulp2);
    EXPECT_EQ(p.vertices[3].position, t[2]);
    EXPECT_EQ(p.vertices[3].corner, 2);
    EXPECT_EQ(p.triangleCount(), 2);
}

TEST(ClipTriangleHomogeneous, OutsideAndBehindTheEye) {
    // All three beyond x = w: trivially rejected.
    const Tri4 right{Vec4(2, 0, 0, 1), Vec4(3, 0, 0, 1), Vec4(2, 1, 0, 1)};
    EXPECT_EQ(clipTriangleHomogeneous(right).outcome, ClipOutcome::TrivialReject);
    EXPECT_EQ(clipTriangleHomogeneous(right).count, 0);
    // Behind the eye (every w < 0): nothing survives.
    const Tri4 behind{Vec4(0, 0, 0, -1), Vec4(0.5, 0, 0.2, -2), Vec4(0, 0.5, -0.2, -0.5)};
    EXPECT_EQ(clipTriangleHomogeneous(behind).count, 0);
    // One vertex on the plane, the others outside: only a point touches, rejected.
    const Tri4 touch{Vec4(1, 0, 0, 1), Vec4(2, 0.5, 0, 1), Vec4(2, -0.5, 0, 1)};
    const ClippedPolygon p = clipTriangleHomogeneous(touch);
    EXPECT_EQ(p.outcome, ClipOutcome::Rejected);
    EXPECT_EQ(p.count, 0);
    // An edge lying in the plane x = w: on the boundary is inside.
    const Tri4 edge{Vec4(1, -1, 0, 1), Vec4(1, 1, 0, 1), Vec4(0, 0, 0, 1)};
    EXPECT_EQ(clipTriangleHomogeneous(edge).outcome, ClipOutcome::TrivialAccept);
}

TEST(ClipTriangleHomogeneous, VertexNearWZero) {
    for (double w0 : {1e-7, 1e-8, 0.0, -1e-8, -1e-7}) {
        for (double x0 : {0.0, 0.5}) {
            const Tri4 t{Vec4(x0, 0, 0, w0), Vec4(0.5, -0.5, 0.5, 1), Vec4(-0.5, 0.5, -0.5, 1)};
            for (Precision pr : {Precision::Float64, Precision::Float32}) {
                const ClippedPolygon p = clipTriangleHomogeneous(t, kClipPlanesAll, pr);
                ASSERT_GE(p.count, 3) << "w0 " << w0 << " x0 " << x0;
                for (const ClipVertex& v : p.view()) {
                    ASSERT_GE(v.position.w, kDefaultWEpsilon * (1 - 1e-6));
                    const Vec3 ndc = Vec3(v.position) / v.position.w;
                    ASSERT_TRUE(isFinite(ndc));
                    for (int k = 0; k < 3; ++k)
                        ASSERT_LE(std::abs(ndc[k]), 1.0 + 1e-6) << "w0 " << w0;
                }
            }
        }
    }
    // w = +1e-8 at x = y = z = 0 is inside (the apex side of the volume) and kept unchanged.
    const Tri4 t{Vec4(0, 0, 0, 1e-8), Vec4(0.5, -0.5, 0.5, 1), Vec4(-0.5, 0.5, -0.5, 1)};
    EXPECT_EQ(clipTriangleHomogeneous(t).outcome, ClipOutcome::TrivialAccept);
}

TEST(ClipTriangleHomogeneous, GuardBandKeepsWhatTheFullClipCuts) {
    const Tri4 t{Vec4(0, 0, 0, 1), Vec4(1.5, 0, 0, 1), Vec4(0, 1.5, 0, 1)};
    EXPECT_EQ(clipTriangleHomogeneous(t).outcome, ClipOutcome::Clipped);
    EXPECT_EQ(clipTriangleGuardBand(t, 2.0).outcome, ClipOutcome::TrivialAccept);
    // Beyond the guard band the cut is at x = g·w.
    const Tri4 far{Vec4(0, 0, 0, 1), Vec4(4, 0, 0, 1), Vec4(0, 1, 0, 1)};
    const ClippedPolygon p = clipTriangleGuardBand(far, 2.0);
    ASSERT_EQ(p.count, 4);
    EXPECT_EQ(p.vertices[1].position.x, 2.0);
    EXPECT_EQ(p.vertices[2].position.x, 2.0);
    EXPECT_THROW(clipTriangleGuardBand(t, 0.5), InputError);
}

TEST(ClipTriangleHomogeneous, HugeAndNonFinite) {
    const Tri4 t{Vec4(1e30, 0, 0, 1), Vec4(0, 0.5, 0, 1), Vec4(0, -0.5, 0, 1)};
    for (Precision pr : {Precision::Float64, Precision::Float32}) {
        const ClippedPolygon p = clipTriangleHomogeneous(t, kClipPlanesAll, pr);
        ASSERT_EQ(p.count, 4);
        for (const ClipVertex& v : p.view()) {
            EXPECT_TRUE(isFinite(v.position));
            EXPECT_LE(v.position.x, v.position.w);
        }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const Tri4 bad{Vec4(0, 0, 0, 1), Vec4(0, nan, 0, 1), Vec4(1, 0, 0, 1)};
    try {
        clipTriangleHomogeneous(bad);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("pClip[1].y"), std::string::npos) << e.what();
    }
    const Tri4 inf{Vec4(0, 0, 0, 1), Vec4(0, 0, 0, 1), Vec4(0, 0, 0, HUGE_VAL)};
    EXPECT_THROW(clipTriangleHomogeneous(inf), InputError);
    const Tri4 tooBigForFloat{Vec4(1e39, 0, 0, 1), Vec4(0, 0, 0, 1), Vec4(0, 1, 0, 1)};
    EXPECT_THROW(clipTriangleHomogeneous(tooBigForFloat, kClipPlanesAll, Precision::Float32),
                 InputError);
}

TEST(ClipTriangleFrustum, LectureNearFarPlanes) {
    // The lecture's P0P1 as a triangle edge against near 1 / far 2 (z = −1, z = −2): the cuts
    // land at x = 1.125 (t = 0.25) and x = 1.375 (t = 0.75).
    const Frustum f = makeOrthographicFrustum(-10, 10, -10, 10, 1.0, 2.0);
    const Tri3 t{Vec3(1.0, 0.0, -0.5), Vec3(1.5, 0.0, -2.5), Vec3(1.5, 1.0, -2.5)};
    const ClippedPolygon p = clipTriangleFrustum(t, f);
    EXPECT_EQ(p.outcome, ClipOutcome::Clipped);
    bool sawNear = false, sawFar = false;
    for (const ClipVertex& v : p.view()) {
        if (v.position == Vec4(1.125, 0.0, -1.0, 1.0))
            sawNear = true;
        if (v.position == Vec4(1.375, 0.0, -2.0, 1.0))
            sawFar = true;
        EXPECT_GE(-v.position.z, 1.0);
        EXPECT_LE(-v.position.z, 2.0);
    }
    EXPECT_TRUE(sawNear);
    EXPECT_TRUE(sawFar);
}

TEST(ClipTriangleFrustum, BuildersAndOutcodes) {
    const Frustum f = makePerspectiveFrustum(90.0, 2.0, 1.0, 10.0);
    EXPECT_EQ(outcodeFrustum({0, 0, -5}, f), 0u);
    EXPECT_EQ(outcodeFrustum({0, 0, -0.5}, f), kOut3Near);
    EXPECT_EQ(outcodeFrustum({0, 0, -11}, f), kOut3Far);
    // Behind the eye: in front of the near plane and outside all four side planes (they
    // cross at the eye).
    EXPECT_EQ(outcodeFrustum({0, 0, 1}, f),
              kOut3Near | kOut3Left | kOut3Right | kOut3Bottom | kOut3Top);
    EXPECT_EQ(outcodeFrustum({0, 5.1, -5}, f), kOut3Top);
    EXPECT_EQ(outcodeFrustum({0, 4.9, -5}, f), 0u);
    EXPECT_EQ(outcodeFrustum({-10.1, 0, -5}, f), kOut3Left); // |x| ≤ aspect·tan(45°)·5
    EXPECT_EQ(outcodeFrustum({9.9, 0, -5}, f), 0u);
    const Frustum w = makeWindowFrustum(-1, 3, -1, 1, 1, 10);
    EXPECT_EQ(outcodeFrustum({2.9, 0, -1}, w), 0u);
    EXPECT_EQ(outcodeFrustum({3.1, 0, -1}, w), kOut3Right);
    EXPECT_EQ(outcodeFrustum({5.9, 0, -2}, w), 0u);
    EXPECT_THROW(makePerspectiveFrustum(0, 1, 1, 2), InputError);
    EXPECT_THROW(makePerspectiveFrustum(60, 1, 0, 2), InputError);
    EXPECT_THROW(makePerspectiveFrustum(60, 1, 2, 1), InputError);
    EXPECT_THROW(makeOrthographicFrustum(1, -1, 0, 1, 0, 1), InputError);
}

// ---- every variant against a long double reference -------------------------------------

enum class Kind { Homogeneous, GuardBand, Perspective, Orthographic };

struct TriVariant {
    Kind kind;
    Precision precision;
    std::string name() const {
        const char* k = kind == Kind::Homogeneous   ? "Homogeneous"
                        : kind == Kind::GuardBand   ? "GuardBand"
                        : kind == Kind::Perspective ? "FrustumPerspective"
                                                    : "FrustumOrthographic";
        return std::string(k) + (precision == Precision::Float32 ? "Float32" : "Float64");
    }
    bool cameraSpace() const { return kind == Kind::Perspective || kind == Kind::Orthographic; }
};

constexpr double kGuard = 2.0;

Frustum variantFrustum(Kind kind) {
    return kind == Kind::Perspective ? makePerspectiveFrustum(60.0, 1.5, 0.5, 20.0)
                                     : makeOrthographicFrustum(-2, 2, -1.5, 1.5, 0.5, 20.0);
}

ClippedPolygon runTri(const TriVariant& v, const Tri4& t) {
    if (v.cameraSpace()) {
        const Tri3 c{Vec3(t[0]), Vec3(t[1]), Vec3(t[2])};
        return clipTriangleFrustum(c, variantFrustum(v.kind), v.precision);
    }
    if (v.kind == Kind::GuardBand)
        return clipTriangleGuardBand(t, kGuard, v.precision);
    return clipTriangleHomogeneous(t, kClipPlanesAll, v.precision);
}

using LD = long double;
using LD4 = std::array<LD, 4>;
using PlaneLD = std::function<LD(const LD4&)>;

std::vector<PlaneLD> referencePlanes(const TriVariant& v) {
    std::vector<PlaneLD> planes;
    if (v.cameraSpace()) {
        for (Vec4 q : variantFrustum(v.kind).planes) {
            if (v.precision == Precision::Float32)
                q = Vec4(Vec4f(q)); // the float path rounds its plane coefficients too
            planes.push_back([q](const LD4& p) {
                return LD(q.x) * p[0] + LD(q.y) * p[1] + LD(q.z) * p[2] + LD(q.w);
            });
        }
        return planes;
    }
    const LD g = v.kind == Kind::GuardBand ? LD(kGuard) : LD(1);
    planes.push_back([](const LD4& p) { return p[3] - LD(kDefaultWEpsilon); });
    planes.push_back([](const LD4& p) { return p[3] + p[2]; });
    planes.push_back([](const LD4& p) { return p[3] - p[2]; });
    for (int axis = 0; axis < 2; ++axis) {
        planes.push_back([g, axis](const LD4& p) { return g * p[3] + p[size_t(axis)]; });
        planes.push_back([g, axis](const LD4& p) { return g * p[3] - p[size_t(axis)]; });
    }
    return planes;
}

struct RefVertex {
    LD4 p;
    std::array<LD, 3> b;
};

/// Plain Sutherland–Hodgman in long double, no snapping: the reference polygon.
std::vector<RefVertex> referenceClip(const TriVariant& v, const Tri4& t) {
    std::vector<RefVertex> poly;
    for (int i = 0; i < 3; ++i) {
        RefVertex r{{t[size_t(i)].x, t[size_t(i)].y, t[size_t(i)].z, t[size_t(i)].w}, {0, 0, 0}};
        if (v.cameraSpace())
            r.p[3] = 1;
        r.b[size_t(i)] = 1;
        poly.push_back(r);
    }
    for (const PlaneLD& plane : referencePlanes(v)) {
        std::vector<RefVertex> next;
        for (size_t i = 0; i < poly.size(); ++i) {
            const RefVertex& a = poly[i];
            const RefVertex& b = poly[(i + 1) % poly.size()];
            const LD da = plane(a.p), db = plane(b.p);
            if (da >= 0)
                next.push_back(a);
            if ((da >= 0) != (db >= 0)) {
                const LD s = da / (da - db);
                RefVertex c;
                for (size_t k = 0; k < 4; ++k)
                    c.p[k] = a.p[k] + s * (b.p[k] - a.p[k]);
                for (size_t k = 0; k < 3; ++k)
                    c.b[k] = a.b[k] + s * (b.b[k] - a.b[k]);
                next.push_back(c);
            }
        }
        poly.swap(next);
        if (poly.empty())
            break;
    }
    return poly;
}

using Pt = std::array<double, 2>; // (b1, b2): a point of the triangle's own parameter plane

double segmentDistance(const Pt& q, const Pt& a, const Pt& b) {
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double len2 = ex * ex + ey * ey;
    double s = len2 > 0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2 : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    return std::hypot(q[0] - a[0] - s * ex, q[1] - a[1] - s * ey);
}

/// Distance from q to a convex polygon that winds like the input triangle (counter-clockwise
/// in (b1, b2)); 0 inside.
double polygonDistance(const Pt& q, const std::vector<Pt>& poly) {
    if (poly.empty())
        return std::numeric_limits<double>::infinity();
    bool inside = poly.size() >= 3;
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < poly.size(); ++i) {
        const Pt& a = poly[i];
        const Pt& b = poly[(i + 1) % poly.size()];
        const double cross = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0]);
        inside = inside && cross >= 0;
        d = std::min(d, segmentDistance(q, a, b));
    }
    return inside ? 0.0 : d;
}

double hausdorff(const std::vector<Pt>& a, const std::vector<Pt>& b) {
    double h = 0;
    for (const Pt& q : a)
        h = std::max(h, polygonDistance(q, b));
    for (const Pt& q : b)
        h = std::max(h, polygonDistance(q, a));
    return h;
}

double areaOf(const std::vector<Pt>& poly) {
    double a = 0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const Pt& p = poly[i];
        const Pt& q = poly[(i + 1) % poly.size()];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return 0.5 * a;
}

Vec4 randomVertex(std::mt19937_64& rng, const TriVariant& v) {
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    if (v.cameraSpace())
        return Vec4(u(rng), u(rng), std::uniform_real_distribution<double>(-25.0, 2.0)(rng), 1);
    return Vec4(u(rng), u(rng), u(rng), std::uniform_real_distribution<double>(-1.0, 3.0)(rng));
}

/// How far a vertex is outside: clip space in units of |w|; camera space (general planes, no
/// snap) in units of the triangle's coordinate scale, since a cut moves by ε·|edge|.
double worstViolation(const TriVariant& v, const Vec4& p, double scale) {
    double worst = 0;
    if (v.cameraSpace()) {
        for (const Vec4& q : variantFrustum(v.kind).planes) {
            const double d = q.x * p.x + q.y * p.y + q.z * p.z + q.w;
            worst = std::max(worst, -d / (glm::length(Vec3(q)) * scale));
        }
        return worst;
    }
    const double g = v.kind == Kind::GuardBand ? kGuard : 1.0;
    const double w = std::abs(p.w);
    worst = std::max({worst, (std::abs(p.x) - g * p.w) / w, (std::abs(p.y) - g * p.w) / w,
                      (std::abs(p.z) - p.w) / w});
    return worst;
}

class TriangleClipVariant : public ::testing::TestWithParam<TriVariant> {};

TEST_P(TriangleClipVariant, MatchesLongDoubleReference) {
    const TriVariant v = GetParam();
    const bool f32 = v.precision == Precision::Float32;
    // Errors are measured in the triangle's barycentric plane (weights are scale-free), as the
    // Hausdorff distance between the clipped and the reference polygon; a few roundings of
    // each cut t, compounded over up to seven planes.
    const double tol = f32 ? 4e-6 : 8e-15;
    std::mt19937_64 rng(42);
    double maxErr = 0, maxPosErr = 0, maxViolation = 0;
    int clipped = 0, maxCount = 0;
    for (int i = 0; i < 5000; ++i) {
        Tri4 t{randomVertex(rng, v), randomVertex(rng, v), randomVertex(rng, v)};
        if (f32)
            for (Vec4& p : t)
                p = Vec4(Vec4f(p));
        const ClippedPolygon p = runTri(v, t);
        const std::vector<RefVertex> ref = referenceClip(v, t);
        std::vector<Pt> got, want;
        for (const ClipVertex& c : p.view())
            got.push_back({c.bary.y, c.bary.z});
        for (const RefVertex& r : ref)
            want.push_back({double(r.b[1]), double(r.b[2])});
        const double refArea = ref.size() >= 3 ? areaOf(want) : 0.0;
        if (p.count == 0) {
            ASSERT_LE(refArea, 10 * tol) << v.name() << " case " << i << ": lost a polygon";
            continue;
        }
        ASSERT_GE(p.count, 3);
        ASSERT_LE(p.count, kMaxClipVertices);
        maxCount = std::max(maxCount, p.count);
        clipped += p.outcome == ClipOutcome::Clipped;
        if (ref.size() >= 3)
            maxErr = std::max(maxErr, hausdorff(got, want));
        else
            ASSERT_LE(std::abs(areaOf(got)), 10 * tol) << v.name() << " case " << i;
        // Invariants: weights sum to 1, the position is the weighted input (up to the snap),
        // every vertex is inside, the clipped polygon is no larger than the triangle.
        double scale = 1;
        for (const Vec4& q : t)
            scale = std::max({scale, std::abs(q.x), std::abs(q.y), std::abs(q.z), std::abs(q.w)});
        for (const ClipVertex& c : p.view()) {
            ASSERT_NEAR(c.bary.x + c.bary.y + c.bary.z, 1.0, 10 * tol);
            Vec4 mix = c.bary.x * t[0] + c.bary.y * t[1] + c.bary.z * t[2];
            if (v.cameraSpace())
                mix.w = 1;
            for (int k = 0; k < 4; ++k)
                maxPosErr = std::max(maxPosErr, std::abs(mix[k] - c.position[k]) / scale);
            maxViolation = std::max(maxViolation, worstViolation(v, c.position, scale));
        }
        ASSERT_LE(areaOf(got), 0.5 + 10 * tol); // the whole triangle has area 1/2 in (b1, b2)
    }
    EXPECT_LE(maxErr, tol) << v.name();
    EXPECT_LE(maxPosErr, 10 * tol) << v.name();
    // Output inside the volume within 1e-6·|w| (clip space: exactly, the cuts snap); camera
    // space within a few roundings of the triangle's scale.
    EXPECT_LE(maxViolation, f32 ? 1e-6 : 1e-13) << v.name();
    EXPECT_GT(clipped, 1000);
    std::ostringstream s;
    s << "bary " << maxErr << ", position " << maxPosErr << ", outside " << maxViolation
      << ", max vertices " << maxCount;
    RecordProperty("max_error", s.str());
}

TEST_P(TriangleClipVariant, AreaAfterDivideNeverGrows) {
    // Front-facing cases in 2-D: all w > 0 (or in front of the camera), clipped area in NDC
    // (camera-space: the triangle's own 3-D area) ≤ the input triangle's.
    const TriVariant v = GetParam();
    std::mt19937_64 rng(99);
    auto area2D = [](const std::vector<Vec2>& poly) {
        double a = 0;
        for (size_t i = 0; i < poly.size(); ++i)
            a += poly[i].x * poly[(i + 1) % poly.size()].y -
                 poly[(i + 1) % poly.size()].x * poly[i].y;
        return 0.5 * std::abs(a);
    };
    auto area3D = [](const std::vector<Vec3>& poly) {
        Vec3 n(0.0);
        for (size_t i = 1; i + 1 < poly.size(); ++i)
            n += glm::cross(poly[i] - poly[0], poly[i + 1] - poly[0]);
        return 0.5 * glm::length(n);
    };
    int checked = 0;
    for (int i = 0; i < 3000; ++i) {
        Tri4 t{randomVertex(rng, v), randomVertex(rng, v), randomVertex(rng, v)};
        if (!v.cameraSpace())
            for (Vec4& p : t)
                p.w = std::abs(p.w) + 0.05;
        const ClippedPolygon p = runTri(v, t);
        if (p.count == 0)
            continue;
        ++checked;
        if (v.cameraSpace()) {
            std::vector<Vec3> in{Vec3(t[0]), Vec3(t[1]), Vec3(t[2])}, out;
            for (const ClipVertex& c : p.view())
                out.push_back(Vec3(c.position));
            ASSERT_LE(area3D(out), area3D(in) * (1 + 1e-6) + 1e-12) << v.name() << " " << i;
        } else {
            std::vector<Vec2> in, out;
            for (const Vec4& q : t)
                in.push_back(Vec2(q) / q.w);
            for (const ClipVertex& c : p.view())
                out.push_back(Vec2(c.position) / c.position.w);
            ASSERT_LE(area2D(out), area2D(in) * (1 + 1e-6) + 1e-12) << v.name() << " " << i;
        }
    }
    EXPECT_GT(checked, 500);
}

TEST_P(TriangleClipVariant, InsideUnchangedOutsideEmpty) {
    const TriVariant v = GetParam();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 1000; ++i) {
        Tri4 t;
        for (Vec4& p : t) {
            if (v.cameraSpace()) {
                const double z = -0.6 - 19 * (u(rng) + 1) / 2.0; // near 0.5 .. far 20
                p = v.kind == Kind::Perspective ? Vec4(0.5 * u(rng) * -z, 0.4 * u(rng) * -z, z, 1)
                                                : Vec4(1.9 * u(rng), 1.4 * u(rng), z, 1);
            } else {
                const double w = 0.2 + u(rng) + 1;
                p = Vec4(u(rng) * w, u(rng) * w, u(rng) * w, w);
            }
        }
        const ClippedPolygon in = runTri(v, t);
        ASSERT_EQ(in.outcome, ClipOutcome::TrivialAccept) << v.name() << " " << i;
        for (int k = 0; k < 3; ++k)
            ASSERT_EQ(in.vertices[size_t(k)].position,
                      v.cameraSpace() ? Vec4(Vec3(t[size_t(k)]), 1.0) : t[size_t(k)]);
        // Shift the whole triangle beyond the right face.
        Tri4 out = t;
        for (Vec4& p : out)
            p.x = v.cameraSpace() ? 100 + std::abs(p.z) * 10 : 3 * std::abs(p.w) + 1;
        const ClippedPolygon o = runTri(v, out);
        ASSERT_EQ(o.outcome, ClipOutcome::TrivialReject) << v.name() << " " << i;
        ASSERT_EQ(o.count, 0);
    }
}

std::vector<TriVariant> allTriVariants() {
    std::vector<TriVariant> out;
    for (Kind k : {Kind::Homogeneous, Kind::GuardBand, Kind::Perspective, Kind::Orthographic})
        for (Precision p : {Precision::Float64, Precision::Float32})
            out.push_back({k, p});
    return out;
}

INSTANTIATE_TEST_SUITE_P(All, TriangleClipVariant, ::testing::ValuesIn(allTriVariants()),
                         [](const ::testing::TestParamInfo<TriVariant>& p) {
                             return p.param.name();
                         });

TEST(ClipTriangleHomogeneous, SharedEdgeGivesIdenticalCutPoints) {
    // Two triangles sharing the edge a–b that crosses x = w, listed in opposite directions:
    // the cut is measured from the inside end in both, so the points are bit-identical.
    const Vec4 a(0.3, 0.1, 0.2, 1.1), b(2.7, -0.4, 0.1, 0.9);
    const Tri4 t1{a, b, Vec4(0.1, 0.9, 0.0, 1.0)}, t2{b, a, Vec4(0.2, -0.9, 0.3, 1.2)};
    for (Precision pr : {Precision::Float64, Precision::Float32}) {
        const ClippedPolygon p1 = clipTriangleHomogeneous(t1, kClipPlanesAll, pr);
        const ClippedPolygon p2 = clipTriangleHomogeneous(t2, kClipPlanesAll, pr);
        auto cutOnEdge = [](const ClippedPolygon& p, int ia, int ib) {
            for (const ClipVertex& v : p.view())
                if (v.corner < 0 && v.bary[3 - ia - ib] == 0.0)
                    return v.position;
            return Vec4(std::nan(""));
        };
        const Vec4 c1 = cutOnEdge(p1, 0, 1), c2 = cutOnEdge(p2, 0, 1);
        EXPECT_TRUE(isFinite(c1));
        EXPECT_EQ(c1, c2);
    }
}

} // namespace
} // namespace rf
