// Point classification for clipping: Cohen–Sutherland outcodes in 2-D (window), 3-D (box) and
// clip space (−w ≤ x,y,z ≤ w), point-inside tests, and the parametric line–plane intersection.
#pragma once

#include "core/Math.h"

#include <string>

namespace rf {

/// @brief The 2-D clip window of the lecture: l ≤ x ≤ r, b ≤ y ≤ t (requires l ≤ r, b ≤ t).
struct ClipWindow2D {
    double l = -1, r = 1, b = -1, t = 1;
};

/// @brief An axis-aligned clip box: l ≤ x ≤ r, b ≤ y ≤ t, and z between the near face z = n and
/// the far face z = f. Either order of n and f is allowed: a camera-space box looking down −z
/// has f < n (e.g. n = −1, f = −2, the lecture's example), an NDC box has n = −1, f = 1.
/// "Behind" (far bit) means beyond z = f on the side away from n; "in front" (near bit) means
/// beyond z = n on the side away from f.
struct ClipBox3D {
    double l = -1, r = 1, b = -1, t = 1, n = -1, f = 1;
};

// 2-D outcode bits, lecture order: the first (leftmost) of four bits is "above".
inline constexpr unsigned kOutTop = 0b1000;    ///< y > t
inline constexpr unsigned kOutBottom = 0b0100; ///< y < b
inline constexpr unsigned kOutRight = 0b0010;  ///< x > r
inline constexpr unsigned kOutLeft = 0b0001;   ///< x < l

// 3-D / clip-space outcode bits, lecture order (bit 1 = leftmost of six = above ... bit 6 = in
// front). The 2-D code of a point is its 3-D code shifted right by two.
inline constexpr unsigned kOut3Top = 1u << 5;    ///< y > t        (clip: y > w)
inline constexpr unsigned kOut3Bottom = 1u << 4; ///< y < b        (clip: y < −w)
inline constexpr unsigned kOut3Right = 1u << 3;  ///< x > r        (clip: x > w)
inline constexpr unsigned kOut3Left = 1u << 2;   ///< x < l        (clip: x < −w)
inline constexpr unsigned kOut3Far = 1u << 1;    ///< behind the far face   (clip: z > w)
inline constexpr unsigned kOut3Near = 1u << 0;   ///< in front of the near face (clip: z < −w)
/// Seventh clip-space bit used only by the clippers: w < wEps (the point would not survive the
/// perspective divide). Not part of outcodeClip().
inline constexpr unsigned kOutW = 1u << 6;

/// Default ε of the w ≥ ε plane of the homogeneous clippers: below any sane near distance, above
/// the range where x/w loses all meaning.
inline constexpr double kDefaultWEpsilon = 1e-12;

/// Outcode of `p` against `window` (four bits, kOutTop … kOutLeft). Non-finite p: InputError.
unsigned outcode2D(Vec2 p, const ClipWindow2D& window);
/// Outcode of `p` against `box` (six bits, kOut3Top … kOut3Near). Non-finite p: InputError.
unsigned outcode3D(Vec3 p, const ClipBox3D& box);
/// Outcode of a clip-space point against the OpenGL volume −w ≤ x ≤ w, −w ≤ y ≤ w, −w ≤ z ≤ w
/// (near is z = −w, far is z = w); `reversed`: 0 ≤ z ≤ w instead (near z = w, far z = 0, the
/// camera's reversed depth). Six bits as outcode3D. Non-finite p: InputError.
unsigned outcodeClip(Vec4 pClip, bool reversed = false);

/// The code written as the lecture does, most significant bit first: outcodeString(9, 4) = "1001".
std::string outcodeString(unsigned code, int bits);

/// Point clipping (closed regions: points on the boundary are inside). Non-finite: InputError.
bool insideWindow(Vec2 p, const ClipWindow2D& window);
bool insideBox(Vec3 p, const ClipBox3D& box);
bool insideClipVolume(Vec4 pClip, bool reversed = false);

/// t where L(t) = (1 − t)·P0 + t·P1 meets the plane A·x + B·y + C·z + D = 0, plane = (A, B, C, D):
/// with d(P) = A·x + B·y + C·z + D, d(L(t)) = (1 − t)·d0 + t·d1 = 0 gives t = d0 / (d0 − d1).
/// t may lie outside [0, 1] (the line, not the segment, meets the plane). When the segment is
/// parallel to the plane (d0 = d1) the result is NaN. Non-finite input: InputError.
/// Lecture: P0 = (1, 0, −0.5), P1 = (1.5, 0, −2.5), plane z = −2 → t = 0.75, L(t).x = 1.375.
double intersectPlane(Vec3 p0, Vec3 p1, Vec4 plane);
/// The same for homogeneous points and a plane through the origin of 4-D space,
/// d(P) = A·x + B·y + C·z + D·w (e.g. (1, 0, 0, 1) is the left clip plane w + x = 0).
double intersectPlaneHomogeneous(Vec4 p0, Vec4 p1, Vec4 plane);

} // namespace rf
