// Reversed depth through the whole kernel chain (projectToClip → clipMeshHomogeneous →
// viewportMesh → renderZBuffer) with near 1e-6 and far 1e9: two camera-facing quads at distance
// 1e7, the nearer one must win whichever is drawn first. Which one is nearer is known exactly by
// construction; whether float32 can tell them apart at all is decided by a long double
// evaluation of n(f − e)/((f − n)e), independent of the code under test.
#include "core/clip/BatchClip.h"
#include "core/geometry/CameraMath.h"
#include "core/geometry/Viewport.h"
#include "core/raster/ZBuffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace rf {
namespace {

using LD = long double;

constexpr double kNear = 1e-6, kFar = 1e9, kDistance = 1e7;
constexpr int kSize = 16;

Camera makeCamera(DepthRange range) {
    Camera c;
    c.eye = Vec3(0.0);
    c.target = Vec3(0, 0, -1);
    c.up = Vec3(0, 1, 0);
    c.fovyDeg = 90.0;
    c.near = kNear;
    c.far = kFar;
    c.depth = range;
    c.width = kSize;
    c.height = kSize;
    finalizeCamera(c);
    return c;
}

/// A camera-space square facing the eye at distance e, half size h·e (two triangles, ids
/// 2·id and 2·id + 1, counter-clockwise seen from the eye).
void addSquare(Mesh& m, double e, double h, uint32_t id) {
    const uint32_t base = uint32_t(m.positions.size());
    for (auto [x, y] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
        m.positions.push_back(Vec4(x * h * e, y * h * e, -e, 1.0));
    for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u})
        m.indices.push_back(base + k);
    m.faceIds.push_back(2 * id);
    m.faceIds.push_back(2 * id + 1);
}

/// The id seen at the centre pixel when the square at `first` is drawn before the one at
/// `second` (ids 0/1 and 2/3), through the kernels a graph runs, geometry in float64.
int32_t centreId(DepthRange range, double first, double second, DepthFormat format,
                 Framebuffer* out = nullptr) {
    const Camera camera = makeCamera(range);
    Mesh m;
    m.space = Space::Camera;
    addSquare(m, first, 0.5, 0);
    addSquare(m, second, 0.5, 1);
    Mesh clip = m;
    clip.space = Space::Clip;
    clip.positions = projectToClip(m.positions, camera, Precision::Float64);
    clip.depthRange = camera.depth;
    ClipCounters cc;
    const Mesh clipped =
        clipMeshHomogeneous(clip, ClipMethod::SutherlandHodgman, 1.0, Precision::Float64, cc);
    EXPECT_EQ(cc.triviallyAccepted, 4u);
    const Mesh screen = viewportMesh(clipped, kSize, kSize, Precision::Float64);
    Framebuffer fb(kSize, kSize, Vec3f(0.0f));
    ZBufferSettings s;
    s.format = format;
    s.clearTo = Vec3f(0.0f);
    ZBufferCounters c;
    renderZBuffer(screen, fb, s, defaultSurfaceShading(screen), c);
    const int32_t id = fb.primId[fb.index(kSize / 2, kSize / 2)];
    if (out)
        *out = fb;
    return id < 0 ? id : id / 2;
}

LD reversedDepth(LD e) {
    const LD n = kNear, f = kFar;
    return n * (f - e) / ((f - n) * e);
}
LD standardDepth(LD e) {
    const LD n = kNear, f = kFar;
    return f * (e - n) / ((f - n) * e);
}

// Separations float32 can resolve with reversed depth but not with standard depth (which is
// 1 − 1e-13 there, a single float): 1e-4 and 1e-6 of the distance, the latter a few float32
// ulps of the reversed depth apart.
TEST(ReversedDepth, TheNearerOfTwoQuadsAtDistance1e7WinsInFloat32) {
    for (double relative : {1e-4, 1e-6}) {
        const double e0 = kDistance, e1 = kDistance * (1 + relative);
        // The reference: reversed depth keeps the two apart in float32, standard depth does not.
        ASSERT_GT(float(reversedDepth(e0)), float(reversedDepth(e1))) << relative;
        ASSERT_EQ(float(standardDepth(e0)), float(standardDepth(e1))) << relative;
        // Reversed: the nearer square (id 0 when drawn first, 1 when drawn second) wins.
        EXPECT_EQ(centreId(DepthRange::Reversed, e0, e1, DepthFormat::Float32), 0) << relative;
        EXPECT_EQ(centreId(DepthRange::Reversed, e1, e0, DepthFormat::Float32), 1) << relative;
        // Standard float32: both round to 1.0, the cleared far value, and neither is drawn.
        EXPECT_EQ(centreId(DepthRange::Standard, e1, e0, DepthFormat::Float32), -1) << relative;
    }
}

