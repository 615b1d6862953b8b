// Segment clipping in 2-D (window), 3-D (box) and clip space (−w ≤ x,y,z ≤ w plus w ≥ ε):
// Cohen–Sutherland (outcodes + iterative subdivision) and Liang–Barsky (parametric interval).
#pragma once

#include "core/Math.h"
#include "core/clip/Outcode.h"

#include <array>
#include <vector>

namespace rf {

/// How a primitive came out of a clipper: trivially accepted (every outcode 0000), trivially
/// rejected (AND of the outcodes ≠ 0), clipped (something visible remains after subdivision) or
/// rejected after subdivision (nothing remains).
enum class ClipOutcome { TrivialAccept, TrivialReject, Clipped, Rejected };

const char* clipOutcomeName(ClipOutcome outcome);

/// @brief A clipped segment: the visible part is p0–p1 = L(t0)–L(t1) of the input line
/// L(t) = (1 − t)·P0 + t·P1, with 0 ≤ t0 ≤ t1 ≤ 1. A coordinate that was cut by a plane is set
/// exactly on that plane. When nothing is visible, p0/p1 are the input endpoints and t0 = 1,
/// t1 = 0.
template <class P> struct LineClipResult {
    ClipOutcome outcome = ClipOutcome::TrivialReject;
    P p0{};
    P p1{};
    double t0 = 1.0;
    double t1 = 0.0;
    bool visible() const {
        return outcome == ClipOutcome::TrivialAccept || outcome == ClipOutcome::Clipped;
    }
};
using LineClip2D = LineClipResult<Vec2>;
using LineClip3D = LineClipResult<Vec3>;
using LineClipHomogeneous = LineClipResult<Vec4>;

/// One step of Cohen–Sutherland: the two outcodes after the step (the first entry holds the
/// codes of the input endpoints).
struct OutcodePair {
    unsigned c0 = 0;
    unsigned c1 = 0;
};

// Cohen–Sutherland as in the lecture: trivial accept (both codes 0) and reject (AND ≠ 0); else
// the boundaries are visited in the order of the lecture's example (l, r, b, t; in 3-D near,
// far first), and an endpoint outside the boundary is replaced by the intersection of the input
// line with it, until the segment is trivially accepted or rejected.
//
// Exact at every magnitude (both algorithms, every region, float32 and float64): each decision
// — which side of a boundary a crossing lies on, which of two crossings comes first, whether
// anything is visible — is made exactly, with expansions of the endpoints scaled by a power of
// two (core/clip/Expansion.h), and
//  - the cut coordinate of a cut endpoint equals the boundary exactly (x = l, y = t, z = −w …);
//  - every other coordinate is the exact intersection of the input line with the boundary,
//    rounded: its relative error is at most 5·2^-53 in float64 (one rounding each of the exact
//    numerator and denominator and of their quotient), and at most 2^-24 + 2^-50 in float32 (the
//    same, then the rounding to float), plus half the smallest subnormal for a result that
//    falls in the subnormal range; a coordinate of a corner may instead be set exactly on the
//    second boundary when it rounds a unit outside it;
//  - so a cut endpoint lies on the input line to within those few units in the last place of
//    its own coordinates, not of the endpoints', whatever the endpoints' magnitude (1e-30 and
//    1e30 mixed, up to DBL_MAX), and nothing overflows for finite input.
// In float64 this holds while every nonzero coordinate and bound is within a factor 2^450 of
// the largest (beyond that, products of the scaled values can underflow and the bound gains an
// absolute 2^-1000 of the largest magnitude); in float32 it always holds. t0/t1 are the crossings'
// parameters rounded (relative error a few units of 2^-53). An endpoint that was not cut is
// returned as given. Non-finite endpoint: InputError naming it; with Precision::Float32 the inputs
// are rounded to float first (an input that overflows float is an InputError) and every result is a
// float.

LineClip2D cohenSutherland2D(Vec2 p0, Vec2 p1, const ClipWindow2D& window,
                             Precision precision = Precision::Float64);
/// The outcode pairs after each subdivision step of cohenSutherland2D (first: the input codes).
std::vector<OutcodePair> cohenSutherland2DSteps(Vec2 p0, Vec2 p1, const ClipWindow2D& window);
LineClip3D cohenSutherland3D(Vec3 p0, Vec3 p1, const ClipBox3D& box,
                             Precision precision = Precision::Float64);
/// Clip-space segment against −w ≤ x,y,z ≤ w and w ≥ wEps (so no visible point has w ≤ 0).
LineClipHomogeneous cohenSutherlandClip(Vec4 p0, Vec4 p1, Precision precision = Precision::Float64,
                                        double wEps = kDefaultWEpsilon);

// Liang–Barsky: with d_k(P) the inside distance to boundary k, the visible interval is
// t0 = max over entering boundaries (d_k(P0) < 0) of d_k(P0) / (d_k(P0) − d_k(P1)) and
// t1 = min over leaving boundaries (d_k(P1) < 0) of the same; nothing is visible when t0 > t1.
// The maxima, minima and t0 > t1 are decided exactly and the endpoints computed as above.
// Trivial accept/reject are reported by the same outcode tests as Cohen–Sutherland.

LineClip2D liangBarsky2D(Vec2 p0, Vec2 p1, const ClipWindow2D& window,
                         Precision precision = Precision::Float64);
LineClip3D liangBarsky3D(Vec3 p0, Vec3 p1, const ClipBox3D& box,
                         Precision precision = Precision::Float64);
LineClipHomogeneous liangBarskyClip(Vec4 p0, Vec4 p1, Precision precision = Precision::Float64,
                                    double wEps = kDefaultWEpsilon);

} // namespace rf
