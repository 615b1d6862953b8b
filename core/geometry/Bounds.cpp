#include "core/geometry/Bounds.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rf {

namespace {

template <class V> Bounds boundsOfPoints(const V& points) {
    Bounds b;
    for (const Vec4& p : points) {
        const Vec3 q(p);
        if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z))
            b.add(q);
    }
    return b;
}

} // namespace

double Bounds::largestExtent() const {
    if (empty())
        return 0.0;
    const Vec3 s = size();
    return std::max({s.x, s.y, s.z});
}

Bounds boundsOf(const Mesh& mesh) { return boundsOfPoints(mesh.positions); }
Bounds boundsOf(const Lines& lines) { return boundsOfPoints(lines.points); }
Bounds boundsOf(const Points& points) { return boundsOfPoints(points.positions); }

Sphere boundingSphere(const Mesh& mesh) {
    const Bounds b = boundsOf(mesh);
    if (b.empty())
        throw InputError("the mesh has no finite vertex to frame");
    Sphere s;
    s.centre = b.centre();
    double r2 = 0.0;
    for (const Vec4& p : mesh.positions) {
        const Vec3 q(p);
        if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) {
            const Vec3 d = q - s.centre;
            r2 = std::max(r2, glm::dot(d, d));
        }
    }
    s.radius = std::sqrt(r2);
    return s;
}

std::string boundsText(const Bounds& b) {
    if (b.empty())
        return "empty";
    std::ostringstream s;
    s.precision(6);
    s << "[" << b.lo.x << ", " << b.lo.y << ", " << b.lo.z << "] – [" << b.hi.x << ", " << b.hi.y
      << ", " << b.hi.z << "]";
    return s.str();
}

} // namespace rf
