// Shading after visibility: the colour of each pixel of a G-buffer from its triangle and weights.
#include "core/shade/Deferred.h"

#include "core/Error.h"
#include "core/Parallel.h"

#include <string>
#include <vector>

namespace rf {

void shadeGBuffer(Framebuffer& fb, const Mesh& screenMesh, const FragmentShader& shade, int threads,
                  DeferredCounters& counters) {
    if (!shade)
        throw InputError("deferred shading: no fragment shader given");
    shadeGBufferPixels(
        fb, screenMesh,
        [&shade](size_t face, int, int, const double b[3], bool* over) {
            return shade(face, b[0], b[1], b[2], over);
        },
        threads, counters);
}

void shadeGBufferPixels(Framebuffer& fb, const Mesh& screenMesh, const PixelShader& shade,
                        int threads, DeferredCounters& counters) {
    const size_t n = size_t(std::max(0, fb.width)) * size_t(std::max(0, fb.height));
    if (fb.triangle.empty())
        throw InputError("the framebuffer has no G-buffer: set \"gbuffer\": true on the "
                         "visibility.zbuffer node that draws it");
    if (fb.triangle.size() != n || fb.color.size() != n || fb.overflow.size() != n)
        throw InputError("the G-buffer is " + std::to_string(fb.triangle.size()) +
                         " pixels, the framebuffer " + std::to_string(fb.width) + "x" +
                         std::to_string(fb.height));
    if (!shade)
        throw InputError("deferred shading: no pixel shader given");
    const size_t faces = screenMesh.triangleCount();
    for (size_t i = 0; i < n; ++i)
        if (fb.triangle[i] >= 0 && size_t(fb.triangle[i]) >= faces)
            throw InputError("the G-buffer names triangle " + std::to_string(fb.triangle[i]) +
                             " at pixel (" + std::to_string(i % size_t(fb.width)) + ", " +
                             std::to_string(i / size_t(fb.width)) + "), the mesh has " +
                             std::to_string(faces) + " (is it the mesh the visibility drew?)");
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
