// Shading after visibility: the colour of each pixel of a G-buffer from its triangle and weights.
#pragma once

#include "core/Parallel.h"
#include "core/raster/ZBuffer.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

namespace rf {

/// What shadeGBuffer did, for stats.json.
struct DeferredCounters {
    uint64_t shaded = 0; ///< pixels with a triangle: one shader call each
    uint64_t empty = 0;  ///< pixels without one, left as they were
    uint64_t textured = 0; ///< of the shaded, those a texture was looked up for (textureGBuffer)
};

/// Colours every pixel of `fb` whose G-buffer has a triangle with shade(face, b0, b1, b2,
/// &overflow), the weights those of pixelWeights with the G-buffer's raster settings, and
/// sets the pixel's overflow flag from the shader's; the other pixels keep their colour.
/// `screenMesh` must be the mesh the visibility drew. Rows run on `threads` workers (0 = every
/// core) in fixed chunks, so the bytes do not depend on the count; `shade` is called from
/// several threads at once. Throws InputError when fb has no G-buffer (or one of another
/// size) or a triangle index does not fit the mesh.
void shadeGBuffer(Framebuffer& fb, const Mesh& screenMesh, const FragmentShader& shade, int threads,
                  DeferredCounters& counters);

/// A shader that also gets the pixel (x, y), for work that looks at the neighbourhood (a
/// texture's level of detail from the weights at x + 1 and y + 1, say).
using PixelShader =
    std::function<Vec3f(size_t face, int x, int y, const double b[3], bool* overflow)>;

/// shadeGBuffer with a PixelShader.
void shadeGBufferPixels(Framebuffer& fb, const Mesh& screenMesh, const PixelShader& shade,
                        int threads, DeferredCounters& counters);

/// The checks of shadeGBuffer: throws InputError when fb has no G-buffer, one of another size,
/// or one naming a triangle that `screenMesh` does not have.
void checkGBuffer(const Framebuffer& fb, const Mesh& screenMesh);

/// shadeGBufferPixels with `shade` (any callable of PixelShader's signature) called directly,
/// so a kernel's per-pixel work is compiled into the loop: the same pixels, weights and
/// chunks, so the same bytes.
template <class Shade>
void shadeGBufferPixelsWith(Framebuffer& fb, const Mesh& screenMesh, const Shade& shade,
                            int threads, DeferredCounters& counters) {
    checkGBuffer(fb, screenMesh);
    const size_t rows = size_t(std::max(0, fb.height)), width = size_t(std::max(0, fb.width));
    std::vector<DeferredCounters> perRow(rows);
    parallelFor(
        rows, threads,
        [&](size_t begin, size_t end) {
            PixelWeightsCache weights; // one triangle's set-up across its pixels
            for (size_t y = begin; y < end; ++y) {
                DeferredCounters& c = perRow[y];
                for (size_t x = 0; x < width; ++x) {
                    const size_t i = y * width + x;
                    const int32_t face = fb.triangle[i];
                    if (face < 0) {
                        ++c.empty;
                        continue;
                    }
                    double b[3];
                    weights.at(screenMesh, size_t(face), int(x), int(y), fb.gbufferSubpixelBits,
                               fb.gbufferPerspective, b);
                    bool over = false;
                    fb.color[i] = shade(size_t(face), int(x), int(y), b, &over);
                    fb.overflow[i] = over ? 1 : 0;
                    ++c.shaded;
                }
            }
        },
        16); // rows per chunk
    counters = DeferredCounters{};
    for (const DeferredCounters& c : perRow) {
        counters.shaded += c.shaded;
        counters.empty += c.empty;
    }
}

} // namespace rf
