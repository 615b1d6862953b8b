// mesh@object → mesh@object: every triangle scaled about its centroid, vertices unshared.
#pragma once

#include "core/Values.h"

namespace rf::bench {

/// Each triangle (a, b, c) becomes g + factor·(p − g) for p = a, b, c, g = (a + b + c)/3, with
/// three vertices of its own (per-vertex arrays copied to each corner, per-face arrays kept),
/// so the triangles keep their plane, normal and centroid and shrink by `factor`.
/// Applied to source.mesh's soup (corners uniform in [−e, e]³) it gives the benchmark's small
/// triangles: edges about 0.66·2e·factor long, centroids spread over the cube.
/// Throws InputError unless 0 < factor ≤ 1 and the mesh is in object space.
Mesh shrinkTriangles(const Mesh& mesh, double factor);

} // namespace rf::bench
