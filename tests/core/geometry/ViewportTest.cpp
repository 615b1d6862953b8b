// Window-to-viewport (translate · scale · translate) and clip → screen.
#include "core/geometry/Viewport.h"

#include "core/Error.h"
#include "core/geometry/Transform.h"
#include "core/raster/ZBuffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace rf {
namespace {

Vec2 map2(const Mat4& m, double x, double y) {
    const Vec4 r = m * Vec4(x, y, 0.0, 1.0);
    return Vec2(r.x, r.y);
}

TEST(Viewport, WindowCornersGoToViewportCorners) {
    // Window [2, 6] × [−1, 3] onto viewport [100, 300] × [50, 250].
    const Mat4 m = windowToViewport(2, 6, -1, 3, 100, 300, 50, 250);
    EXPECT_EQ(map2(m, 2, -1), Vec2(100, 50));
    EXPECT_EQ(map2(m, 6, -1), Vec2(300, 50));
    EXPECT_EQ(map2(m, 2, 3), Vec2(100, 250));
    EXPECT_EQ(map2(m, 6, 3), Vec2(300, 250));
    EXPECT_EQ(map2(m, 4, 1), Vec2(200, 150)); // centre → centre
    // It is the product T(umin, vmin) · S(su, sv) · T(−xmin, −ymin).
    const Mat4 product = translationMatrix(Vec3(100, 50, 0)) * scaleMatrix(Vec3(50, 50, 1)) *
                         translationMatrix(Vec3(-2, 1, 0));
    EXPECT_EQ(m, product);
    // z and w pass through.
    const Vec4 r = m * Vec4(3, 0, 0.25, 1.0);
    EXPECT_EQ(r.z, 0.25);
    EXPECT_EQ(r.w, 1.0);
}

TEST(Viewport, FlippedAxisAndErrors) {
    const Mat4 m = windowToViewport(-1, 1, -1, 1, 0, 640, 480, 0); // y down
    EXPECT_EQ(map2(m, -1, 1), Vec2(0, 0));
    EXPECT_EQ(map2(m, 1, -1), Vec2(640, 480));
    EXPECT_THROW(windowToViewport(1, 1, 0, 1, 0, 1, 0, 1), InputError);
    EXPECT_THROW(windowToViewport(0, 1, 2, 2, 0, 1, 0, 1), InputError);
    EXPECT_THROW(windowToViewport(0, INFINITY, 0, 1, 0, 1, 0, 1), InputError);
}

TEST(Viewport, ScreenFromClipCorners) {
    const int W = 640, H = 480;
    // NDC corners at w = 2 (clip = 2·ndc): top-left of the picture is NDC (−1, +1).
    EXPECT_EQ(screenFromClip(Vec4(-2, 2, -2, 2), W, H), Vec4(0, 0, 0, 2));
    EXPECT_EQ(screenFromClip(Vec4(2, 2, -2, 2), W, H), Vec4(640, 0, 0, 2));
    EXPECT_EQ(screenFromClip(Vec4(-2, -2, 2, 2), W, H), Vec4(0, 480, 1, 2));
    EXPECT_EQ(screenFromClip(Vec4(2, -2, 2, 2), W, H), Vec4(640, 480, 1, 2));
    EXPECT_EQ(screenFromClip(Vec4(0, 0, 0, 4), W, H), Vec4(320, 240, 0.5, 4));
    // Agrees with the matrix form of the lecture after the divide.
    const Mat4 m = windowToViewport(-1, 1, -1, 1, 0, W, H, 0);
    const Vec4 clip(0.3, -0.7, 0.1, 1.7);
    const Vec4 s = screenFromClip(clip, W, H);
    const Vec2 ref = map2(m, clip.x / clip.w, clip.y / clip.w);
    EXPECT_NEAR(s.x, ref.x, 1e-12);
    EXPECT_NEAR(s.y, ref.y, 1e-12);
    EXPECT_NEAR(s.z, (clip.z / clip.w + 1) / 2, 1e-16);
}

TEST(Viewport, BehindTheEyeNeedsClipping) {
    for (const Vec4& bad :
         {Vec4(1, 1, 1, 0), Vec4(1, 1, 1, -0.5), Vec4(NAN, 0, 0, 1), Vec4(0, INFINITY, 0, 1)}) {
        EXPECT_THROW(screenFromClip(bad, 10, 10), InputError);
    }
    Mesh m;
    m.space = Space::Clip;
    m.positions = {{0, 0, 0, 1}, {0, 0, 0, 1}, {1, 1, 1, -1}};
    m.indices = {0, 1, 2};
    try {
        viewportMesh(m, 10, 10, Precision::Float64);
        ADD_FAILURE();
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("vertex 2"), std::string::npos) << message;
        EXPECT_NE(message.find("clip"), std::string::npos) << message;
    }
    EXPECT_THROW(screenFromClip(Vec4(0, 0, 0, 1), 0, 10), InputError);
}

