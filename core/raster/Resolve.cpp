// Supersampling's last step: N×N samples per pixel filtered into one pixel.
#include "core/raster/Resolve.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/raster/SamplePattern.h"

#include <algorithm>
#include <string>
#include <vector>

namespace rf {

void checkSampleGrid(const Framebuffer& samples, int n, const std::string& what) {
    if (n < 1)
        throw InputError(what + ": samples per axis must be ≥ 1, got " + std::to_string(n));
    if (samples.width % n != 0 || samples.height % n != 0)
        throw InputError(what + ": a framebuffer of " + std::to_string(samples.width) + "x" +
                         std::to_string(samples.height) + " samples is not " + std::to_string(n) +
                         "x" + std::to_string(n) + " samples per pixel");
}

void checkSamplePlanes(const Framebuffer& samples, const std::string& what) {
    const size_t count = size_t(samples.width) * size_t(samples.height);
    if (samples.color.size() != count || samples.depth.size() != count ||
        samples.primId.size() != count || samples.overflow.size() != count ||
        (!samples.triangle.empty() && samples.triangle.size() != count))
        throw InputError(what + ": the framebuffer's planes do not match its size");
}

Framebuffer resolvedFramebuffer(const Framebuffer& samples, int n) {
    Framebuffer out;
    out.width = samples.width / n;
    out.height = samples.height / n;
    const size_t pixels = size_t(out.width) * size_t(out.height);
    out.color.resize(pixels);
    out.depth.resize(pixels);
    out.primId.resize(pixels);
    out.overflow.resize(pixels);
    return out;
}

std::vector<double> tentWeights(int n) {
    std::vector<double> tent(size_t(3 * n));
    for (int k = 0; k < 3 * n; ++k)
        tent[size_t(k)] = std::max(0.0, 1.0 - std::abs((k + 0.5) / n - 1.5));
    return tent;
}

Framebuffer resolveSamples(const Framebuffer& samples, int n, ResolveFilter filter, int threads,
                           SamplePattern pattern) {
    checkSampleGrid(samples, n, "resolve");
    checkSamplePlanes(samples, "resolve");
    if (n == 1)
        return samples;
    const int w = samples.width / n, h = samples.height / n;
    Framebuffer out = resolvedFramebuffer(samples, n);
    const std::vector<double> tent = tentWeights(n);
    // Rotated: sample (kx, ky) of the 3n × 3n around the pixel lies at pixel (kx/n − 1, ky/n
    // − 1) + its offset, so the weight is no product of one weight per index.
    const bool rotated = pattern == SamplePattern::Rotated && n > 1;
    std::vector<double> weight2(rotated ? size_t(9 * n * n) : 0);
    if (rotated)
        for (int ky = 0; ky < 3 * n; ++ky)
            for (int kx = 0; kx < 3 * n; ++kx) {
                const Vec2 o = sampleOffset(pattern, n, kx % n, ky % n);
                const double dx = (kx / n - 1) + o.x - 0.5, dy = (ky / n - 1) + o.y - 0.5;
                weight2[size_t(ky * 3 * n + kx)] =
                    std::max(0.0, 1.0 - std::abs(dx)) * std::max(0.0, 1.0 - std::abs(dy));
            }
    const size_t sw = size_t(samples.width);
    parallelFor(
        size_t(h), threads,
        [&](size_t begin, size_t end) {
            for (size_t y = begin; y < end; ++y)
                for (size_t x = 0; x < size_t(w); ++x) {
                    const size_t i = y * size_t(w) + x;
                    const size_t sx0 = x * size_t(n), sy0 = y * size_t(n);
                    Vec3 sum(0.0);
                    double weights = 0;
                    bool over = false;
                    for (size_t sy = sy0; sy < sy0 + size_t(n); ++sy)
                        for (size_t sx = sx0; sx < sx0 + size_t(n); ++sx)
                            over = over || samples.overflow[sy * sw + sx] != 0;
                    if (filter == ResolveFilter::Box) {
                        for (size_t sy = sy0; sy < sy0 + size_t(n); ++sy)
                            for (size_t sx = sx0; sx < sx0 + size_t(n); ++sx)
                                sum += Vec3(samples.color[sy * sw + sx]);
                        weights = double(n) * double(n);
                    } else if (rotated) {
                        for (int ky = 0; ky < 3 * n; ++ky) {
                            const long sy = long(sy0) - n + ky;
                            if (sy < 0 || sy >= samples.height)
                                continue;
                            for (int kx = 0; kx < 3 * n; ++kx) {
                                const long sx = long(sx0) - n + kx;
                                const double wgt = weight2[size_t(ky * 3 * n + kx)];
                                if (sx < 0 || sx >= samples.width || wgt == 0.0)
                                    continue;
                                sum += wgt * Vec3(samples.color[size_t(sy) * sw + size_t(sx)]);
                                weights += wgt;
                            }
                        }
                    } else {
                        for (int ky = 0; ky < 3 * n; ++ky) {
                            const long sy = long(sy0) - n + ky;
                            if (sy < 0 || sy >= samples.height || tent[size_t(ky)] == 0.0)
                                continue;
                            for (int kx = 0; kx < 3 * n; ++kx) {
                                const long sx = long(sx0) - n + kx;
                                if (sx < 0 || sx >= samples.width || tent[size_t(kx)] == 0.0)
                                    continue;
                                const double wgt = tent[size_t(ky)] * tent[size_t(kx)];
                                sum += wgt * Vec3(samples.color[size_t(sy) * sw + size_t(sx)]);
                                weights += wgt;
                            }
                        }
                    }
                    out.color[i] = Vec3f(sum / weights);
                    out.overflow[i] = over ? 1 : 0;
                    const size_t pick = (sy0 + size_t(n / 2)) * sw + sx0 + size_t(n / 2);
                    out.depth[i] = samples.depth[pick];
                    out.primId[i] = samples.primId[pick];
                }
        },
        8); // rows per chunk
    return out;
}

} // namespace rf
