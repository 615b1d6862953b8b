// mesh@object → mesh@world (and any affine space change): model matrices, normal matrix,
// instancing and merging.
#pragma once

#include "core/Values.h"

#include <span>

namespace rf {

Mat4 translationMatrix(const Vec3& t);
Mat4 scaleMatrix(const Vec3& s);
/// Right-handed rotation by `deg` degrees about x, y or z (counter-clockwise looking down the
/// axis towards the origin). Multiples of 90° are exact (sin and cos in {−1, 0, 1}), so four
/// 90° turns or one 360° turn give the identity bit for bit.
Mat4 rotationXMatrix(double deg);
Mat4 rotationYMatrix(double deg);
Mat4 rotationZMatrix(double deg);

/// worldFromObject = T · Rz · Ry · Rx · S: a point is scaled first, then rotated about x, then
/// about y, then about z, then translated. Throws InputError for non-finite values.
Mat4 modelMatrix(const Vec3& translate, const Vec3& rotateDeg, const Vec3& scale);

/// The matrix that carries normals under `m`: (M₃ₓ₃⁻¹)ᵀ, M₃ₓ₃ the upper-left 3 × 3 (normals
/// stay perpendicular to transformed tangents under non-uniform scale). For a singular M₃ₓ₃
/// (a zero scale) it returns the cofactor matrix det·M⁻ᵀ extended by continuity, which still
/// maps normals of the flattened surface in the right direction.
Mat3 normalMatrix(const Mat4& m);

/// Applies `outFromIn` to positions (transformPoint, in `precision`) and the normal matrix to
/// normals and faceNormals (renormalized; a zero normal stays zero), sets `space = outSpace`,
/// keeps everything else (shadePositions/shadeNormals are world-space data and stay as they
/// are). When det(M₃ₓ₃) < 0 (a mirror) the winding of every triangle is reversed, so triangles
/// stay counter-clockwise seen from the side their normals point to.
/// The output shares every array it does not rewrite (colors, faceIds, ... and indices unless
/// mirrored) with `in`. Positions and normals are computed on `threads` workers (0 = every
/// core), with the same bytes for every thread count.
Mesh transformMesh(const Mesh& in, const Mat4& outFromIn, Space outSpace, Precision precision,
                   int threads = 1);

/// transformPoint(outFromIn, p, precision) for every point, on `threads` workers.
SharedArray<Vec4> transformPoints(std::span<const Vec4> in, const Mat4& outFromIn,
                                  Precision precision, int threads = 1);

/// Normals carried by the normal matrix and renormalized (a zero normal stays zero), as
/// transformMesh does, on `threads` workers.
SharedArray<Vec3> transformNormals(std::span<const Vec3> in, const Mat3& normalFromIn,
                                   Precision precision, int threads = 1);

/// One copy of `in` per matrix, concatenated: instance k is transformMesh(in, m[k]); its face i
/// gets the id k·B + faceIds[i], B = max(faceIds) + 1 (= F for ids 0..F−1, so k·F + i). Throws
/// InputError when the ids would overflow 32 bits. No matrices → an empty mesh in `outSpace`.
/// One matrix → transformMesh (arrays shared likewise), with faceIds filled in when missing.
Mesh instanceMesh(const Mesh& in, std::span<const Mat4> outFromIn, Space outSpace,
                  Precision precision, int threads = 1);

/// Concatenates meshes that live in the same space. Materials are appended and faceMaterials
/// remapped; face ids of mesh j are offset by the sum of (max id + 1) over meshes 0..j−1, so
/// they stay unique. An attribute present only in some inputs:
///  - normals / faceNormals: computed (area-weighted / cross product) for the meshes lacking them;
///  - colors (per-vertex kd from a file): filled with the kd of the vertex's first face's
///    material for the meshes lacking them;
///  - texcoords: (0, 0) for the meshes lacking them;
///  - faceColors / shadePositions / shadeNormals: these come from shading, and all inputs must
///    then share the same shading mode (and pixelLighting), else InputError.
/// The merged normals count as given (normalsGiven, kept by geometry.normals) when those of any
/// input were: a file's normals are never dropped by merging.
/// Throws InputError for no meshes, different spaces, or more than 2³² vertices or ids.
/// A single mesh is passed on with its arrays shared.
Mesh mergeMeshes(std::span<const Mesh* const> meshes);

} // namespace rf
