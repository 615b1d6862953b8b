// screen triangles → their 2-D overlap: Sutherland–Hodgman clipping of one projected triangle
// by another, used by the painter's analysis to order pairs exactly.
#pragma once

#include "core/Math.h"

namespace rf {

/// A convex polygon of at most 9 vertices (a triangle clipped by three half-planes).
struct Polygon2D {
    Vec2 v[9];
    int count = 0;
    /// Signed area (shoelace); positive when counter-clockwise in a y-up frame.
    double area() const;
};

/// Twice the signed area of the projected triangle, (p1 − p0) × (p2 − p0).
inline double doubledArea2D(const Vec4 t[3]) {
    return (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x);
}

/// The projection of p clipped to the projection of q (both x, y only). Empty when either
/// has zero area.
Polygon2D overlap2D(const Vec4 p[3], const Vec4 q[3]);

/// Whether the projections overlap in more than a sliver: area of the overlap above 1e-9 of
/// the smaller triangle's area (so neighbours sharing an edge or a vertex do not count).
bool projectionsOverlap(const Polygon2D& overlap, const Vec4 p[3], const Vec4 q[3]);

} // namespace rf
