// file → mesh@object (lines@object, points@object): OBJ, OFF, PLY (ascii and binary) and STL
// (ascii and binary), read exactly.
#pragma once

#include "core/Values.h"

#include <string>
#include <vector>

namespace rf {

/// Reads a mesh file into a triangle Mesh in Space::Object.
/// @brief Positions get w = 1; faceIds are 0..n−1 in the order of the triangles; per-vertex
/// colours, normals and texture coordinates present in the file are kept in `colors`, `normals`
/// (with normalsGiven set, so geometry.normals keeps them) and `texcoords` (each empty when the
/// file has none). Normals are kept as written, not normalized.
///
/// Exact: every number written in decimal (or C hexadecimal) is the correctly rounded binary64
/// of its text (std::from_chars); binary PLY float and double values and binary STL floats are
/// taken bit for bit (a float widens to double exactly). This holds for coordinates, normals
/// and texture coordinates alike. Colours: OBJ "v x y z r g b" and PLY float/double red,
/// green, blue as written, in [0, 1]; PLY integer ones b as b/255. Normals: OBJ "vn x y z",
/// PLY vertex properties nx, ny, nz. Texture coordinates: OBJ "vt u [v [w]]" (v defaults to
/// 0, w is not kept), PLY vertex properties u v, s t, texture_u texture_v or texture_s
/// texture_t.
///
/// Vertices and faces as in the file: vertex i of the file is vertex i of the mesh (OBJ
/// indices are 1-based, negative ones relative to the elements read so far, "f v/vt/vn",
/// "f v/vt" and "f v//vn" name a position, a texture coordinate and a normal), and triangles
/// come in face order. OBJ gives normals and texture coordinates per face corner, so a vertex
/// of the mesh is a distinct (v, vt, vn) tuple, as in every OBJ reader: vertex v keeps index v
/// with the vt and vn of the first corner that names it, and each other tuple of the same v
/// (a crease or a texture seam the file itself draws) becomes a new vertex after the file's
/// last one, in order of first appearance, with v's position and colour. A file whose faces
/// name no vt or vn, or name only one per v, keeps exactly its vertex count and order. Either
/// every face corner names a vt (a vn) or none does; a vertex no face uses gets normal
/// (0, 0, 0) and texture coordinate (0, 0). STL has no shared vertices: corners with equal
/// coordinates (−0 = +0) are welded into one vertex, numbered by first appearance. A face that
/// names a vertex twice in a row (cyclically) names it once, one that lists the same cycle
/// several times over ("f 1 2 3 4 1 2 3 4") lists it once, and a face left with fewer than
/// three vertices is dropped as degenerate (two tuples of one v count as one vertex here).
/// Polygons are triangulated by PolygonTriangulator (core/geometry/Polygon.h): the fan
/// (v0, vi, vi+1) when it covers the polygon (convex ones), otherwise ear clipping with exact
/// orientation tests, in the plane of the polygon's Newell normal; a non-planar polygon is
/// triangulated as its projection on that plane.
///
/// OBJ "v x y z w" (a weight) is read as x y z. 4OFF vertices are homogeneous, read as
/// (x/w, y/w, z/w); colour, normal and texture columns of OFF are not read, nor are STL's facet
/// normals. Binary OFF and nOFF are refused. Line and point elements (OBJ l and p, PLY edge)
/// are not part of the mesh: readLinesFile and readPointsFile read them.
///
/// Throws InputError("PATH: reason", or "PATH:LINE: reason" for text formats) for a missing
/// or unreadable file, an unknown extension, a malformed or truncated file, a mesh without
/// faces (saying when the file holds lines or points instead, and which source reads them), a
/// non-finite coordinate, normal or texture coordinate (naming the vertex), a colour outside
/// [0, 1], an OBJ with colours on some vertices only, an OBJ whose corners name a vt (vn) in
/// some faces only, a PLY with some of nx, ny, nz or one of u, v only, an index out of range
/// (position, vt or vn; naming the line or face), binary OFF and nOFF. Nothing is printed.
///
/// OBJ materials: "mtllib" libraries (beside the OBJ, '\\' read as '/') are read with
/// readMaterialLibrary, and each face takes the material its last "usemtl" names:
/// mesh.materials[0] is left for the source's own material (faces before any usemtl, and those
/// of a name no library defines), then one per name used, in order of first use; faceMaterials
/// per triangle. A library that is missing and a name no library defines are not errors: they
/// are added to `notes` (when given), and the faces keep material 0. Without usemtl, or with
/// no name defined, the mesh has the one default material and no faceMaterials.
Mesh readMeshFile(const std::string& path, std::vector<std::string>* notes = nullptr);

/// Reads a Wavefront material library (.mtl): per "newmtl NAME" (the rest of the line, spaces
/// and all) a Material with that name and its "Ka", "Kd", "Ks" (r [g b], finite, ≥ 0), "Ns"
/// (the shininess, [0, 1e9]) and "map_Kd" (the diffuse texture: its options are read past and
/// not applied; the file name is the rest of the line, '\\' as '/', relative to the library's
/// folder). Other statements (d, illum, Ni, Tf, other maps) are left out. Throws InputError
/// ("PATH:LINE: reason") for a missing file, a malformed colour or exponent, or a statement
/// before the first newmtl.
std::vector<Material> readMaterialLibrary(const std::string& path);

/// Reads the line elements of a file as segments in Space::Object (w = 1), ids 0..n−1, no
/// colours or labels: OBJ "l v1 v2 ... vn" is a polyline, its segments (v1, v2), (v2, v3), ...,
/// (vn−1, vn) in order ("l v/vt" names a texture coordinate, checked and not kept); a PLY
/// "edge" element's records are segments (vertex1, vertex2). The file is read and checked as
/// readMeshFile does (exact numbers, the same errors for its vertices and faces, which are
/// otherwise not used). Throws InputError as readMeshFile does, and for a file without line
/// elements (saying what it holds instead).
Lines readLinesFile(const std::string& path);

/// Reads the points of a file in Space::Object (w = 1), ids 0..n−1, with the vertex colours
/// when the file has them: the vertices that OBJ "p v1 v2 ..." elements name, in order, or,
/// when the file has no point elements (a PLY point cloud, an OBJ of "v" lines, any mesh file),
/// every vertex in file order. Read and checked as readMeshFile does. Throws InputError as
/// readMeshFile does, and for a file without vertices.
Points readPointsFile(const std::string& path);

} // namespace rf
