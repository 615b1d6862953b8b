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
// far first), and an endpoint outside the boundary is replaced by the intersection of the
// segment with it, until the segment is trivially accepted or rejected. t is always taken on
// the original segment, so t0/t1 are exact parameters of the input. At most three passes over
// the boundaries (one is enough in exact arithmetic; a second absorbs rounding); after that the
// endpoints are within rounding of the region and are clamped onto it.
// Non-finite endpoint: InputError naming it; with Precision::Float32 the inputs are rounded to
// float, everything is computed in float, and an input that overflows float is an InputError.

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
// Trivial accept/reject are reported by the same outcode tests as Cohen–Sutherland.

LineClip2D liangBarsky2D(Vec2 p0, Vec2 p1, const ClipWindow2D& window,
                         Precision precision = Precision::Float64);
LineClip3D liangBarsky3D(Vec3 p0, Vec3 p1, const ClipBox3D& box,
                         Precision precision = Precision::Float64);
LineClipHomogeneous liangBarskyClip(Vec4 p0, Vec4 p1, Precision precision = Precision::Float64,
                                    double wEps = kDefaultWEpsilon);

} // namespace rf
