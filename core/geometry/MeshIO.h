// file → mesh@object: OBJ, OFF, PLY (ascii and binary) and STL (ascii and binary) via OpenMesh.
#pragma once

#include "core/Values.h"

#include <string>

namespace rf {

/// Reads a mesh file into a triangle Mesh in Space::Object.
/// @brief Positions get w = 1; polygons are split into a fan (v0, vi, vi+1); faceIds are
/// 0..n−1 in the order of the triangles; per-vertex colours present in the file are kept in
/// `colors`, scaled to [0,1]. Normals are not read (geometry.normals computes them).
///
/// Before OpenMesh sees the file it is checked here, because OpenMesh silently drops what it
/// cannot use: OBJ and OFF text, PLY (ascii and binary) and STL are scanned for truncation,
/// non-finite coordinates and face indices out of range (OBJ negative indices are relative to
/// the vertices read so far, as the format says). OpenMesh's own messages are captured, never
/// printed. Faces with a repeated vertex are dropped as degenerate.
///
/// Throws InputError("PATH: reason") for a missing or unreadable file, an unknown extension,
/// a malformed or truncated file, a failed read, a mesh without faces, a non-finite
/// coordinate (naming the vertex) and an index out of range (naming the line or face).
Mesh readMeshFile(const std::string& path);

} // namespace rf
