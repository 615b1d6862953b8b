// Shading after visibility: the colour of each pixel of a G-buffer from its triangle and weights.
#pragma once

#include "core/raster/ZBuffer.h"

#include <cstdint>
#include <functional>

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

} // namespace rf
