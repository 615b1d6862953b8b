// mesh@S → mesh@S: face normals by cross product, vertex normals by averaging, orientation.
#pragma once

#include "core/Values.h"

namespace rf {

/// N = normalize((p2 − p1) × (p3 − p1)): counter-clockwise p1 → p2 → p3 seen from the side N
/// points to. A zero-area triangle (collinear or repeated points) gives (0,0,0), never NaN.
/// The edges are scaled by their largest component first, so huge or tiny coordinates neither
/// overflow nor underflow.
Vec3 faceNormal(const Vec3& p1, const Vec3& p2, const Vec3& p3);

/// Fills mesh.faceNormals, one per triangle, from positions.xyz (w is ignored: use it before
/// clip space), on `threads` workers (0 = every core; the same bytes for every count). Only
/// faceNormals is replaced; the other arrays stay shared.
void computeFaceNormals(Mesh& mesh, int threads = 1);

/// How the triangles around a vertex count in its normal.
enum class NormalWeighting {
    Area,  ///< each triangle by its area: (p2 − p1) × (p3 − p1) unnormalized
    Plain, ///< every non-degenerate triangle the same: its unit normal
    /// each triangle's unit normal times its angle at the vertex (Thürmer and Wüthrich 1998): a
    /// polygon counts the same however it was triangulated (a cube's corner gets the diagonal)
    Angle,
};
template <> struct ChoiceNames<NormalWeighting> {
    static constexpr std::array<std::pair<NormalWeighting, std::string_view>, 3> values{
        {{NormalWeighting::Area, "area"},
         {NormalWeighting::Plain, "plain"},
         {NormalWeighting::Angle, "angle"}}};
};

/// Fills mesh.normals: each vertex gets the normalized sum of the weighted normals of the
/// triangles that use it (see NormalWeighting). The angle at a corner is
/// atan2(|e1 × e2|, e1 · e2) of its two edges, each scaled by its largest component; the angle
/// weighted sum is divided by its largest component before it is normalized, so a sum along an
/// axis or a diagonal gives exactly normalize(±1, ±1, ±1) (its direction, in any case, does not
/// change, and nothing overflows). A vertex used by no triangle, only by zero-area triangles,
/// or whose normals cancel exactly gets (0,0,0); the lighting treats a zero normal as "ambient
/// only". On several `threads` the triangles are cut into one range per worker, and every
/// vertex still adds its triangles' contributions in triangle order (see
/// detail::vertexNormalSums): the serial sum, bit for bit, on any number of threads. Only
/// normals is replaced; normalsGiven is cleared. Throws InputError when an index names no
/// vertex.
void computeVertexNormals(Mesh& mesh, NormalWeighting weighting, int threads = 1);
/// The same with NormalWeighting::Area (areaWeighted) or NormalWeighting::Plain.
void computeVertexNormals(Mesh& mesh, bool areaWeighted = true, int threads = 1);

namespace detail {
/// computeVertexNormals' sums (before normalizing) added into sum[0, vertices), which must
/// hold zeros, with the triangles cut into `parts` ranges, one per task on `threads`. A vertex
/// that only one range uses is summed there; a vertex that several use (a seam) is summed
/// after them, range after range, so every vertex adds in triangle order whatever `parts` is.
/// Where more than an eighth of the vertices are seams, each part owns a range of vertices and
/// walks every triangle instead, with the same sums. Returns the number of seam vertices. The
/// indices must name vertices of the mesh.
size_t vertexNormalSums(const Mesh& mesh, NormalWeighting weighting, size_t parts, int threads,
                        Vec3* sum);
} // namespace detail

/// Vertex normals with creases: where the triangles around a vertex bend by more than
/// `creaseAngleDeg` (degrees, in [0, 180]), the vertex is split into one copy per smooth group,
/// and each copy gets the normal of its group alone (weighted as in computeVertexNormals).
/// - The smooth groups of vertex v: its triangles, joined when they share an edge (v, w) of the
///   mesh's indices and their unit normals n1, n2 satisfy n1 · n2 ≥ cos(creaseAngleDeg) (cos
///   is exact at 0°, 60°, 90°, 120° and 180°); groups are the connected sets of that relation,
///   so a ring of faces that turns gradually stays one group. Zero-area triangles join no group
///   and their corners go with v's first group. Vertices the indices keep apart (the (v, vt,
///   vn) vertices of an OBJ, the corners of an STL weld) are not joined.
/// - Copies: v's first group (in triangle order of its first corner) keeps index v; the others
///   are appended after the last vertex, vertex by vertex and group by group, each with every
///   per-vertex attribute of v (position, colour, texcoord, shade data). Only the indices of
///   the corners that move to a copy change: triangles, their order, winding, face ids and
///   every per-face array stay as they are, and a mesh marked orientedOutward stays marked.
/// - A vertex in one group gets the sum computeVertexNormals gives it, in the same order, so
///   with no split (a smooth mesh; any mesh at 180°) the normals are those of
///   computeVertexNormals bit for bit and no array but normals is replaced.
/// At a crease angle below 90° a cube's corners are split into 3, one per face, and their
/// normals are the face normals: 24 vertices, flat faces under Gouraud shading. Works on
/// `threads` workers with the same bytes for every count. Returns the number of copies added.
/// normalsGiven is cleared. Throws InputError for an angle outside [0, 180] or an index out of
/// range.
size_t computeCreaseNormals(Mesh& mesh, double creaseAngleDeg, NormalWeighting weighting,
                            int threads = 1);

/// Makes every triangle of a closed mesh counter-clockwise seen from outside, so face normals
/// point outward, and returns how many triangles it flipped (swapping their 2nd and 3rd index).
/// 1. Triangles are joined across shared edges (vertices are matched by position, so meshes
///    with split vertices work too) and each connected piece is made consistent by walking it:
///    two neighbours must run through their shared edge in opposite directions. Edges shared by
///    more than two triangles are not walked across.
/// 2. Each piece is then turned outward: if it is closed (every edge has exactly two
///    triangles) by the sign of its enclosed volume Σ p1·(p2 × p3)/6; if it is open, or
///    encloses no volume, the orientation of the larger part by area is kept.
/// Existing faceNormals are negated for flipped triangles; existing vertex normals are
/// recomputed (area-weighted) when anything was flipped, unless they are the ones the file gave
/// (normalsGiven): those state the shading normals apart from the winding and are kept. Afterwards
/// the mesh is marked orientedOutward(); a mesh already marked (a procedural shape) is returned at
/// once, with 0.
size_t orientOutward(Mesh& mesh);

/// Σ p1·(p2 × p3)/6 over all triangles, relative to the centroid of the vertices: the enclosed
/// volume, positive when the mesh is counter-clockwise seen from outside.
double signedVolume(const Mesh& mesh);

} // namespace rf
