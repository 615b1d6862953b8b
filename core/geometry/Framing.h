// Framing a model: a camera placed to see a bounding sphere whole, from a direction given by
// azimuth and elevation, with a margin; near and far hug the sphere.
#pragma once

#include "core/Values.h"
#include "core/geometry/Bounds.h"

namespace rf {

/// The unit direction from the target to the eye for azimuth (about +y, from +z towards +x)
/// and elevation (up from the xz-plane), in degrees: (0, 0) is +z, the default camera's view
/// down −z; (90, 0) is +x; elevation 90 looks straight down.
Vec3 viewDirection(double azimuthDeg, double elevationDeg);

/// Places `camera` (its projection, fovy or d, window and size already set) so that `sphere`,
/// enlarged by `margin` (≥ 1: 1 touches the frame), fits the view: target = the centre, eye
/// along `direction` (target → eye, any length) at the distance where the sphere's silhouette
/// fits the narrower half-angle of the frustum (perspective) or with a window around it
/// (orthographic), near and far at the sphere's front and back (2 % slack; near at least
/// 10⁻³ of the distance). `up` is kept unless nearly parallel to the direction, then −z
/// (or +z) is used. Then finalizeCamera. Throws InputError for a sphere of radius 0 or
/// non-finite values.
void frameSphere(Camera& camera, const Sphere& sphere, const Vec3& direction, double margin);

} // namespace rf
