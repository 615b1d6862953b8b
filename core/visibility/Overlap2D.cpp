#include "core/visibility/Overlap2D.h"

#include <algorithm>
#include <cmath>

namespace rf {

double Polygon2D::area() const {
    double s = 0.0;
    for (int i = 0; i < count; ++i) {
        const Vec2& a = v[i];
        const Vec2& b = v[(i + 1) % count];
        s += a.x * b.y - a.y * b.x;
    }
    return 0.5 * s;
}

Polygon2D overlap2D(const Vec4 p[3], const Vec4 q[3]) {
    Polygon2D poly;
    const double ap = doubledArea2D(p), aq = doubledArea2D(q);
    if (!(ap != 0.0) || !(aq != 0.0))
        return poly;
    // Start from p in counter-clockwise order (positive doubled area).
    poly.count = 3;
    poly.v[0] = Vec2(p[0].x, p[0].y);
    poly.v[1] = ap > 0 ? Vec2(p[1].x, p[1].y) : Vec2(p[2].x, p[2].y);
    poly.v[2] = ap > 0 ? Vec2(p[2].x, p[2].y) : Vec2(p[1].x, p[1].y);
    const double sq = aq > 0 ? 1.0 : -1.0;
    for (int e = 0; e < 3 && poly.count > 0; ++e) {
        const Vec2 a(q[e].x, q[e].y), b(q[(e + 1) % 3].x, q[(e + 1) % 3].y);
        // Inside q: s·(b − a) × (x − a) ≥ 0, with s the sign of q's area.
        const auto side = [&](const Vec2& x) {
            return sq * ((b.x - a.x) * (x.y - a.y) - (b.y - a.y) * (x.x - a.x));
        };
        Polygon2D out;
        for (int i = 0; i < poly.count; ++i) {
            const Vec2& c = poly.v[i];
            const Vec2& d = poly.v[(i + 1) % poly.count];
            const double sc = side(c), sd = side(d);
            if (sc >= 0.0)
                out.v[out.count++] = c;
            if ((sc >= 0.0) != (sd >= 0.0) && out.count < 9) {
                // t = sc / (sc − sd): where the segment c→d crosses the edge line.
                const double t = sc / (sc - sd);
                out.v[out.count++] = c + t * (d - c);
            }
            if (out.count >= 9)
                break;
        }
        poly = out;
    }
    return poly;
}

bool projectionsOverlap(const Polygon2D& overlap, const Vec4 p[3], const Vec4 q[3]) {
    if (overlap.count < 3)
        return false;
    const double smaller = 0.5 * std::min(std::abs(doubledArea2D(p)), std::abs(doubledArea2D(q)));
    return overlap.area() > 1e-9 * smaller;
}

} // namespace rf
