// Clip-space depth (clipDepth, projectToClip): a vertex exactly on the near or far plane lands
// exactly on the clip boundary for every near < far, in float64 and float32, standard and
// reversed depth, perspective (fovy, d) and orthographic, and with an infinite far plane;
// between the planes the depth matches a long double evaluation to a few ulps.
#include "core/geometry/CameraMath.h"

#include "core/Error.h"
#include "core/clip/BatchClip.h"
#include "core/geometry/Viewport.h"
#include "core/raster/ZBuffer.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace rf {
namespace {

using LD = long double;

struct DepthCase {
    ProjectionKind projection;
    DepthRange range;
    bool byD; ///< perspective by plane distance d (else fovy)
    Precision precision;
    std::string name() const {
        std::string s = projection == ProjectionKind::Orthographic ? "Orthographic"
                        : byD                                      ? "PerspectiveByD"
                                                                   : "PerspectiveByFovy";
        s += range == DepthRange::Reversed ? "Reversed" : "Standard";
        return s + (precision == Precision::Float32 ? "Float32" : "Float64");
    }
};

Camera camera(const DepthCase& s, double n, double f, bool infinite = false) {
    Camera c;
    c.eye = Vec3(0.0);
    c.target = Vec3(0, 0, -1);
    c.up = Vec3(0, 1, 0);
    c.projection = s.projection;
    c.depth = s.range;
    c.near = n;
    c.far = f;
    c.infiniteFar = infinite;
    c.width = 64;
    c.height = 48;
    if (s.projection == ProjectionKind::Orthographic || s.byD) {
        c.d = s.projection == ProjectionKind::Perspective ? 2.5 : 0.0;
        c.left = -1.5, c.right = 2.0, c.bottom = -1.0, c.top = 0.75; // off centre
    }
    finalizeCamera(c);
    return c;
}

/// The near/far pairs of the issue, and more across the range, with a few random ones.
std::vector<std::pair<double, double>> planePairs() {
    std::vector<std::pair<double, double>> pairs{
        {1e-6, 1e9}, {0.1, 100},   {1, 1.0000001}, {1e-3, 1e3},    {0.5, 0.75},
        {3, 7},      {1e-8, 1e-7}, {1e4, 1e12},    {0.3, 0.30001}, {1e-6, 1e-6 * 3},
        {2.0, 4.0},  {0.1, 1e15},  {1e-12, 1.0},   {7e5, 7.5e5},   {0.7, 1e20}};
    std::mt19937_64 rng(1e6);
    std::uniform_real_distribution<double> logNear(-8, 6), logGap(-6, 12);
    for (int i = 0; i < 200; ++i) {
        const double n = std::pow(10.0, logNear(rng));
        pairs.push_back({n, n * (1.0 + std::pow(10.0, logGap(rng)))});
    }
    return pairs;
}

class ClipDepth : public ::testing::TestWithParam<DepthCase> {};

// z_e = −n gives z_clip = −w (reversed: +w), z_e = −f gives z_clip = w (reversed: 0), bit for
// bit, for every pair and many x, y; the float32 path on float(n) and float(f), which is where
// a double vertex on the plane lands once rounded to float.
TEST_P(ClipDepth, VerticesOnTheNearAndFarPlanesLandExactlyOnTheClipBoundary) {
    const DepthCase s = GetParam();
    const bool f32 = s.precision == Precision::Float32;
    int checked = 0;
    for (auto [n, f] : planePairs()) {
        if (f32 && !(float(f) > float(n)))
            continue; // no depth left in float: computed in double, near exact only
        const Camera c = camera(s, n, f);
        std::vector<Vec4> pts;
        for (double z : {-n, -f})
            for (double x : {0.0, 1.0, -3.5, 1e-3, 12345.678})
                for (double y : {0.0, -2.0, 0.25})
                    pts.push_back(Vec4(x * std::abs(z), y * std::abs(z), z, 1.0));
        const SharedArray<Vec4> clip = projectToClip(pts, c, s.precision);
        for (size_t i = 0; i < pts.size(); ++i) {
            const bool nearPlane = i < pts.size() / 2;
            const Vec4& p = clip[i];
            const double nearZ = s.range == DepthRange::Standard ? -p.w : p.w;
            const double farZ = s.range == DepthRange::Standard ? p.w : 0.0;
            ASSERT_EQ(p.z, nearPlane ? nearZ : farZ)
                << s.name() << " near " << n << " far " << f << " point " << i << ": w " << p.w;
            // And the divide puts it on the NDC boundary exactly.
            const double ndc = p.z / p.w;
            ASSERT_EQ(ndc, nearPlane ? nearZ / p.w : farZ / p.w);
            ++checked;
        }
    }
    EXPECT_GT(checked, 3000);
}

// Between the planes: z_clip / w against (e(f + n) − 2fn)/((f − n)e) in long double (reversed:
// n(f − e)/((f − n)e); orthographic the linear maps), in units of double's epsilon. The
// reference is written in the stable form −1 + 2f(e − n)/((f − n)e), whose long double rounding
// is far below the bound.
// (float64 only: the float32 path rounds its input to float first.)
class ClipDepthFloat64 : public ::testing::TestWithParam<DepthCase> {};

TEST_P(ClipDepthFloat64, BetweenThePlanesTheDepthIsAccurate) {
    const DepthCase s = GetParam();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0;
    for (auto [n, f] : planePairs()) {
        const Camera c = camera(s, n, f);
        for (int i = 0; i < 50; ++i) {
            // e spread over [n, f], by ratio for perspective, linearly for orthographic.
            const double e = s.projection == ProjectionKind::Perspective
                                 ? n * std::pow(f / n, u(rng))
                                 : n + (f - n) * u(rng);
            const std::vector<Vec4> pt{Vec4(0.5, 0.5, -e, 1.0)};
            const Vec4 p = projectToClip(pt, c, Precision::Float64)[0];
            const LD N = n, F = f, E = e;
            LD ref;
            if (s.projection == ProjectionKind::Perspective)
                ref = s.range == DepthRange::Standard ? -1 + 2 * F * (E - N) / ((F - N) * E)
                                                      : N * (F - E) / ((F - N) * E);
            else
                ref = s.range == DepthRange::Standard ? -1 + 2 * (E - N) / (F - N)
                                                      : (F - E) / (F - N);
            const LD got = LD(p.z) / LD(p.w);
            // Relative for the reversed depth (it keeps relative precision), absolute in NDC
            // for the standard one.
            const LD err = s.range == DepthRange::Reversed && ref != 0
                               ? std::abs(got - ref) / std::abs(ref)
                               : std::abs(got - ref);
            worst = std::max(worst, double(err / LD(DBL_EPSILON)));
        }
    }
    EXPECT_LE(worst, 8.0) << s.name();
    std::ostringstream w;
    w << worst;
    RecordProperty("max_error_eps", w.str());
}

// A square lying exactly on the near plane and one exactly on the far plane (near 1e-6, far 1e9)
// are accepted whole by the clipper, in the clipper's own precision: neither is rejected, cut
// or moved because rounding put z a hair outside ±w. Through the viewport and the z-buffer the
// near square is drawn with the default less, the far one with lequal (it lies at the cleared
// depth, as in GL).
TEST_P(ClipDepth, SurfacesOnTheNearAndFarPlanesSurviveTheClipperAndAreDrawn) {
    const DepthCase s = GetParam();
    const double n = 1e-6, f = 1e9;
    const Camera c = camera(s, n, f);
    for (double e : {n, f}) {
        Mesh m;
        m.space = Space::Camera;
        // Half size 0.2·e in perspective (inside any window here), 0.2 in orthographic.
        const double h = s.projection == ProjectionKind::Perspective ? 0.2 * e : 0.2;
        for (auto [x, y] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
            m.positions.push_back(Vec4(x * h + 0.25 * h, y * h - 0.125 * h, -e, 1.0));
        m.indices = std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
        Mesh clip = m;
        clip.space = Space::Clip;
        clip.positions = projectToClip(m.positions, c, s.precision);
        clip.depthRange = c.depth;
        ClipCounters counters;
        const Mesh out =
            clipMeshHomogeneous(clip, ClipMethod::SutherlandHodgman, 1.0, s.precision, counters);
        EXPECT_EQ(counters.triviallyAccepted, 2u) << s.name() << " at " << e;
        ASSERT_EQ(out.vertexCount(), 4u) << s.name() << " at " << e;
        for (size_t i = 0; i < 4; ++i)
            EXPECT_EQ(out.positions[i], clip.positions[i]);
        const Mesh screen = viewportMesh(out, c.width, c.height, s.precision);
        Framebuffer fb(c.width, c.height, Vec3f(0.0f));
        ZBufferSettings zs;
        zs.compare = e == n ? DepthCompare::Less : DepthCompare::LessEqual;
        zs.clearTo = Vec3f(0.0f);
        ZBufferCounters zc;
        renderZBuffer(screen, fb, zs, defaultSurfaceShading(screen), zc);
        EXPECT_EQ(zc.depthClipped, 0u) << s.name() << " at " << e;
        EXPECT_GT(zc.depthPassed, 0u) << s.name() << " at " << e;
        EXPECT_EQ(zc.depthPassed, zc.fragments) << s.name() << " at " << e;
    }
}

std::vector<DepthCase> setups() {
    std::vector<DepthCase> out;
    for (Precision p : {Precision::Float64, Precision::Float32})
        for (DepthRange r : {DepthRange::Standard, DepthRange::Reversed}) {
            out.push_back({ProjectionKind::Perspective, r, false, p});
            out.push_back({ProjectionKind::Perspective, r, true, p});
            out.push_back({ProjectionKind::Orthographic, r, false, p});
        }
    return out;
}

INSTANTIATE_TEST_SUITE_P(All, ClipDepth, ::testing::ValuesIn(setups()),
                         [](const ::testing::TestParamInfo<DepthCase>& p) {
                             return p.param.name();
                         });

std::vector<DepthCase> float64Setups() {
    std::vector<DepthCase> out;
    for (const DepthCase& s : setups())
        if (s.precision == Precision::Float64)
            out.push_back(s);
    return out;
}

INSTANTIATE_TEST_SUITE_P(All, ClipDepthFloat64, ::testing::ValuesIn(float64Setups()),
                         [](const ::testing::TestParamInfo<DepthCase>& p) {
                             return p.param.name();
                         });

// Orthographic with near ≤ 0 (the box may start behind the eye): still exact at both faces.
TEST(ClipDepthOrthographic, NearAtOrBehindTheEye) {
    for (auto [n, f] : std::vector<std::pair<double, double>>{{0, 10}, {-2, 3}, {-1e9, -1e-3}})
        for (DepthRange r : {DepthRange::Standard, DepthRange::Reversed}) {
            const Camera c =
                camera({ProjectionKind::Orthographic, r, false, Precision::Float64}, n, f);
            const std::vector<Vec4> pts{Vec4(1, 2, -n, 1), Vec4(-3, 0.5, -f, 1)};
            const SharedArray<Vec4> clip = projectToClip(pts, c, Precision::Float64);
            EXPECT_EQ(clip[0].w, 1.0);
            EXPECT_EQ(clip[0].z, r == DepthRange::Standard ? -1.0 : 1.0) << n << " " << f;
            EXPECT_EQ(clip[1].z, r == DepthRange::Standard ? 1.0 : 0.0) << n << " " << f;
        }
}

// An infinite far plane: z_clip = w − 2n (standard) or n (reversed), exact at near, and the
// reversed screen depth n/e keeps its relative precision at any distance.
TEST(ClipDepthInfinite, ExactAtNearAndDepthNOverDistance) {
    for (Precision prec : {Precision::Float64, Precision::Float32})
        for (DepthRange r : {DepthRange::Standard, DepthRange::Reversed})
            for (double n : {1e-6, 0.1, 1.0, 1234.5}) {
                const Camera c =
                    camera({ProjectionKind::Perspective, r, false, prec}, n, 1.0, true);
                EXPECT_TRUE(c.infiniteFar);
                std::vector<Vec4> pts{Vec4(0.3 * n, -0.2 * n, -n, 1)};
                for (double e : {2.0, 1e3, 1e7, 1e12, 1e30})
                    pts.push_back(Vec4(0, 0, -e * n, 1));
                const SharedArray<Vec4> clip = projectToClip(pts, c, prec);
                EXPECT_EQ(clip[0].z, r == DepthRange::Standard ? -clip[0].w : clip[0].w) << n;
                for (size_t i = 1; i < pts.size(); ++i) {
                    const double e = -pts[i].z;
                    if (r == DepthRange::Reversed) {
                        const double d = clip[i].z / clip[i].w; // n/e
                        const double tol = prec == Precision::Float32 ? 3e-7 : 3e-16;
                        EXPECT_NEAR(d * e / n, 1.0, tol) << n << " at " << e;
                    } else {
                        EXPECT_LE(clip[i].z, clip[i].w); // never beyond a far plane
                    }
                }
            }
    Camera ortho;
    ortho.projection = ProjectionKind::Orthographic;
    ortho.infiniteFar = true;
    EXPECT_THROW(finalizeCamera(ortho), InputError);
}

// The matrix kept for display and probes has the same z row: its depth agrees with
// projectToClip to rounding, and a standard camera's matrix is the OpenGL one.
TEST(ClipDepthMatrix, DisplayMatrixAgrees) {
    for (DepthRange r : {DepthRange::Standard, DepthRange::Reversed})
        for (bool infinite : {false, true}) {
            const Camera c = camera({ProjectionKind::Perspective, r, false, Precision::Float64},
                                    0.5, 50, infinite);
            for (double e : {0.5, 1.0, 7.0, 49.0}) {
                const std::vector<Vec4> pt{Vec4(0.1, 0.2, -e, 1)};
                const Vec4 exact = projectToClip(pt, c, Precision::Float64)[0];
                const Vec4 m = c.clipFromCamera * pt[0];
                EXPECT_EQ(m.x, exact.x);
                EXPECT_EQ(m.y, exact.y);
                EXPECT_EQ(m.w, exact.w);
                EXPECT_NEAR(m.z, exact.z, 1e-14 * (1 + std::abs(exact.z)));
            }
        }
    const Camera standard = camera(
        {ProjectionKind::Perspective, DepthRange::Standard, false, Precision::Float64}, 0.5, 50);
    EXPECT_EQ(standard.clipFromCamera,
              frustumMatrix(standard.left, standard.right, standard.bottom, standard.top, 0.5, 50));
}

} // namespace
} // namespace rf
