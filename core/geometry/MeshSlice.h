// mesh@S → mesh@S: the triangles [begin, end) of a mesh, with their global face ids and only
// the vertices they use (a rank's share in a sort-last run).
#pragma once

#include "core/Values.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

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

/// Which faces and vertices a source that generates its mesh face by face puts in share `part`
/// of `parts` (faceShare of `faces`), with the share's halo (see Mesh::Share).
struct ShareLayout {
    uint64_t begin = 0, end = 0;            ///< the share's faces
    uint64_t haloBefore = 0, haloAfter = 0; ///< faces of the halo before and after them
    /// The faces, by their id in the whole mesh, in its order: the halo before, the share, the
    /// halo after.
    std::vector<uint32_t> faces;
    std::vector<uint32_t> vertices; ///< the vertices they use, by id in the whole mesh, ascending
    std::vector<uint32_t> indices;  ///< three per face of `faces`, into `vertices`
};
/// `corners(f, v)` writes the three vertex ids of face f of the whole mesh into v[0..2];
/// `candidates(begin, end)` gives ranges of face ids outside [begin, end), ascending and not
/// overlapping, that hold every face sharing a vertex with the range (the halo is found among
/// them). With one part, the whole mesh in order: every face, every vertex a face uses. Throws
/// InputError for a bad part, a candidate range inside the share or past the mesh, or more than
/// 2^32 faces.
ShareLayout
shareLayout(uint64_t faces, int parts, int part,
            const std::function<void(uint64_t, uint32_t*)>& corners,
            const std::function<std::vector<std::pair<uint64_t, uint64_t>>(uint64_t, uint64_t)>&
                candidates);

/// Share `part` of `parts` of a whole mesh with its halo (Mesh::Share), for a source that
/// cannot make its share alone: the layout shareLayout finds among every other face, each
/// per-vertex and per-face array gathered from `in`, orientation mark kept. `in` must have no
/// face ids or face ids 0 … F − 1 (a source's); otherwise, or with one part, `in` comes back
/// whole. Throws InputError for an index out of range.
Mesh shareOfMesh(const Mesh& in, int parts, int part);

/// A share's own faces without its halo (Mesh::Share): sliceFaces of the faces between the halos,
/// no longer marked a share. A mesh that is not a share comes back as it is. Throws RunError
/// when the share's faces are no longer where the mark says (a stage between the source and here
/// added, dropped or reordered faces).
Mesh dropHalo(const Mesh& in);

} // namespace rf
