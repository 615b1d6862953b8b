// Batch clipping for the clip.* nodes: whole rf::Mesh / rf::Lines batches through the triangle
// and segment clippers, with every attribute carried over and counters for stats.json.
#pragma once

#include "core/Math.h"
#include "core/Values.h"
#include "core/clip/LineClip.h"
#include "core/clip/TriangleClip.h"

#include <cstddef>

namespace rf {

/// Triangle clippers of clipMeshHomogeneous.
enum class ClipMethod {
    SutherlandHodgman, ///< the six planes −w ≤ x,y,z ≤ w (and w ≥ ε)
    GuardBand, ///< near, far, w ≥ ε and |x|,|y| ≤ g·w; the rest is left to the scissor
};

enum class LineClipMethod { CohenSutherland, LiangBarsky };
template <> struct ChoiceNames<LineClipMethod> {
    static constexpr std::array<std::pair<LineClipMethod, std::string_view>, 2> values{
        {{LineClipMethod::CohenSutherland, "cohen_sutherland"},
         {LineClipMethod::LiangBarsky, "liang_barsky"}}};
};

/// @brief What a clipper did with a batch. primitivesIn = triviallyAccepted + triviallyRejected +
/// clipped + clippedAway; primitivesOut counts output triangles (a clipped triangle becomes a
/// fan of count − 2) or output segments.
struct ClipCounters {
    size_t primitivesIn = 0;
    size_t triviallyAccepted = 0;
    size_t triviallyRejected = 0;
    size_t clipped = 0;     ///< cut, something remains
    size_t clippedAway = 0; ///< not trivially rejected, but nothing remains after the cuts
    size_t primitivesOut = 0;
};

/// Clips a clip-space mesh triangle by triangle (Sutherland–Hodgman, see clipTriangleHomogeneous).
/// - When every triangle is inside, the mesh is passed through unchanged (its arrays shared,
///   same vertex order). Otherwise trivially accepted triangles are copied unchanged and keep
///   sharing their vertices, an input vertex that survives a cut unchanged is shared as well, and
///   only cut vertices are new; vertices are renumbered in order of first use (unused ones
///   dropped).
/// - Cut vertices get every per-vertex array (positions, normals, colors, texcoords,
///   shadePositions, shadeNormals) as b0·a0 + b1·a1 + b2·a2 with the clipper's weights (not
///   renormalised: linear in clip space is what the rasterizer's perspective-correct interpolation
///   assumes).
/// - Each output triangle copies faceNormals, faceColors, faceMaterials of its source triangle;
///   faceIds too, and when the input has no faceIds the source triangle's index is used, so a
///   clipped triangle always keeps the id of the triangle it came from.
/// - Polygons are fan-triangulated (0, i, i + 1), in the input's winding.
/// guardBand is the factor g ≥ 1 of ClipMethod::GuardBand (ignored otherwise). Bad input
/// (index out of range, attribute array of the wrong size, non-finite position): InputError.
Mesh clipMeshHomogeneous(const Mesh& in, ClipMethod method, double guardBand, Precision precision,
                         ClipCounters& counters);

/// The same in camera space against six frustum planes (clipTriangleFrustum); positions' x, y, z
/// are clipped and w (1 in camera space) is interpolated like an attribute.
Mesh clipMeshFrustum(const Mesh& in, const Frustum& frustum, Precision precision,
                     ClipCounters& counters);

/// Clip-space segments against −w ≤ x,y,z ≤ w and w ≥ ε. Per-segment colors, labels and ids are
/// copied (ids default to the source segment index); rejected segments are dropped.
Lines clipLinesHomogeneous(const Lines& in, LineClipMethod method, Precision precision,
                           ClipCounters& counters);
/// Segments clipped by their x, y against a window; z and w are interpolated along the cut.
Lines clipLines2D(const Lines& in, const ClipWindow2D& window, LineClipMethod method,
                  Precision precision, ClipCounters& counters);
/// Segments clipped by their x, y, z against a box; w is interpolated along the cut.
Lines clipLines3D(const Lines& in, const ClipBox3D& box, LineClipMethod method, Precision precision,
                  ClipCounters& counters);

} // namespace rf
