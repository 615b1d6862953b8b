// screen space → fragments: triangle coverage by fixed-point edge functions with the top-left
// fill rule on the snapped vertices; screen-linear depth and perspective-correct barycentric
// weights of the unsnapped triangle (snapping is for coverage only).
#pragma once

#include "core/Math.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

namespace rf {

/// A half-open rectangle of pixels [x0, x1) × [y0, y1), row 0 at the top.
struct PixelRect {
    int x0 = 0;
    int y0 = 0;
    int x1 = 0;
    int y1 = 0;

    static PixelRect ofSize(int width, int height) { return {0, 0, width, height}; }
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    int width() const { return std::max(0, x1 - x0); }
    int height() const { return std::max(0, y1 - y0); }
    PixelRect intersect(const PixelRect& o) const {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
    bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
    bool operator==(const PixelRect&) const = default;
};

/// Which triangle owns a pixel centre exactly on an edge. TopLeft: the triangle for which the
/// edge is a top edge (horizontal, the triangle below it in image rows) or a left edge, as
/// Direct3D states it with row 0 at the top. OpenGL: top-left in GL's window coordinates,
/// where y grows upwards, as Mesa's llvmpipe applies it: a centre on a horizontal edge goes to
/// the triangle above it in the image; left edges as before. Either way a centre on a shared
/// edge is drawn exactly once.
enum class FillRule { TopLeft, OpenGL };

/// "top_left", "opengl".
const char* fillRuleName(FillRule rule);

/// @brief Rasterizer options. Defaults: 8 subpixel bits (vertices snap to 1/256 pixel),
/// perspective-correct weights, no scissor (the caller's rectangle alone limits pixels), the
/// top-left fill rule.
struct RasterSettings {
    /// Vertex x, y are snapped to multiples of 2^-subpixelBits pixel; 0..16.
    int subpixelBits = 8;
    /// Weights are perspective-correct (affine in camera space) rather than screen-linear.
    bool perspectiveCorrect = true;
    /// Further limits the pixels drawn (intersected with the framebuffer by the callers).
    std::optional<PixelRect> scissor;
    FillRule fillRule = FillRule::TopLeft;
};

/// Orientation as seen on screen (the image as displayed, row 0 at the top). A mesh whose
/// front faces are counter-clockwise seen from outside (OpenGL's convention, CCW in NDC)
/// shows its front faces CounterClockwise. Degenerate: zero area after snapping.
enum class Winding { CounterClockwise, Clockwise, Degenerate };

const char* windingName(Winding winding);

/// Largest |x|, |y| (pixels) the int64 edge functions take for `subpixelBits` s:
/// 2^(29−s) − 2^(16−s), i.e. s = 0: 536805376, 4: 33550336, 8: 2096896, 16: 8191.
/// Beyond it the kernel switches to 128-bit products (see rasterWideLimit).
double rasterFastLimit(int subpixelBits);
/// Largest |x|, |y| (pixels) accepted at all: 2^(59−s) − 2^(16−s) (s = 0: ≈ 5.8e17,
/// s = 8: ≈ 2.25e15, s = 16: ≈ 8.8e12). Beyond it setupTriangle throws InputError.
double rasterWideLimit(int subpixelBits);

/// Snapping is for coverage only: depth and the attribute weights follow the unsnapped
/// triangle. Given the snapped vertices (x, y in units of 2^-(s+1) pixel, `unit` = 2^-(s+1))
/// and each vertex's snapping offset r = snapped − unsnapped (pixels), replaces z with the
/// depths at the snapped vertices of the plane through the unsnapped ones, so that the snapped
/// weights' Σ λ_i z_i is the unsnapped plane's depth at every pixel centre. The unsnapped edge
/// vectors are formed as snapped differences minus offset differences, which loses nothing to
/// the vertices' magnitude. False (z unchanged) when the unsnapped triangle has no area or
/// the plane's values are not finite.
inline bool depthsOfUnsnappedPlane(const int64_t x[3], const int64_t y[3], const double rx[3],
                                   const double ry[3], double unit, double z[3]) {
    if (rx[0] == 0.0 && rx[1] == 0.0 && rx[2] == 0.0 && ry[0] == 0.0 && ry[1] == 0.0 &&
        ry[2] == 0.0)
        return true; // the vertices were on the grid already
    const double ax1 = double(x[1] - x[0]) * unit - (rx[1] - rx[0]);
    const double ay1 = double(y[1] - y[0]) * unit - (ry[1] - ry[0]);
    const double ax2 = double(x[2] - x[0]) * unit - (rx[2] - rx[0]);
    const double ay2 = double(y[2] - y[0]) * unit - (ry[2] - ry[0]);
    const double area2 = ax1 * ay2 - ay1 * ax2;
    if (area2 == 0.0 || !std::isfinite(area2))
        return false;
    const double dz1 = z[1] - z[0], dz2 = z[2] - z[0];
    const double gx = (dz1 * ay2 - dz2 * ay1) / area2;
    const double gy = (dz2 * ax1 - dz1 * ax2) / area2;
    double out[3];
    for (int i = 0; i < 3; ++i) {
        out[i] = z[i] + (gx * rx[i] + gy * ry[i]);
        if (!std::isfinite(out[i]))
            return false;
    }
    for (int i = 0; i < 3; ++i)
        z[i] = out[i];
    return true;
}

/// The unsnapped triangle's screen-linear weights at pixel centres, for attributes: edge j
/// runs from vertex a = j+1 to b = j+2 (caller's order), and at centre (cx, cy)
/// λ_j = (ex_j·(cy − ya_j) − ey_j·(cx − xa_j)) · invArea2. invArea2 = 0: the unsnapped
/// triangle has no area (the caller uses the snapped weights).
struct UnsnappedWeights {
    double xa[3], ya[3], ex[3], ey[3];
    double invArea2 = 0.0;

