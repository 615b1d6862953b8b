// mesh@screen → checked triangles: the input checks and small helpers the visibility kernels
// (painter, raycast, BSP) share with the z-buffer's conventions.
#pragma once

#include "core/Values.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"

#include <cmath>
#include <cstdint>
#include <string>

namespace rf {

/// Throws InputError (prefixed with `who`) when the framebuffer's arrays do not match its
/// size, indices are not triples or point past the vertices, faceIds has the wrong size or
/// an id does not fit the int32 id buffer, or a used vertex is not finite or has w ≤ 0.
/// Sizes fb.overflow to width × height when it is not.
void checkScreenMesh(const char* who, const Mesh& screenMesh, Framebuffer& fb);

/// The three screen-space vertices (x px, y px, depth, w) of triangle `face`.
inline void gatherTriangle(const Mesh& mesh, size_t face, Vec4 v[3]) {
    for (int k = 0; k < 3; ++k)
        v[k] = mesh.positions[mesh.indices[3 * face + k]];
}

/// The id written to the primitive-id buffer: faceIds[face], or the face index.
inline int32_t primIdOf(const Mesh& mesh, size_t face) {
    return mesh.faceIds.empty() ? int32_t(face) : int32_t(mesh.faceIds[face]);
}

/// The depth plane of a screen triangle, depth = z0 + a·(x − x0) + b·(y − y0) through its
/// vertex 0 (kept as an origin so large pixel coordinates do not cancel), when its screen
/// area is not zero in double; depthPlaneOf returns false for a triangle seen edge-on.
struct DepthPlane {
    double x0 = 0, y0 = 0, z0 = 0, a = 0, b = 0;
    double at(double x, double y) const { return z0 + a * (x - x0) + b * (y - y0); }
    /// How far p lies behind the plane along the view axis: p.z − at(p.x, p.y) (> 0 farther).
    double behind(const Vec4& p) const { return (p.z - z0) - a * (p.x - x0) - b * (p.y - y0); }
    /// A bound on the rounding of behind(p), for classifying p as on the plane.
    double tolerance(const Vec4& p) const {
        return 1e-10 * (std::abs(p.z - z0) + std::abs(a * (p.x - x0)) + std::abs(b * (p.y - y0))) +
               1e-15;
    }
};
bool depthPlaneOf(const Vec4 v[3], DepthPlane& plane);

/// What every visibility method checks before drawing: the mesh and framebuffer
/// (checkScreenMesh) and that a shader is given. Returns the pixels to draw: the framebuffer,
/// limited by `scissor` when there is one.
PixelRect beginScreenDraw(const char* who, const Mesh& screenMesh, Framebuffer& fb,
                          const FragmentShader& shade,
                          const std::optional<PixelRect>& scissor = std::nullopt);

/// Number of hardware threads when `threads` is 0, else `threads` (must be ≥ 0).
int resolveThreads(const char* who, int threads);

} // namespace rf
