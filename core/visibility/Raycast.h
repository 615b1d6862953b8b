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

/// @brief Defaults: no culling, one thread, leaves of at most 8 triangles.
struct RaycastSettings {
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    int threads = 1;  ///< ≥ 1; 0 = one per hardware thread
    int leafSize = 8; ///< most triangles in a BVH leaf, in [1, kMaxRaycastLeafSize]
};

constexpr int kMaxRaycastLeafSize = 64;

/// What renderRaycast did. Every triangle is in exactly one of culled, degenerate, offscreen,
/// inBvh. The counts do not depend on the thread count.
struct RaycastCounters {
    uint64_t trianglesIn = 0;
    uint64_t culled = 0;
    uint64_t degenerate = 0;   ///< zero screen area in double
    uint64_t offscreen = 0;    ///< no pixel centre of the framebuffer in its bounding box
    uint64_t inBvh = 0;        ///< put in the bounding volume hierarchy
    uint64_t nodes = 0;        ///< BVH nodes, leaves included
    uint64_t leaves = 0;       ///< BVH leaves
    uint64_t bvhDepth = 0;     ///< longest root-to-leaf path, in nodes
    uint64_t rays = 0;         ///< pixel centres cast
    uint64_t nodeVisits = 0;   ///< BVH nodes entered by a tile of rays
    uint64_t tests = 0;        ///< point-in-triangle tests
    uint64_t hits = 0;         ///< rays that hit a triangle with depth in [0,1]
    uint64_t depthClipped = 0; ///< tested triangles ignored: depth outside [0,1] at the centre
    bool operator==(const RaycastCounters&) const = default;
};

/// Wall-clock times of renderRaycast's two phases, in milliseconds.
struct RaycastTimes {
    double buildMs = 0.0; ///< triangle set-up and BVH build
    double traceMs = 0.0; ///< casting every ray and writing the framebuffer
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

/// The hit of the ray through pixel centre (x + ½, y + ½) with screen triangle v alone (face
/// index `face`), when the centre is in its closed area and the depth there is in [0,1]: the
/// per-triangle test renderRaycast and castRayBruteForce use, bit for bit.
RayHit castRayAtTriangle(const Vec4 v[3], uint32_t face, int x, int y);

/// The ray through pixel centre (x + ½, y + ½) against every triangle of `screenMesh` (no BVH,
/// no culling): the reference the BVH-accelerated renderer is tested against.
RayHit castRayBruteForce(const Mesh& screenMesh, int x, int y);

/// For every pixel, the nearest triangle whose closed area holds the pixel centre (see
/// pointInScreenTriangle) and whose depth there is in [0,1]: nearest = largest perspective-correct
/// 1/w (Σ λ_i / w_i), then smallest depth (orthographic cameras have w = 1), then lowest face
/// index. Writes colour = shade(face, b), depth (screen-linear, unquantized), primId,
/// overflow and hitInvW (the hit's 1/w; the plane is made, zero, when fb has none); other
/// pixels keep fb's contents.
/// Candidates come from a bounding volume hierarchy over the triangles' pixel boxes and 1/w
/// ranges (binned SAH on centroids, the cost of a box its pixel count: the share of rays that
/// enter it). Rays go in 8×8 tiles that share one front-to-back traversal (the child with the
/// larger 1/w first); a node is skipped when its largest 1/w is below the nearest hit of every
/// ray of the tile under it, so equal hits are all tested and the tie rule holds. Tile rows are
/// spread over threads; each pixel's result depends on its tile alone, so the output is the
/// same bytes for every thread count. Throws InputError as renderZBuffer does, and for a leaf
/// size outside [1, kMaxRaycastLeafSize].
void renderRaycast(const Mesh& screenMesh, Framebuffer& fb, const RaycastSettings& settings,
                   const FragmentShader& shade, RaycastCounters& counters,
                   RaycastTimes* times = nullptr);

} // namespace rf
