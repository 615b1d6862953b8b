// mesh@screen → framebuffer: image-precision visibility, one ray per pixel centre in double.
// The projective map camera → (x px, y px, depth) sends rays from the eye to lines parallel
// to the depth axis, so the ray through a pixel centre is a 2-D point-in-triangle test at
// (x + ½, y + ½), and the nearest hit is the one with the largest interpolated 1/w.
#pragma once

#include "core/Values.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"

#include <cstdint>

namespace rf {

/// @brief Defaults: no culling, one thread, automatic grid cell size.
struct RaycastSettings {
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    int threads = 1;  ///< ≥ 1; 0 = one per hardware thread
    int cellSize = 0; ///< grid cell side in pixels; 0 = about the mean bounding-box side
};

/// What renderRaycast did. Every triangle is in exactly one of culled, degenerate, offscreen,
/// gridded.
struct RaycastCounters {
    uint64_t trianglesIn = 0;
    uint64_t culled = 0;
    uint64_t degenerate = 0;   ///< zero screen area in double
    uint64_t offscreen = 0;    ///< no pixel centre of the framebuffer in its bounding box
    uint64_t gridded = 0;      ///< put in the grid
    uint64_t gridRefs = 0;     ///< (triangle, cell) entries of the grid
    uint64_t cellSize = 0;     ///< grid cell side used, pixels
    uint64_t rays = 0;         ///< pixel centres cast
    uint64_t tests = 0;        ///< point-in-triangle tests
    uint64_t hits = 0;         ///< rays that hit a triangle with depth in [0,1]
    uint64_t depthClipped = 0; ///< covering triangles ignored: depth outside [0,1] at the centre
    bool operator==(const RaycastCounters&) const = default;
};

/// The nearest triangle along the ray through (px, py), if any.
struct RayHit {
    bool hit = false;
    uint32_t face = 0;
    double depth = 1.0;      ///< screen-linear depth at the centre
    double invW = 0.0;       ///< interpolated 1/w (1/camera depth for a perspective camera)
    double b[3] = {0, 0, 0}; ///< perspective-correct weights of the face's vertices 0, 1, 2
};

/// Whether (px, py) is inside screen triangle v (x, y only), the weights it has there and the
/// orientation. Edge functions are evaluated with each edge's endpoints in a canonical order
/// (lexicographically smaller first), so two triangles sharing an edge see exactly opposite
/// values. The triangle is closed: a centre exactly on an edge or vertex is inside every
/// triangle that has it (watertight: no ray slips between two triangles, and a ray through
/// the mesh's outer boundary hits); the nearest-hit rule of renderRaycast then reports
/// exactly one of them.
/// λ are the screen-linear weights; false for zero area or a point outside.
bool pointInScreenTriangle(const Vec4 v[3], double px, double py, double lambda[3]);

/// The ray through pixel centre (x + ½, y + ½) against every triangle of `screenMesh` (no grid,
/// no culling): the reference the grid-accelerated renderer is tested against.
RayHit castRayBruteForce(const Mesh& screenMesh, int x, int y);

/// For every pixel, the nearest triangle whose closed area holds the pixel centre (see
/// pointInScreenTriangle) and whose depth there is in [0,1]: nearest = largest perspective-correct
/// 1/w (Σ λ_i / w_i), then smallest depth (orthographic cameras have w = 1), then lowest face
/// index. Writes colour = shade(face, b), depth (screen-linear, unquantized), primId and
/// overflow; other pixels keep fb's contents. Candidates come from a uniform grid of cells
/// over the pixel bounding boxes. Rows are split across threads; each pixel is computed on
/// its own, so the output is the same bytes for every thread count. Throws InputError as
/// renderZBuffer does.
void renderRaycast(const Mesh& screenMesh, Framebuffer& fb, const RaycastSettings& settings,
                   const FragmentShader& shade, RaycastCounters& counters);

} // namespace rf
