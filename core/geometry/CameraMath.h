// world → camera → clip: the look-at basis u, v, n and the normalizing projection matrices.
#pragma once

#include "core/Values.h"

#include <span>

namespace rf {

/// Checks a camera and computes its basis and matrices.
/// - Basis: n = normalize(eye − target) (the camera looks down −n), u = normalize(up × n),
///   v = n × u; cameraFromWorld = [u v n]ᵀ · T(−eye), so the eye goes to the origin and the
///   view direction to −z.
/// - Perspective with d == 0 (by fovy): the OpenGL matrix, aspect = width/height. The window
///   on the near plane (stored in left/right/bottom/top) is top = near·tan(fovy/2),
///   right = top·aspect, bottom = −top, left = −right.
/// - Perspective with d > 0 (by projection-plane distance): the window
///   [left, right] × [bottom, top] lies on the projection plane z = −d. A camera-space point
///   projects to x_p = x/(−z/d), y_p = y/(−z/d) on that plane (projectToPlane), and the window
///   maps to NDC [−1, 1]²: x_ndc = (2·x_p − (right + left))/(right − left), likewise y.
///   Depth uses near/far as in the OpenGL matrix (z_ndc = −1 at −near, +1 at −far). fovyDeg
///   is not used. For an undistorted picture choose (right − left)/(top − bottom) = aspect.
/// - Orthographic: the box [left, right] × [bottom, top] × [−far, −near] maps to [−1, 1]³
///   (near may be ≤ 0 here).
/// - depth Reversed: the matrix's z row is that of clipDepth (near → z = w, far → z = 0);
///   infiniteFar (perspective only): far is not used, the z row is the limit far → ∞.
/// Throws InputError ("camera: ...") for non-finite values, eye == target, up parallel to the
/// view direction (or zero), near ≤ 0 (perspective), near ≥ far (unless infiniteFar), fovy
/// outside (0, 180), d < 0, an empty window (left == right or bottom == top), width or
/// height < 1, infiniteFar with an orthographic projection.
void finalizeCamera(Camera& camera);

/// @brief How transform.projection computes clip z from camera space (x, y and w come from
/// clipFromCamera), exact at the near and far planes. Defaults: a standard perspective depth.
struct DepthMap {
    ProjectionKind projection = ProjectionKind::Perspective;
    DepthRange range = DepthRange::Standard;
    double near = 0.1, far = 100.0;
    bool infiniteFar = false;
};
DepthMap depthMapOf(const Camera& camera);

/// z_clip of the camera-space point (…, z, w) (w = 1 for a point; e = −z is its distance in
/// front of the eye, and the clip w is e in perspective, w in orthographic). Written so that a
/// point on the near plane (e = n·w) gives exactly z_clip = −w_clip (reversed: +w_clip) and one on
/// the far plane (e = f·w) exactly z_clip = w_clip (reversed: 0), for every n < f: the ratio
/// r = (e − n·w)/(f − n) is exactly 0 at near and 1 at far (the same rounded f − n above and
/// below), where the matrix row A·z + B·w rounds A and B apart.
///   perspective standard: z_clip = 2f·r − e        = (e(f + n) − 2fn·w)/(f − n)
///   perspective reversed: z_clip = n·(f·w − e)/(f − n)  (screen depth n(f − e)/((f − n)e))
///   infinite far:         z_clip = e − 2n·w (standard), n·w (reversed: depth n/e)
///   orthographic:         z_clip = 2r − w (standard), (f·w − e)/(f − n) (reversed)
/// The float overload computes in float with n and f rounded to float, so a point on float(n)
/// or float(f) maps exactly too (when float(f) ≤ float(n), or 2·float(f) overflows, it computes
/// in double and rounds).
double clipDepth(const DepthMap& map, double zCamera, double wCamera);
float clipDepth(const DepthMap& map, float zCamera, float wCamera);

/// Camera space → clip space as transform.projection does it: x, y and w by clipFromCamera (in
/// `precision`, as transformPoints), z by clipDepth in the same precision, on `threads` workers
/// (same bytes for any count).
SharedArray<Vec4> projectToClip(std::span<const Vec4> pCamera, const Camera& camera,
                                Precision precision, int threads = 1);

/// cameraFromWorld of the look-at basis (see finalizeCamera); same errors for eye/target/up.
Mat4 lookAtMatrix(const Vec3& eye, const Vec3& target, const Vec3& up);

/// OpenGL perspective: x_clip = (2n/(r−l))·x + ((r+l)/(r−l))·z, y likewise,
/// z_clip = −(f+n)/(f−n)·z − 2fn/(f−n), w_clip = −z; window [l,r]×[b,t] on the near plane.
Mat4 frustumMatrix(double l, double r, double b, double t, double n, double f);

/// OpenGL orthographic: x_ndc = (2x − (r+l))/(r−l), y likewise, z_ndc = (−2z − (f+n))/(f−n).
Mat4 orthographicMatrix(double l, double r, double b, double t, double n, double f);

/// The lecture's perspective projection onto the plane at distance d in front of the eye:
/// x_p = x/(z/d), y_p = y/(z/d), where the lecture's z is the distance along the view
/// direction. The camera looks down −z, so that distance is −z_camera and the result is
/// (x/(−z/d), y/(−z/d), −d), a point on the plane z = −d. Throws InputError when d ≤ 0 or the
/// point lies in the eye's plane (z = 0, no projection) or is not finite.
Vec3 projectToPlane(const Vec3& pCamera, double d);

} // namespace rf
