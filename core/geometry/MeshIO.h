// file → mesh@object: OBJ, OFF, PLY (ascii and binary) and STL (ascii and binary), read exactly.
#pragma once

#include "core/Values.h"

#include <string>

namespace rf {

/// Reads a mesh file into a triangle Mesh in Space::Object.
/// @brief Positions get w = 1; faceIds are 0..n−1 in the order of the triangles; per-vertex
/// colours present in the file are kept in `colors` (empty when the file has none). Normals
/// and texture coordinates are not read (geometry.normals computes normals).
///
/// Exact: every coordinate written in decimal (or C hexadecimal) is the correctly rounded
/// binary64 of its text (std::from_chars); binary PLY float and double values and binary STL
/// floats are taken bit for bit (a float widens to double exactly). Colours: OBJ
/// "v x y z r g b" and PLY float/double red, green, blue as written, in [0, 1]; PLY integer
/// ones b as b/255.
///
/// Vertices and faces as in the file: vertex i of the file is vertex i of the mesh (OBJ
/// indices are 1-based, negative ones relative to the vertices read so far, "f a/b/c" uses a),
/// and triangles come in face order. STL has no shared vertices: corners with equal
/// coordinates (−0 = +0) are welded into one vertex, numbered by first appearance. A face that
/// names a vertex twice in a row (cyclically) names it once, one that lists the same cycle
/// several times over ("f 1 2 3 4 1 2 3 4") lists it once, and a face left with fewer than
/// three vertices is dropped as degenerate. Polygons are triangulated by PolygonTriangulator
/// (core/geometry/Polygon.h): the fan (v0, vi, vi+1) when it covers the polygon (convex ones),
/// otherwise ear clipping with exact orientation tests, in the plane of the polygon's Newell
/// normal; a non-planar polygon is triangulated as its projection on that plane.
///
/// OBJ "v x y z w" (a weight) is read as x y z. 4OFF vertices are homogeneous, read as
/// (x/w, y/w, z/w); colour, normal and texture columns of OFF are not read. Binary OFF and
/// nOFF are refused.
///
/// Throws InputError("PATH: reason", or "PATH:LINE: reason" for text formats) for a missing
/// or unreadable file, an unknown extension, a malformed or truncated file, a mesh without
/// faces, a non-finite coordinate (naming the vertex), a colour outside [0, 1], an OBJ with
/// colours on some vertices only, an index out of range (naming the line or face), binary OFF
/// and nOFF. Nothing is printed.
Mesh readMeshFile(const std::string& path);

} // namespace rf
