// The exact area of a triangle inside a pixel square, and the scenes of the anti-aliasing
// tests.
#pragma once

#include "core/Values.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace rf::test {

// The area of the triangle `tri` inside the unit pixel square at (px, py): the triangle
// clipped against the square's four sides (Sutherland–Hodgman) in long double, then the
// shoelace formula.
inline long double coveredArea(const std::array<std::array<long double, 2>, 3>& tri, int px,
                               int py) {
    std::vector<std::array<long double, 2>> poly(tri.begin(), tri.end());
    const auto clip = [&](int axis, long double bound, bool keepBelow) {
        std::vector<std::array<long double, 2>> out;
        for (size_t i = 0; i < poly.size(); ++i) {
            const auto& p = poly[i];
            const auto& q = poly[(i + 1) % poly.size()];
            const bool pin = keepBelow ? p[size_t(axis)] <= bound : p[size_t(axis)] >= bound;
            const bool qin = keepBelow ? q[size_t(axis)] <= bound : q[size_t(axis)] >= bound;
            if (pin)
                out.push_back(p);
            if (pin != qin) {
                const long double t =
                    (bound - p[size_t(axis)]) / (q[size_t(axis)] - p[size_t(axis)]);
                out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
            }
        }
        poly = out;
    };
    clip(0, px, false);
    clip(0, px + 1, true);
    clip(1, py, false);
    clip(1, py + 1, true);
    long double twice = 0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const auto& p = poly[i];
        const auto& q = poly[(i + 1) % poly.size()];
        twice += p[0] * q[1] - q[0] * p[1];
    }
    return std::fabs(twice) / 2;
}

using Triangle2 = std::array<std::array<long double, 2>, 3>;

/// The 48 × 40 frame of the edge tests.
constexpr int kEdgeWidth = 48, kEdgeHeight = 40;

/// A half-plane as a triangle: one edge through (23.3, 19.1) at `angleRad` from the
/// horizontal, its other two vertices far outside the edge tests' frame.
inline Triangle2 halfPlane(double angleRad) {
    const long double c = std::cos((long double)angleRad), s = std::sin((long double)angleRad);
    const long double ox = 23.3L, oy = 19.1L, far = 150.0L;
    return {{{ox - far * c, oy - far * s}, {ox + far * c, oy + far * s},
             {ox - far * s, oy + far * c}}};
}

/// A white triangle with face colour 1 in screen space at depth ½, its vertices scaled by
/// `scale` (the samples per pixel of a framebuffer drawn at sample resolution).
inline Mesh whiteTriangle(const Triangle2& tri, double scale) {
    Mesh m;
    m.space = Space::Screen;
    for (const auto& p : tri)
        m.positions.push_back(Vec4(double(p[0]) * scale, double(p[1]) * scale, 0.5, 1.0));
    m.indices = {0, 1, 2};
    m.faceColors = {Vec3(1.0)};
    return m;
}

struct EdgeError {
    double mean = 0, max = 0;
    int pixels = 0;
};

/// Each pixel of `out` that the triangle's edge crosses (covered in part): its grey against
/// the exact area the triangle covers in it, the mean and the largest.
inline EdgeError edgeError(const Framebuffer& out, const Triangle2& tri) {
    EdgeError e;
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const long double area = coveredArea(tri, x, y);
            if (area <= 0 || area >= 1)
                continue; // wholly inside or outside: every sample agrees
            const double err = std::abs(double(out.color[out.index(x, y)].x) - double(area));
            e.mean += err;
            e.max = std::max(e.max, err);
            ++e.pixels;
        }
    e.mean /= std::max(1, e.pixels);
    return e;
}

/// The watertight tests' frame and mesh: a 5 × 4 grid of white quads, two triangles each,
/// over the whole 20 × 16 frame (screen space, depth ½), its inner vertices moved off the
/// sample grid.
constexpr int kGridWidth = 20, kGridHeight = 16;
inline Mesh watertightGrid() {
    const int w = kGridWidth, h = kGridHeight, gx = 5, gy = 4;
    Mesh m;
    m.space = Space::Screen;
    for (int j = 0; j <= gy; ++j)
        for (int i = 0; i <= gx; ++i)
            m.positions.push_back(Vec4(double(i * w) / gx + (i % gx ? 0.37 : 0.0),
                                       double(j * h) / gy + (j % gy ? 0.21 : 0.0), 0.5, 1.0));
    for (int j = 0; j < gy; ++j)
        for (int i = 0; i < gx; ++i) {
            const uint32_t a = uint32_t(j * (gx + 1) + i), b = a + 1, c = a + gx + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, d, a, d, b});
        }
    m.faceColors.assign(m.triangleCount(), Vec3(1.0));
    return m;
}

} // namespace rf::test
