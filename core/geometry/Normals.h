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

/// Fills mesh.normals: each vertex gets the normalized sum of the normals of the triangles that
/// use it. areaWeighted: each triangle counts with its area, (p2 − p1) × (p3 − p1) unnormalized;
/// otherwise every non-degenerate triangle counts the same (unit normals). A vertex used by no
/// triangle, only by zero-area triangles, or whose normals cancel exactly gets (0,0,0); the
/// lighting treats a zero normal as "ambient only". On several `threads` each worker owns a
/// range of vertices and walks all triangles, so every vertex still adds its triangles'
/// contributions in triangle order: the serial sum, bit for bit, on any number of threads.
/// Only normals is replaced.
void computeVertexNormals(Mesh& mesh, bool areaWeighted = true, int threads = 1);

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
/// recomputed (area-weighted) when anything was flipped. Afterwards the mesh is marked
/// orientedOutward(); a mesh already marked (a procedural shape) is returned at once, with 0.
size_t orientOutward(Mesh& mesh);

/// Σ p1·(p2 × p3)/6 over all triangles, relative to the centroid of the vertices: the enclosed
/// volume, positive when the mesh is counter-clockwise seen from outside.
double signedVolume(const Mesh& mesh);

} // namespace rf