    /// From the three unsnapped screen positions (pixels).
    void set(double x0, double y0, double x1, double y1, double x2, double y2) {
        const double xs[3] = {x0, x1, x2}, ys[3] = {y0, y1, y2};
        for (int j = 0; j < 3; ++j) {
            const int a = (j + 1) % 3, b = (j + 2) % 3;
            xa[j] = xs[a];
            ya[j] = ys[a];
            ex[j] = xs[b] - xs[a];
            ey[j] = ys[b] - ys[a];
        }
        const double area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
        const double inv = 1.0 / area2;
        invArea2 = area2 != 0.0 && std::isfinite(inv) && std::isfinite(area2) ? inv : 0.0;
    }
    bool usable() const { return invArea2 != 0.0; }
    /// λ at the centre of pixel (px, py), in the caller's vertex order.
    void at(int px, int py, double l[3]) const {
        const double cx = double(px) + 0.5, cy = double(py) + 0.5;
        for (int j = 0; j < 3; ++j)
            l[j] = (ex[j] * (cy - ya[j]) - ey[j] * (cx - xa[j])) * invArea2;
    }
};

/// A triangle prepared for scanning: snapped vertices in units of 2^-(s+1) pixel (vertices
/// lie on even units, pixel centres (px + ½) on odd ones), oriented so that the doubled area
/// is positive, plus the values interpolated per fragment.
struct TriangleSetup {
    Winding winding = Winding::Degenerate;
    bool wide = false;    ///< coordinates beyond rasterFastLimit: 128-bit edge functions
    bool swapped = false; ///< vertices 1 and 2 were exchanged to make the area positive
    bool perspective = true;
    int subpixelBits = 8;
    FillRule fillRule = FillRule::TopLeft;
    int64_t x[3] = {0, 0, 0};
    int64_t y[3] = {0, 0, 0};
    double z[3] = {0, 0, 0}; ///< at the snapped vertices, of the unsnapped depth plane
    double invW[3] = {1, 1, 1};
    /// The unsnapped triangle (vertices in the caller's order), whose weights the attributes
    /// take; not usable when it has no area, and the snapped weights are used instead.
    UnsnappedWeights unsnapped;
    /// Pixels whose centres lie in the snapped bounding box (inclusive, may be huge).
    int64_t pxMin = 0, pyMin = 0, pxMax = -1, pyMax = -1;

