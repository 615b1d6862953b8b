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
    shadeGBufferPixelsWith(
        fb, screenMesh,
        [&shade](size_t face, int, int, const double b[3], bool* over) {
            return shade(face, b[0], b[1], b[2], over);
        },
        threads, counters);
}

void checkGBuffer(const Framebuffer& fb, const Mesh& screenMesh) {
    const size_t n = size_t(std::max(0, fb.width)) * size_t(std::max(0, fb.height));
    if (fb.triangle.empty())
        throw InputError("the framebuffer has no G-buffer: set \"gbuffer\": true on the "
                         "visibility.zbuffer node that draws it");
    if (fb.triangle.size() != n || fb.color.size() != n || fb.overflow.size() != n)
        throw InputError("the G-buffer is " + std::to_string(fb.triangle.size()) +
                         " pixels, the framebuffer " + std::to_string(fb.width) + "x" +
                         std::to_string(fb.height));
    const size_t faces = screenMesh.triangleCount();
    for (size_t i = 0; i < n; ++i)
        if (fb.triangle[i] >= 0 && size_t(fb.triangle[i]) >= faces)
            throw InputError("the G-buffer names triangle " + std::to_string(fb.triangle[i]) +
                             " at pixel (" + std::to_string(i % size_t(fb.width)) + ", " +
                             std::to_string(i / size_t(fb.width)) + "), the mesh has " +
                             std::to_string(faces) + " (is it the mesh the visibility drew?)");
}

void shadeGBufferPixels(Framebuffer& fb, const Mesh& screenMesh, const PixelShader& shade,
                        int threads, DeferredCounters& counters) {
    if (!shade) {
        checkGBuffer(fb, screenMesh);
        throw InputError("deferred shading: no pixel shader given");
    }
    shadeGBufferPixelsWith(fb, screenMesh, shade, threads, counters);
}

} // namespace rf
