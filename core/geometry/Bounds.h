// Bounding boxes and spheres of meshes, lines and points: what framing a model needs (the
// fit camera, transform.model's center and fit) and what stats.json reports per space.
#pragma once

#include "core/Values.h"

#include <limits>
#include <string>

namespace rf {

/// An axis-aligned box; empty until a point is added (lo > hi).
struct Bounds {
    Vec3 lo{std::numeric_limits<double>::infinity()};
    Vec3 hi{-std::numeric_limits<double>::infinity()};

    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    void add(const Vec3& p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    Vec3 centre() const { return 0.5 * (lo + hi); }
    Vec3 size() const { return hi - lo; }
    /// The largest of the three extents (0 for a point, or empty).
    double largestExtent() const;
};

/// The box of the stored x, y, z of every position (homogeneous in clip space: not divided),
/// the non-finite ones left out. Empty for no vertices.
Bounds boundsOf(const Mesh& mesh);
Bounds boundsOf(const Lines& lines);
Bounds boundsOf(const Points& points);

/// A sphere around every finite position: centred on the box's centre, with the largest
/// distance from it to a vertex as radius (deterministic; at most half the box's diagonal).
/// Radius 0 for one point; throws InputError for a mesh with no finite vertex.
struct Sphere {
    Vec3 centre{0.0};
    double radius = 0.0;
};
Sphere boundingSphere(const Mesh& mesh);

/// "[x, y, z] – [x, y, z]" with 6 significant digits ("empty" for an empty box).
std::string boundsText(const Bounds& b);

} // namespace rf
