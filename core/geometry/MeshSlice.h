// mesh@S → mesh@S: the triangles [begin, end) of a mesh, with their global face ids and only
// the vertices they use (a rank's share in a sort-last run).
#pragma once

#include "core/Values.h"

#include <cstddef>
#include <utility>

namespace rf {

/// The faces of share `part` of `parts` of a mesh of `faces` triangles: [⌊faces·part/parts⌋,
/// ⌊faces·(part+1)/parts⌋), so the shares are consecutive, cover every face once and differ in
/// size by at most one.
std::pair<size_t, size_t> faceShare(size_t faces, int parts, int part);

/// Triangles [begin, end) of `in`, in order. Per-face arrays are cut to the range; face ids are
/// kept (the face index when `in` has none), so the primitive id plane and the order of equal
/// depths stay those of the whole mesh. The vertices the range uses are kept in their order
/// (indices renumbered), the others dropped; materials, shading and depth range are shared.
/// The whole range returns `in` unchanged, with explicit face ids. Throws InputError for a range
/// outside the mesh or an index out of range.
Mesh sliceFaces(const Mesh& in, size_t begin, size_t end);

} // namespace rf
