#include "core/geometry/Framing.h"

#include "core/Error.h"
#include "core/geometry/CameraMath.h"

#include <algorithm>
#include <cmath>

namespace rf {

Vec3 viewDirection(double azimuthDeg, double elevationDeg) {
    const double az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
    return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

void frameSphere(Camera& camera, const Sphere& sphere, const Vec3& direction, double margin) {
    if (!(sphere.radius > 0) || !std::isfinite(sphere.radius) || !isFinite(Vec4(sphere.centre, 1)))
        throw InputError("camera: fit: the mesh's bounding sphere has radius " +
                         std::to_string(sphere.radius) + "; a single point cannot be framed");
    const double len = glm::length(direction);
    if (!(len > 0) || !std::isfinite(len))
        throw InputError("camera: fit: the view direction has no length");
    const Vec3 dir = direction / len;
    const double r = sphere.radius * margin;
    const double aspect = double(camera.width) / double(camera.height);
    double distance;
    if (camera.projection == ProjectionKind::Perspective) {
        // tan of the half-angles: from fovy and the aspect, or from the window at distance d.
        double tanY = std::tan(glm::radians(camera.fovyDeg) / 2), tanX = tanY * aspect;
        if (camera.d > 0) {
            tanY = std::min(camera.top, -camera.bottom) / camera.d;
            tanX = std::min(camera.right, -camera.left) / camera.d;
        }
        const double half = std::atan(std::min(tanX, tanY));
        distance = r / std::sin(half);
    } else {
        const double halfHeight = r * std::max(1.0, 1.0 / aspect);
        camera.top = halfHeight;
        camera.bottom = -halfHeight;
        camera.right = halfHeight * aspect;
        camera.left = -camera.right;
        distance = 3.0 * r;
    }
    camera.target = sphere.centre;
    camera.eye = sphere.centre + distance * dir;
    if (std::abs(glm::dot(glm::normalize(camera.up), dir)) > 0.999999)
        camera.up = Vec3(0.0, 0.0, dir.y > 0 ? -1.0 : 1.0);
    const double slack = 1.02 * sphere.radius;
    camera.near = std::max(distance - slack, 1e-3 * distance);
    camera.far = distance + slack;
    finalizeCamera(camera);
}

} // namespace rf
