// mesh@screen → framebuffer: the ray through each pixel centre cast by Intel Embree 3 against
// the screen triangles lifted to (x px, y px, depth) in float, the industrial counterpart of
// renderRaycast for A/B runs.
#pragma once

#include "core/Values.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"
#include "core/visibility/Raycast.h"

#include <cstdint>

namespace rf {

/// Embree's BVH builders: low (Morton codes, fastest build), medium (binned SAH), high (SAH
/// with spatial splits).
enum class EmbreeQuality { Low, Medium, High };

/// @brief Defaults: no culling, one thread, medium build, one ray per call (rtcIntersect1).
struct EmbreeSettings {
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    int threads = 1; ///< ≥ 1; 0 = one per hardware thread (Embree's builder and the rays)
    EmbreeQuality quality = EmbreeQuality::Medium;
    bool packets = false; ///< rays in 4×4 packets (rtcIntersect16) instead of one by one
};

/// What renderEmbree did. Every triangle is culled, degenerate or in the scene.
struct EmbreeCounters {
    uint64_t trianglesIn = 0;
    uint64_t culled = 0;
    uint64_t degenerate = 0; ///< zero screen area in double
    uint64_t inScene = 0;    ///< given to Embree
    uint64_t rays = 0;
    uint64_t hits = 0;
    uint64_t rederived = 0; ///< hits whose depth and weights came from the double ray test
};

/// For every pixel, the triangle Embree reports first along the ray from depth 0 towards depth
/// 1 through the pixel centre (x + ½, y + ½): the nearest in float. Writes colour, depth, primId
/// and overflow as renderRaycast does; other pixels keep fb's contents. Where the double ray
/// test of renderRaycast (castRayAtTriangle) also hits that triangle at the centre, depth and
/// weights are its values, so a pixel on which the two methods agree gets the same bytes;
/// elsewhere (a centre within float rounding of an edge) they come from Embree's barycentrics.
/// Throws InputError as renderRaycast does, RunError when Embree fails.
void renderEmbree(const Mesh& screenMesh, Framebuffer& fb, const EmbreeSettings& settings,
                  const FragmentShader& shade, EmbreeCounters& counters,
                  RaycastTimes* times = nullptr);

} // namespace rf
