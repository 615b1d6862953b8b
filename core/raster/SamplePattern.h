// samples in screen space → the N×N samples of each pixel where the sample pattern puts them:
// the rotated grid drawn by the z-buffer as N² passes over dyadically shifted meshes.
#pragma once

#include "core/Values.h"
#include "core/raster/ZBuffer.h"

namespace rf {

/// Where sample (i, j) of a pixel lies, in pixels from the pixel's corner, both in [0, 1):
/// Ordered ((i + ½)/n, (j + ½)/n); Rotated ((i·n + j + ½)/n², (j·n + n − 1 − i + ½)/n²), the
/// ordered grid turned by atan(1/n) (steps (n, −1)/n² along i and (1, n)/n² along j, the same
/// length, at right angles), each of the n² sample columns and rows of the pixel's n²×n²
/// lattice holding one sample (n-rooks). For n a power of two both are multiples of
/// 2^-(2·log2 n + 1): dyadic.
Vec2 sampleOffset(SamplePattern pattern, int n, int i, int j);

/// What renderZBufferSamples did beyond the z-buffer's own counters.
struct SamplePassCounters {
    int passes = 0; ///< 1 for the ordered grid, n² for the rotated one
};

/// Draws `sampleMesh` (positions in samples: the picture's pixels × n, as transform.viewport
/// maps them for a camera with supersample n) into `fb` (width·n × height·n), sample (i, j)
/// of pixel (x, y) stored at (x·n + i, y·n + j) and tested at (x, y) + sampleOffset(pattern,
/// n, i, j). Ordered: one renderZBuffer at the sample resolution. Rotated: one pass per (i, j)
/// at the picture's resolution over the mesh mapped to pixels and shifted so that its pixel
/// centres fall on the samples, p/n + (½ − offset), with subpixel bits + log2 n: dividing by
/// n = 2^k and shifting by a multiple of the snapping step commute with snapping, so each
/// sample is snapped, filled (the same fill rule) and depth-tested exactly as the sample grid
/// at that position would be, and a watertight mesh still covers every sample once. The
/// passes' planes are interleaved into `fb` (G-buffer too, its triangles the mesh's); counters
/// summed over the passes. Throws InputError for a rotated pattern with n not a power of two,
/// subpixel bits + log2 n > 16, a scissor, planes left out (ZBufferSettings::planes), or fb not
/// width·n × height·n of whole pixels; and whatever renderZBuffer throws.
void renderZBufferSamples(const Mesh& sampleMesh, Framebuffer& fb, int n, SamplePattern pattern,
                          const ZBufferSettings& settings, const SurfaceShading& shading,
                          ZBufferCounters& counters, SamplePassCounters* passes = nullptr);

} // namespace rf
