// world → camera → clip: the look-at basis u, v, n and the normalizing projection matrices.
#pragma once

#include "core/Values.h"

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
/// Throws InputError ("camera: ...") for non-finite values, eye == target, up parallel to the
/// view direction (or zero), near ≤ 0 (perspective), near ≥ far, fovy outside (0, 180),
/// d < 0, an empty window (left == right or bottom == top), width or height < 1.
void finalizeCamera(Camera& camera);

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
