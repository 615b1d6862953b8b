// Triangle clipping, Sutherland–Hodgman: clip space against −w ≤ x,y,z ≤ w (plus w ≥ ε, or the
// guard-band planes |x|,|y| ≤ g·w), and camera space against the six frustum planes.
#pragma once

#include "core/Math.h"
#include "core/Values.h"
#include "core/clip/LineClip.h"
#include "core/clip/Outcode.h"

#include <array>
#include <span>

namespace rf {

/// Capacity of a clipped triangle: each plane adds at most one vertex to a convex polygon, so
/// 3 + 6 = 9 for the six volume planes, plus one for the w ≥ ε plane.
inline constexpr int kMaxClipVertices = 10;

// Plane masks of clipTriangleHomogeneous (bits as the clip-space outcode).
inline constexpr unsigned kClipPlaneNear = kOut3Near;
inline constexpr unsigned kClipPlaneFar = kOut3Far;
inline constexpr unsigned kClipPlaneLeft = kOut3Left;
inline constexpr unsigned kClipPlaneRight = kOut3Right;
inline constexpr unsigned kClipPlaneBottom = kOut3Bottom;
inline constexpr unsigned kClipPlaneTop = kOut3Top;
inline constexpr unsigned kClipPlaneW = kOutW;
/// The six volume planes and w ≥ ε.
inline constexpr unsigned kClipPlanesAll = 0x7Fu;

/// @brief A vertex of a clipped polygon. `bary` are the weights of the ORIGINAL triangle's three
/// vertices (b0 + b1 + b2 = 1), so any attribute is a = b0·a0 + b1·a1 + b2·a2 — in clip space
/// these are the true barycentric weights of the 3-D triangle, so perspective-correct
/// interpolation downstream stays exact. `corner` is 0, 1 or 2 when the vertex is that input
/// vertex unchanged (position exactly as given), −1 for a vertex made by a cut.
struct ClipVertex {
    Vec4 position{0.0};
    Vec3 bary{0.0};
    int corner = -1;
};

/// @brief A clipped triangle: a convex polygon of `count` vertices (0 or 3..kMaxClipVertices) in
/// the input's winding order; fan-triangulate as (0, i, i+1). A trivially accepted triangle is
/// returned as its three input vertices.
struct ClippedPolygon {
    ClipOutcome outcome = ClipOutcome::TrivialReject;
    int count = 0;
    std::array<ClipVertex, kMaxClipVertices> vertices{};
    std::span<const ClipVertex> view() const { return {vertices.data(), size_t(count)}; }
    int triangleCount() const { return count >= 3 ? count - 2 : 0; }
};

/// Sutherland–Hodgman in clip space against the planes in `planeMask` (default: all of
/// −w ≤ z ≤ w, −g·w ≤ x ≤ g·w, −g·w ≤ y ≤ g·w, and w ≥ wEps so that no surviving vertex has w ≤ 0).
/// Signed distances d = w + z, w − z, g·w + x, …, w − wEps; an edge crossing a plane is cut at
/// t = d_in / (d_in − d_out), always measured from its inside vertex, so a shared edge gives the
/// same point in both triangles; the cut coordinate is then set exactly on the plane.
/// guardBand = g ≥ 1 widens the x/y planes. Precision::Float32 rounds the inputs to float and
/// computes in float. With DepthRange::Reversed the depth planes are those of 0 ≤ z ≤ w (near
/// w − z, snapped to z = w; far z, snapped to z = 0). Non-finite input, g < 1 or wEps < 0:
/// InputError.
ClippedPolygon clipTriangleHomogeneous(std::span<const Vec4, 3> pClip,
                                       unsigned planeMask = kClipPlanesAll,
                                       Precision precision = Precision::Float64,
                                       double guardBand = 1.0, double wEps = kDefaultWEpsilon,
                                       DepthRange range = DepthRange::Standard);

/// Guard-band clipping: only near, far, w ≥ ε and |x|, |y| ≤ g·w are clipped analytically; what
/// lies between the viewport and the guard band is left to the rasterizer's scissor.
ClippedPolygon clipTriangleGuardBand(std::span<const Vec4, 3> pClip, double guardBand,
                                     Precision precision = Precision::Float64,
                                     double wEps = kDefaultWEpsilon,
                                     DepthRange range = DepthRange::Standard);

// Frustum plane indices (same bit order as outcode3D: planes[k] ↔ bit 1 << k).
inline constexpr int kFrustumNear = 0;
inline constexpr int kFrustumFar = 1;
inline constexpr int kFrustumLeft = 2;
inline constexpr int kFrustumRight = 3;
inline constexpr int kFrustumBottom = 4;
inline constexpr int kFrustumTop = 5;

/// @brief Six camera-space planes (A, B, C, D), inside where A·x + B·y + C·z + D ≥ 0. The camera
/// sits at the origin looking down −z with y up: near is z = −near, far is z = −far.
struct Frustum {
    std::array<Vec4, 6> planes{};
};

/// Symmetric perspective frustum: |y| ≤ tan(fovy/2)·(−z), |x| ≤ aspect·tan(fovy/2)·(−z),
/// near ≤ −z ≤ far. Needs 0 < fovyDeg < 180, aspect > 0, 0 < near < far (else InputError).
Frustum makePerspectiveFrustum(double fovyDeg, double aspect, double near, double far);
/// Off-centre perspective frustum through the window l..r × b..t on the plane z = −near
/// (glFrustum convention). Needs l < r, b < t, 0 < near < far.
Frustum makeWindowFrustum(double l, double r, double b, double t, double near, double far);
/// Orthographic box l ≤ x ≤ r, b ≤ y ≤ t, near ≤ −z ≤ far. Needs l < r, b < t, near < far.
Frustum makeOrthographicFrustum(double l, double r, double b, double t, double near, double far);

/// Outcode of a camera-space point against the frustum (bits as outcode3D).
unsigned outcodeFrustum(Vec3 pCamera, const Frustum& frustum);

/// Sutherland–Hodgman in camera space against the six frustum planes (same cut rule as the
/// homogeneous clipper; axis-aligned planes snap the cut coordinate). Output w = 1.
ClippedPolygon clipTriangleFrustum(std::span<const Vec3, 3> pCamera, const Frustum& frustum,
                                   Precision precision = Precision::Float64);

} // namespace rf