TEST(Viewport, MeshToScreenBothPrecisions) {
    Mesh m;
    m.space = Space::Clip;
    m.positions = {{-1, 1, -1, 1}, {0.5, 0.25, 0.3, 1.5}, {3, -3, 3, 3}};
    m.indices = {0, 1, 2};
    m.faceIds = {7};
    m.colors = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    for (Precision p : {Precision::Float64, Precision::Float32}) {
        Mesh s = viewportMesh(m, 100, 50, p);
        EXPECT_EQ(s.space, Space::Screen);
        EXPECT_EQ(s.faceIds, m.faceIds);
        EXPECT_EQ(s.colors, m.colors);
        EXPECT_EQ(s.positions[0], Vec4(0, 0, 0, 1));
        EXPECT_EQ(s.positions[2], Vec4(100, 50, 1, 3));
        const Vec4 exact = screenFromClip(m.positions[1], 100, 50);
        // float32: a few ulps of the pixel coordinate (≤ 100 → 2⁻¹⁷ ≈ 7.6e-6).
        const double tol = p == Precision::Float64 ? 0.0 : 2e-5;
        EXPECT_NEAR(s.positions[1].x, exact.x, tol);
        EXPECT_NEAR(s.positions[1].y, exact.y, tol);
        EXPECT_NEAR(s.positions[1].z, exact.z, tol);
    }
}

// glViewport(x, y, w, h) inside a larger framebuffer: NDC [−1, 1]² fills exactly the rect's
// pixels, each once, the last column and row included; the whole-framebuffer rect gives the
// bytes of the plain viewport.
TEST(Viewport, RectangleInsideALargerFramebuffer) {
    Mesh clip;
    clip.space = Space::Clip;
    clip.positions = std::vector<Vec4>{
        {-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}, {-1, 1, 0, 1}, {0.3, -0.2, 0.5, 2}};
    clip.indices = std::vector<uint32_t>{0, 1, 2, 0, 2, 3};
    for (Precision p : {Precision::Float64, Precision::Float32}) {
        const Mesh plain = viewportMesh(clip, 64, 80, p);
        const Mesh whole = viewportMesh(clip, ViewportRect{0, 0, 64, 80}, p);
        for (size_t i = 0; i < plain.positions.size(); ++i)
            EXPECT_EQ(std::memcmp(&plain.positions[i], &whole.positions[i], sizeof(Vec4)), 0);
    }
    const Mesh screen = viewportMesh(clip, ViewportRect{10, 20, 30, 40}, Precision::Float64);
    EXPECT_EQ(screen.space, Space::Screen);
    EXPECT_EQ(screen.positions[0], Vec4(10, 60, 0.5, 1)); // NDC (−1, −1): bottom left
    EXPECT_EQ(screen.positions[2], Vec4(40, 20, 0.5, 1)); // NDC (1, 1): top right
    EXPECT_EQ(screen.positions[4], Vec4(10 + 1.15 * 15, 20 + 40 - 0.9 * 20, 0.625, 2));
    Mesh quad = screen;
    quad.positions.resize(4);
    for (int scissored = 0; scissored < 2; ++scissored) {
        Framebuffer fb(64, 80);
        ZBufferSettings s;
        if (scissored)
            s.raster.scissor = PixelRect{5, 25, 12, 33}; // overlaps the viewport's left edge
        ZBufferCounters c;
        renderZBuffer(quad, fb, s, defaultSurfaceShading(quad), c);
        size_t covered = 0;
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 64; ++x) {
                bool in = x >= 10 && x < 40 && y >= 20 && y < 60;
                if (scissored)
                    in = in && x >= 5 && x < 12 && y >= 25 && y < 33;
                EXPECT_EQ(fb.primId[fb.index(x, y)] >= 0, in) << x << ", " << y;
                covered += in;
            }
        EXPECT_EQ(c.fragments, covered); // each pixel once: the shared diagonal is not doubled
        EXPECT_EQ(covered, scissored ? size_t(2 * 8) : size_t(30 * 40));
    }
    EXPECT_THROW(viewportMesh(clip, ViewportRect{0, 0, 0.5, 10}, Precision::Float64), InputError);
    EXPECT_THROW(viewportMesh(clip, ViewportRect{0, std::nan(""), 10, 10}, Precision::Float64),
                 InputError);
}

// Segments take the mesh path: divided by w and mapped into the rect, colours, ids and labels
// kept; an endpoint behind the eye is refused by its index.
TEST(Viewport, LinesFromClipSpace) {
    Lines clip;
    clip.space = Space::Clip;
    clip.points = {{-1, -1, 0, 1}, {0.5, 0.25, 1, 2}, {1, 1, -1, 1}, {0, 0, 0, 4}};
    clip.colors = {Vec3(1, 0, 0), Vec3(0, 1, 0)};
    clip.ids = {7, 9};
    clip.labels = {"a", "b"};
    const Lines screen = viewportLines(clip, ViewportRect{0, 0, 100, 50}, Precision::Float64);
    EXPECT_EQ(screen.space, Space::Screen);
    ASSERT_EQ(screen.points.size(), 4u);
    EXPECT_EQ(screen.points[0], Vec4(0, 50, 0.5, 1));
    EXPECT_EQ(screen.points[1], Vec4(62.5, 21.875, 0.75, 2)); // NDC (0.25, 0.125, 0.5)
    EXPECT_EQ(screen.points[2], Vec4(100, 0, 0, 1));
    EXPECT_EQ(screen.points[3], Vec4(50, 25, 0.5, 4));
    EXPECT_EQ(screen.colors, clip.colors);
    EXPECT_EQ(screen.ids, clip.ids);
    EXPECT_EQ(screen.labels, clip.labels);
    Lines behind = clip;
    behind.points[3].w = -1;
    try {
        viewportLines(behind, ViewportRect{0, 0, 100, 50}, Precision::Float64);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line endpoint 3"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace rf
