#include "core/raster/Triangle.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rf {

namespace {

// Limits in units of 2^-(s+1) pixel. With |x|, |y| ≤ M units, a difference is ≤ 2M, a point
// of the scan (one step past the box at most) is ≤ 2M + 2^17 from a vertex, so
// |E| ≤ 2·2M·(2M + 2^17) < 2^63 when M ≤ 2^30 − 2^17, and < 2^127 when M ≤ 2^60 − 2^17.
constexpr double kFastUnits = double((int64_t(1) << 30) - (int64_t(1) << 17));
constexpr double kWideUnits = double((int64_t(1) << 60) - (int64_t(1) << 17));

std::string vertexText(const Vec4& p) {
    std::ostringstream s;
    s.precision(17);
    s << "(" << p.x << ", " << p.y << ", " << p.z << ", " << p.w << ")";
    return s.str();
}

} // namespace

const char* windingName(Winding winding) {
    switch (winding) {
    case Winding::CounterClockwise: return "ccw";
    case Winding::Clockwise: return "cw";
    case Winding::Degenerate: return "degenerate";
    }
    return "?";
}

double rasterFastLimit(int subpixelBits) { return kFastUnits / std::ldexp(1.0, subpixelBits + 1); }
double rasterWideLimit(int subpixelBits) { return kWideUnits / std::ldexp(1.0, subpixelBits + 1); }

PixelRect TriangleSetup::boundsIn(const PixelRect& rect) const {
    if (pxMin > pxMax || pyMin > pyMax || rect.empty())
        return {0, 0, 0, 0};
    const int64_t x0 = std::max<int64_t>(pxMin, rect.x0);
    const int64_t y0 = std::max<int64_t>(pyMin, rect.y0);
    const int64_t x1 = std::min<int64_t>(pxMax + 1, rect.x1);
    const int64_t y1 = std::min<int64_t>(pyMax + 1, rect.y1);
    if (x1 <= x0 || y1 <= y0)
        return {0, 0, 0, 0};
    return {int(x0), int(y0), int(x1), int(y1)};
}

const char* fillRuleName(FillRule rule) {
    return rule == FillRule::TopLeft ? "top_left" : "opengl";
}

TriangleSetup setupTriangle(const Vec4 v[3], const RasterSettings& settings) {
    const int s = settings.subpixelBits;
    if (s < 0 || s > 16)
        throw InputError("rasterizer: subpixel_bits must be in 0..16, got " + std::to_string(s));
    TriangleSetup t;
    t.subpixelBits = s;
    t.perspective = settings.perspectiveCorrect;
    t.fillRule = settings.fillRule;
    const double scale = std::ldexp(1.0, s); // vertex grid: 2^-s pixel
    const double wideLimit = rasterWideLimit(s), fastLimit = rasterFastLimit(s);
    bool wide = false;
    double rx[3], ry[3]; // snapped − unsnapped, pixels
    for (int i = 0; i < 3; ++i) {
        const Vec4& p = v[i];
        if (!isFinite(p))
            throw InputError("rasterizer: vertex " + std::to_string(i) + " " + vertexText(p) +
                             " is not finite");
        if (!(p.w > 0.0) || !std::isfinite(1.0 / p.w))
            throw InputError("rasterizer: vertex " + std::to_string(i) + " " + vertexText(p) +
                             " has w <= 0 (at or behind the eye); clip the triangle first");
        const double m = std::max(std::abs(p.x), std::abs(p.y));
        if (m > wideLimit) {
            std::ostringstream msg;
            msg << "rasterizer: vertex " << i << " " << vertexText(p)
                << " is outside the coordinate range |x|, |y| <= " << wideLimit << " pixels that "
                << s << " subpixel bits support; clip the triangle or use "
                << "fewer subpixel bits";
            throw InputError(msg.str());
        }
        wide = wide || m > fastLimit;
        // Snap to the 2^-s grid; in units of 2^-(s+1) the vertex lands on an even number.
        t.x[i] = 2 * std::llround(p.x * scale);
        t.y[i] = 2 * std::llround(p.y * scale);
        t.z[i] = p.z;
        t.invW[i] = 1.0 / p.w;
        rx[i] = double(t.x[i] / 2) / scale - p.x;
        ry[i] = double(t.y[i] / 2) / scale - p.y;
    }
    t.wide = wide;
    depthsOfUnsnappedPlane(t.x, t.y, rx, ry, 0.5 / scale, t.z);
    // Doubled signed area with y down: positive ⇔ clockwise as displayed.
    const auto ex = [&](int a, int b) { return t.x[b] - t.x[a]; };
    const auto ey = [&](int a, int b) { return t.y[b] - t.y[a]; };
    int sign;
    if (wide) {
        const detail::Int128 a2 =
            detail::Int128(ex(0, 1)) * ey(0, 2) - detail::Int128(ey(0, 1)) * ex(0, 2);
        sign = a2 > 0 ? 1 : (a2 < 0 ? -1 : 0);
    } else {
        const int64_t a2 = ex(0, 1) * ey(0, 2) - ey(0, 1) * ex(0, 2);
        sign = a2 > 0 ? 1 : (a2 < 0 ? -1 : 0);
    }
    if (sign == 0) {
        t.winding = Winding::Degenerate;
        return t;
    }
    t.winding = sign > 0 ? Winding::Clockwise : Winding::CounterClockwise;
    if (sign < 0) {
        std::swap(t.x[1], t.x[2]);
        std::swap(t.y[1], t.y[2]);
        std::swap(t.z[1], t.z[2]);
        std::swap(t.invW[1], t.invW[2]);
        t.swapped = true;
    }
    t.unsnapped.set(v[0].x, v[0].y, v[1].x, v[1].y, v[2].x, v[2].y);
    // Pixel px is a candidate when its centre (2px + 1)·2^s lies in [min, max].
    const int64_t half = int64_t(1) << s, step = int64_t(1) << (s + 1);
    const int64_t minX = std::min({t.x[0], t.x[1], t.x[2]});
    const int64_t maxX = std::max({t.x[0], t.x[1], t.x[2]});
    const int64_t minY = std::min({t.y[0], t.y[1], t.y[2]});
    const int64_t maxY = std::max({t.y[0], t.y[1], t.y[2]});
    t.pxMin = -detail::floorDiv(-(minX - half), step); // ceil
    t.pxMax = detail::floorDiv(maxX - half, step);
    t.pyMin = -detail::floorDiv(-(minY - half), step);
    t.pyMax = detail::floorDiv(maxY - half, step);
    return t;
}

double depthSlope(const int64_t x[3], const int64_t y[3], const double z[3], int subpixelBits) {
    const double ex1 = double(x[1] - x[0]), ey1 = double(y[1] - y[0]);
    const double ex2 = double(x[2] - x[0]), ey2 = double(y[2] - y[0]);
    const double area2 = ex1 * ey2 - ey1 * ex2;
    if (area2 == 0.0)
        return 0.0;
    const double dz1 = z[1] - z[0], dz2 = z[2] - z[0];
    const double perPixel = std::ldexp(1.0, subpixelBits + 1) / std::abs(area2);
    const double dzdx = (dz1 * ey2 - dz2 * ey1) * perPixel;
    const double dzdy = (dz2 * ex1 - dz1 * ex2) * perPixel;
    return std::max(std::abs(dzdx), std::abs(dzdy));
}

} // namespace rf
