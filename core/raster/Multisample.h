// Multisampling's resolve: coverage from N×N samples per pixel, colour shaded once per pixel
// per triangle.
#pragma once

#include "core/raster/Resolve.h"
#include "core/raster/ZBuffer.h"

#include <cstdint>

namespace rf {

/// What resolveMultisamples did, for stats.json.
struct MultisampleCounters {
    uint64_t samples = 0;     ///< samples of the pixels' own N×N blocks (pixels · N²)
    uint64_t covered = 0;     ///< of those, the ones a triangle won (the rest are background)
    uint64_t evaluations = 0; ///< shader calls: one per pixel per distinct triangle it weighs
};

/// The G-buffer of `samples` (width·n × height·n samples on the ordered n×n grid, drawn from
/// `screenMesh` with visibility.zbuffer's G-buffer) resolved to width × height by
/// multisampling: per pixel, the samples `filter` weighs (box: its own n×n block; tent: the
/// 3n×3n around it, weights (1 − |dx|)(1 − |dy|) as resolveSamples) are grouped by the triangle
/// that won them, and each distinct triangle is shaded once, with `shade` at the pixel centre
/// ((x + ½)·n, (y + ½)·n in samples), its colour weighted by the total weight of its samples;
/// background samples (no triangle) keep their own colour, the background. The weights at the
/// pixel centre are the unsnapped triangle's, perspective-corrected as pixelWeights; when the
/// centre is outside the triangle (an edge pixel) they would be extrapolated, so the triangle is
/// evaluated instead at the centroid of its samples in the pixel's neighbourhood (GL's centroid
/// qualifier), which lies inside it, with the screen-space weights clamped to ≥ 0 and
/// renormalized against the subpixel snapping; a triangle with no unsnapped area uses
/// pixelWeights at its first sample. Sums run in double, rounded to float once. Overflow: set
/// when the evaluation of a triangle in the pixel's own block set it. Depth and id: the sample
/// at (n/2, n/2) of each pixel, as resolveSamples. Rows run on `threads` workers, the same bytes
/// for any count; `shade` is called from several threads at once. Throws InputError when
/// n < 1, the size is not a multiple of n, the framebuffer has no G-buffer or a triangle index
/// does not fit the mesh.
Framebuffer resolveMultisamples(const Framebuffer& samples, const Mesh& screenMesh, int n,
                                ResolveFilter filter, const FragmentShader& shade, int threads,
                                MultisampleCounters& counters);

} // namespace rf