    bool degenerate() const { return winding == Winding::Degenerate; }
    /// The inclusive pixel bounds clamped to `rect`, as a half-open rect (maybe empty).
    PixelRect boundsIn(const PixelRect& rect) const;
};

/// Snaps and validates a screen-space triangle (x, y in pixels, z = depth, w = clip w).
/// Throws InputError for non-finite values, w ≤ 0 (behind the eye: clip first), subpixelBits
/// outside 0..16, or coordinates beyond rasterWideLimit.
TriangleSetup setupTriangle(const Vec4 v[3], const RasterSettings& settings);

/// The largest depth slope per pixel, max(|∂z/∂x|, |∂z/∂y|), of the plane through three
/// snapped vertices (x, y in units of 2^-(s+1) pixel, as TriangleSetup holds them); 0 for a
/// degenerate triangle. What glPolygonOffset's factor multiplies.
double depthSlope(const int64_t x[3], const int64_t y[3], const double z[3], int subpixelBits);

/// What rasterTriangle did.
struct RasterResult {
    Winding winding = Winding::Degenerate;
    uint64_t fragments = 0;
};

namespace detail {

__extension__ typedef __int128 Int128;

inline int64_t floorDiv(int64_t a, int64_t b) { // b > 0
    int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

/// The three edge functions of a positive-area triangle (vertices in units of 2^-(s+1) pixel)
/// at the centre of pixel (px0, py0), their steps per pixel in x and y, and the top-left bias
/// already subtracted from e, so that a centre is inside ⇔ e_i ≥ 0 for all i. Edge i runs
/// from vertex a = i+1 to b = i+2 (opposite vertex i):
/// E_i(p) = (xb − xa)(py − ya) − (yb − ya)(px − xa) ≥ 0 inside.
/// Whether a centre exactly on the edge a → b (b − a = (dx, dy), in a positive-area triangle
/// with y down) belongs to the triangle: a left edge goes up (dy < 0); a horizontal edge going
/// right is a top edge (TopLeft), one going left a bottom edge (OpenGL, y flipped).
inline bool ownsEdge(FillRule rule, int64_t dx, int64_t dy) {
    return dy < 0 || (dy == 0 && (rule == FillRule::TopLeft ? dx > 0 : dx < 0));
}

// Inlined: the per-pixel scan of a triangle of a pixel or two called it per triangle.
template <class T>
[[gnu::always_inline]] inline void edgeFunctions(const int64_t x[3], const int64_t y[3], int s,
                                                 int px0, int py0, T e[3], T dEx[3], T dEy[3],
                                                 T bias[3], FillRule rule = FillRule::TopLeft) {
    const int64_t step = int64_t(1) << (s + 1);     // one pixel in units
    const int64_t half = int64_t(1) << s;           // half a pixel in units
    const int64_t cx0 = int64_t(px0) * step + half; // centre of the first pixel, in units
    const int64_t cy0 = int64_t(py0) * step + half;
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const int64_t dx = x[b] - x[a], dy = y[b] - y[a];
        e[i] = T(dx) * T(cy0 - y[a]) - T(dy) * T(cx0 - x[a]);
        dEx[i] = -T(dy) * T(step);
        dEy[i] = T(dx) * T(step);
        // Centres exactly on an edge the triangle does not own are left to the neighbour.
        bias[i] = ownsEdge(rule, dx, dy) ? T(0) : T(1);
        e[i] -= bias[i]; // inside ⇔ E − bias ≥ 0
    }
}

/// The scan loop in integer type T (int64_t, or Int128 for wide coordinates).
template <class T, class F>
uint64_t scanTriangle(const TriangleSetup& t, const PixelRect& r, F& onFragment) {
    T e[3], dEx[3], dEy[3], bias[3];
    edgeFunctions<T>(t.x, t.y, t.subpixelBits, r.x0, r.y0, e, dEx, dEy, bias, t.fillRule);
    const double area = double(e[0] + bias[0] + e[1] + bias[1] + e[2] + bias[2]);
    const double invArea = 1.0 / area;
    const double invWc[3] = {t.invW[0], t.invW[t.swapped ? 2 : 1], t.invW[t.swapped ? 1 : 2]};
    uint64_t count = 0;
    for (int py = r.y0; py < r.y1; ++py) {
        T w0 = e[0], w1 = e[1], w2 = e[2];
        for (int px = r.x0; px < r.x1; ++px) {
            if ((w0 | w1 | w2) >= 0) {
                // Screen-linear weights λ_i = E_i / 2A, exact integers until this division.
                double l0 = double(w0 + bias[0]) * invArea;
                double l1 = double(w1 + bias[1]) * invArea;
                double l2 = double(w2 + bias[2]) * invArea;
                // z/w is affine in screen space: depth = Σ λ_i z_i.
                const double depth = l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2];
                if (t.unsnapped.usable()) {
                    // The unsnapped triangle's weights, in the caller's vertex order.
                    double u[3];
                    t.unsnapped.at(px, py, u);
                    if (t.perspective) {
                        const double q0 = u[0] * invWc[0], q1 = u[1] * invWc[1],
                                     q2 = u[2] * invWc[2];
                        const double inv = 1.0 / (q0 + q1 + q2);
                        u[0] = q0 * inv;
                        u[1] = q1 * inv;
                        u[2] = q2 * inv;
                    }
                    onFragment(px, py, depth, u[0], u[1], u[2]);
                    ++count;
                    w0 += dEx[0];
                    w1 += dEx[1];
                    w2 += dEx[2];
                    continue;
                }
                if (t.perspective) {
                    // Perspective-correct: b_i = (λ_i / w_i) / Σ_j (λ_j / w_j).
                    const double q0 = l0 * t.invW[0], q1 = l1 * t.invW[1], q2 = l2 * t.invW[2];
                    const double inv = 1.0 / (q0 + q1 + q2);
                    l0 = q0 * inv;
                    l1 = q1 * inv;
                    l2 = q2 * inv;
                }
                if (t.swapped)
                    onFragment(px, py, depth, l0, l2, l1);
                else
                    onFragment(px, py, depth, l0, l1, l2);
                ++count;
            }
            w0 += dEx[0];
            w1 += dEx[1];
            w2 += dEx[2];
        }
        e[0] += dEy[0];
        e[1] += dEy[1];
        e[2] += dEy[2];
    }
    return count;
}

} // namespace detail

/// Calls onFragment(int x, int y, double depth, double b0, double b1, double b2) for every
/// pixel of `clipRect` whose centre the prepared triangle covers, row by row from the top,
/// left to right. b* are the weights of the caller's vertices 0, 1, 2 (perspective-correct
/// when the setup asks for it, else screen-linear) and depth the screen-linear depth, both of
/// the unsnapped triangle at the pixel centre: where snapping moved an edge across a centre
/// they extrapolate a little past the triangle (a weight slightly below 0). A pixel centre on
/// an edge shared by two triangles is covered by exactly one of them (top-left rule).
template <class F>
RasterResult rasterTriangle(const TriangleSetup& t, const PixelRect& clipRect, F&& onFragment) {
    RasterResult result;
    result.winding = t.winding;
    if (t.degenerate())
        return result;
    const PixelRect r = t.boundsIn(clipRect);
    if (r.empty())
        return result;
    result.fragments = t.wide ? detail::scanTriangle<detail::Int128>(t, r, onFragment)
                              : detail::scanTriangle<int64_t>(t, r, onFragment);
    return result;
}

/// setupTriangle + rasterTriangle. The scissor of `settings` is not applied here: pass the
/// rectangle to draw in as `clipRect` (callers intersect it with the scissor).
template <class F>
RasterResult rasterTriangle(const Vec4 v[3], const PixelRect& clipRect,
                            const RasterSettings& settings, F&& onFragment) {
    const TriangleSetup t = setupTriangle(v, settings);
    return rasterTriangle(t, clipRect, onFragment);
}

} // namespace rf