// Over distances 1e6 … 1e8 and separations of 1e-5 of the distance, drawn far first: reversed
// depth in float32 always keeps the nearer square. The float32_reversed format stores
// float(1 − d) of a standard d ≈ 1 − n/e already rounded in double, whose rounding (about
// 1e-16, against differences of 1e-18 here) decides the order: it gets some of them wrong.
TEST(ReversedDepth, ReversedRangeBeatsTheFloat32ReversedFormatFarAway) {
    int reversedRight = 0, formatRight = 0, total = 0;
    for (int i = 0; i < 40; ++i) {
        const double e0 = 1e6 * std::pow(100.0, i / 39.0), e1 = e0 * (1 + 1e-5);
        ASSERT_GT(float(reversedDepth(e0)), float(reversedDepth(e1))) << e0;
        reversedRight += centreId(DepthRange::Reversed, e1, e0, DepthFormat::Float32) == 1;
        formatRight += centreId(DepthRange::Standard, e1, e0, DepthFormat::Float32Reversed) == 1;
        ++total;
    }
    EXPECT_EQ(reversedRight, total);
    EXPECT_LT(formatRight, total);
    RecordProperty("float32_reversed_format_right", std::to_string(formatRight));
}

// 1e-4 apart (absolute) at 1e7 is 1e-11 of the distance: below float32's 6e-8, so no 32-bit
// format orders it (the reference says the stored values tie); a unorm24 or float32 buffer
// cannot do better than about 2^-24 of the distance with reversed depth.
TEST(ReversedDepth, OneTenThousandthApartAt1e7IsBelowFloat32) {
    EXPECT_EQ(float(reversedDepth(kDistance)), float(reversedDepth(kDistance + 1e-4)));
}

// The stored buffer holds float(z/w); the framebuffer's depth plane is 1 − that (0 near, 1 far,
// cleared to 1), the standard depth of the long double reference.
TEST(ReversedDepth, DepthPlaneAndClearStayStandard) {
    Framebuffer fb;
    centreId(DepthRange::Reversed, kDistance, 2 * kDistance, DepthFormat::Float32, &fb);
    // 1 − float(z/w) in double: the standard depth to double's absolute precision.
    const double centre = fb.depth[fb.index(kSize / 2, kSize / 2)];
    EXPECT_NEAR(centre, double(standardDepth(kDistance)), 4e-16);
    EXPECT_LT(centre, 1.0);
    EXPECT_EQ(fb.depth[fb.index(0, 0)], 1.0) << "uncovered pixels read as the far plane";
    EXPECT_EQ(fb.primId[fb.index(0, 0)], -1);
}

// compare keeps its meaning in depth terms: greater keeps the farther square.
TEST(ReversedDepth, CompareIsInDepthTerms) {
    const Camera camera = makeCamera(DepthRange::Reversed);
    for (DepthCompare compare : {DepthCompare::Less, DepthCompare::Greater}) {
        Mesh m;
        m.space = Space::Camera;
        addSquare(m, 10.0, 0.5, 0);
        addSquare(m, 20.0, 0.5, 1);
        Mesh clip = m;
        clip.space = Space::Clip;
        clip.positions = projectToClip(m.positions, camera, Precision::Float64);
        clip.depthRange = DepthRange::Reversed;
        const Mesh screen = viewportMesh(clip, kSize, kSize, Precision::Float64);
        Framebuffer fb(kSize, kSize, Vec3f(0.0f));
        ZBufferSettings s;
        s.compare = compare;
        s.clearTo = Vec3f(0.0f);
        if (compare == DepthCompare::Greater) {
            // Greater against a cleared (far) buffer passes nothing, as in GL; start from near.
            s.clearTo.reset();
            std::fill(fb.depth.begin(), fb.depth.end(), 0.0);
        }
        ZBufferCounters c;
        renderZBuffer(screen, fb, s, defaultSurfaceShading(screen), c);
        const int32_t id = fb.primId[fb.index(kSize / 2, kSize / 2)];
        EXPECT_EQ(id / 2, compare == DepthCompare::Less ? 0 : 1) << depthCompareName(compare);
    }
}

} // namespace
} // namespace rf
