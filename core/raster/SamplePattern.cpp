// samples in screen space → the N×N samples of each pixel where the sample pattern puts them:
// the rotated grid drawn by the z-buffer as N² passes over dyadically shifted meshes.
#include "core/raster/SamplePattern.h"

#include "core/Error.h"
#include "core/Parallel.h"

#include <string>
#include <vector>

namespace rf {

Vec2 sampleOffset(SamplePattern pattern, int n, int i, int j) {
    if (pattern == SamplePattern::Ordered)
        return Vec2((i + 0.5) / n, (j + 0.5) / n);
    const double n2 = double(n) * double(n);
    return Vec2((double(i) * n + j + 0.5) / n2, (double(j) * n + (n - 1 - i) + 0.5) / n2);
}

void renderZBufferSamples(const Mesh& sampleMesh, Framebuffer& fb, int n, SamplePattern pattern,
                          const ZBufferSettings& settings, const SurfaceShading& shading,
                          ZBufferCounters& counters, SamplePassCounters* passes) {
    if (n < 1)
        throw InputError("samples per axis must be ≥ 1, got " + std::to_string(n));
    if (pattern == SamplePattern::Ordered || n == 1) {
        renderZBuffer(sampleMesh, fb, settings, shading, counters);
        if (passes)
            passes->passes = 1;
        return;
    }
    int k = 0;
    while ((1 << k) < n)
        ++k;
    if ((1 << k) != n)
        throw InputError("the rotated sample grid needs a power of two samples per axis, got " +
                         std::to_string(n));
    if (settings.raster.subpixelBits + k > 16)
        throw InputError("the rotated sample grid of " + std::to_string(n) + "x" +
                         std::to_string(n) + " samples draws with subpixel_bits + " +
                         std::to_string(k) + ", at most 16: subpixel_bits must be ≤ " +
                         std::to_string(16 - k) + ", got " +
                         std::to_string(settings.raster.subpixelBits));
    if (settings.raster.scissor)
        throw InputError("the rotated sample grid draws no scissor rectangle");
    if (!settings.planes.all())
        throw InputError("the rotated sample grid writes every plane of the framebuffer");
    if (fb.width % n != 0 || fb.height % n != 0 || fb.width <= 0 || fb.height <= 0)
        throw InputError("a framebuffer of " + std::to_string(fb.width) + "x" +
                         std::to_string(fb.height) + " samples is not " + std::to_string(n) + "x" +
                         std::to_string(n) + " samples per pixel");
    const int w = fb.width / n, h = fb.height / n;
    const size_t count = size_t(fb.width) * size_t(fb.height);
    ZBufferSettings pass = settings;
    pass.raster.subpixelBits = settings.raster.subpixelBits + k;
    const Vec3f background = settings.clearTo.value_or(Vec3f(0.0f));
    if (!settings.clearTo) { // start from fb as renderZBuffer would: every sample's own pass
        if (fb.color.size() != count || fb.depth.size() != count || fb.primId.size() != count)
            throw InputError("the framebuffer's planes do not match its size");
    }
    fb.color.resize(count);
    fb.depth.resize(count);
    fb.primId.resize(count);
    fb.overflow.resize(count, 0);
    if (settings.gbuffer)
        fb.triangle.assign(count, -1);
    else
        fb.triangle.clear();
    counters = ZBufferCounters{};
    Mesh shifted = sampleMesh;  // shares every array but the positions
    const double inv = 1.0 / n; // exact: n = 2^k
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            // Pixel centres (x + ½, y + ½) on the samples (x, y) + offset: p/n + ½ − offset,
            // a multiple of 2^-(2k+1) ≤ 2^-(bits+k) pixels, so snapping commutes with it.
            const Vec2 o = sampleOffset(pattern, n, i, j);
            const double dx = 0.5 - o.x, dy = 0.5 - o.y;
            std::vector<Vec4> positions(sampleMesh.positions.begin(), sampleMesh.positions.end());
            for (Vec4& p : positions) {
                p.x = p.x * inv + dx;
                p.y = p.y * inv + dy;
            }
            shifted.positions = std::move(positions);
            Framebuffer one(w, h, background);
            if (!settings.clearTo) // the samples (i, j) of fb as they are
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const size_t s = fb.index(x * n + i, y * n + j), q = one.index(x, y);
                        one.color[q] = fb.color[s];
                        one.depth[q] = fb.depth[s];
                        one.primId[q] = fb.primId[s];
                        one.overflow[q] = fb.overflow[s];
                    }
            ZBufferCounters c;
            renderZBuffer(shifted, one, pass, shading, c);
            counters += c;
            parallelFor(
                size_t(h), settings.threads,
                [&](size_t begin, size_t end) {
                    for (size_t y = begin; y < end; ++y)
                        for (int x = 0; x < w; ++x) {
                            const size_t s = fb.index(x * n + i, int(y) * n + j),
                                         q = one.index(x, int(y));
                            fb.color[s] = one.color[q];
                            fb.depth[s] = one.depth[q];
                            fb.primId[s] = one.primId[q];
                            fb.overflow[s] = one.overflow[q];
                            if (settings.gbuffer)
                                fb.triangle[s] = one.triangle[q];
                        }
                },
                64); // rows per chunk
        }
    fb.gbufferSubpixelBits = settings.raster.subpixelBits;
    fb.gbufferPerspective = settings.raster.perspectiveCorrect;
    if (passes)
        passes->passes = n * n;
}

} // namespace rf
