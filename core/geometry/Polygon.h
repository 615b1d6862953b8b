// polygon (object space) → triangles: the fan (v0, vi, vi+1) when it covers the polygon,
// ear clipping with exact orientation tests otherwise.
#pragma once

#include "core/Math.h"

#include <cstdint>
#include <span>
#include <vector>

namespace rf {

/// Sign (−1, 0, +1) of the orientation of the 2-D points a, b, c: +1 when c is left of the line
/// a → b (counter-clockwise turn), 0 when they are collinear. Exact for any finite doubles
/// whose products neither overflow nor underflow (|coordinates| within 2^±500 is ample):
/// a floating-point filter, then Shewchuk's expansion arithmetic (two-product by FMA).
int orient2d(const Vec2& a, const Vec2& b, const Vec2& c);

/// Triangulates polygons given as rings of vertex indices into a position array.
/// @brief Appends three indices per triangle to `triangles`, each triangle wound like the
/// polygon, so the polygon's winding (counter-clockwise = front) is kept.
///
/// The polygon is projected onto the coordinate plane most nearly perpendicular to its Newell
/// normal (the normal's largest component is dropped; ties prefer dropping z, then y), and the
/// projection is triangulated; the triangles use the polygon's own vertices. A planar polygon is
/// thus triangulated exactly; a non-planar one gets the triangulation of its shadow on that
/// plane (its triangles cover the shadow exactly once; in 3-D they are not flat). The
/// coordinates are scaled by a power of two first (exact) so that no test overflows.
///
/// - The fan (v0, vi, vi+1), i = 1..n−2, is used whenever it covers the projection exactly
///   once: no fan triangle winds against the others, the directions v0 → vi turn monotonically
///   through less than a full turn and no other corner lies on v0. Convex polygons, and any
///   polygon star-shaped from v0, keep that fan.
/// - Otherwise the polygon is clipped ear by ear (Meisters; neighbour updates after Eberly): an
///   ear is a strictly convex corner b whose diagonal a–c leaves a and c into the polygon or
///   along its boundary (O'Rourke's in-cone test) and whose closed triangle abc holds no reflex
///   or flat corner other than corners at the same point as a, b or c (a point visited twice,
///   as by the bridge of a polygon with a hole, is one point). Every orientation is exact, so a
///   simple polygon — and a weakly simple one such as a keyhole or two loops touching at a
///   vertex — is covered exactly once, with every triangle wound like the polygon. The work
///   is O(n·r) orientation tests for n corners of which r are reflex.
/// - Degenerate input: a polygon of zero projected area (all corners collinear, or a
///   self-intersecting one whose lobes cancel) gets the fan. When no ear is left, a flat corner
///   (on the line of its neighbours) is dropped, which changes no area; a polygon that is not
///   weakly simple (self-intersecting) has no inside to cover, and what is left of it then gets
///   the fan from its first remaining corner. Triangles naming one vertex twice are never
///   emitted.
class PolygonTriangulator {
public:
    /// `ring`: the corners in order, each an index into `positions`, at least 3, no two
    /// consecutive (cyclically) equal.
    void triangulate(std::span<const Vec4> positions, std::span<const uint32_t> ring,
                     std::vector<uint32_t>& triangles);
    /// Ear tests the last polygon took (0 when it got the fan): the work, bounded by
    /// 16·n + 1024 for n corners whatever the input.
    long earTests() const { return earTests_; }

private:
    bool fanCovers() const;
    void clipEars(std::span<const uint32_t> ring, std::vector<uint32_t>& triangles);
    int turn(int a, int b, int c) const; // orient2d of corners a, b, c times the polygon's sign
    bool isEar(int b) const;
    void updateCorner(int v);

    std::vector<Vec2> p_; // projected, scaled corners
    int sign_ = 0;        // +1 counter-clockwise projection, −1 clockwise
    std::vector<int> prev_, next_;
    std::vector<signed char> turn_; // per corner: +1 convex, 0 flat, −1 reflex
    std::vector<char> ear_, listed_;
    std::vector<int> notConvex_; // corners that are or were reflex or flat
    std::vector<double> expansion_;
    mutable long earTests_ = 0; // isEar calls for the current polygon
};

} // namespace rf
