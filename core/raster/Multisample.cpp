// Multisampling's resolve: coverage from N×N samples per pixel, colour shaded once per pixel
// per triangle.
#include "core/raster/Multisample.h"

#include "core/Error.h"
#include "core/Parallel.h"

#include <algorithm>
#include <string>
#include <vector>

namespace rf {
namespace {

// One distinct triangle among the samples a pixel's filter weighs.
struct Group {
    int32_t triangle = -1;
    double weight = 0;          ///< Σ filter weights of its samples
    bool inOwnBlock = false;    ///< some of its samples are in the pixel's own n×n block
    int count = 0;              ///< its samples among those weighed
    int firstX = 0, firstY = 0; ///< its first sample in scan order
};

// The perspective-correct weights of triangle `face` for the pixel whose centre is at
// (cx, cy) samples, as resolveMultisamples documents; centroid(g, x, y) gives the centroid of
// its samples, asked for only at edge pixels.
template <class Centroid>
void groupWeights(const Mesh& mesh, const Group& g, double cx, double cy, int subpixelBits,
                  bool perspective, const Centroid& centroid, double b[3]) {
    const uint32_t* v = &mesh.indices[3 * size_t(g.triangle)];
    const Vec4 &p0 = mesh.positions[v[0]], &p1 = mesh.positions[v[1]], &p2 = mesh.positions[v[2]];
    UnsnappedWeights u;
    u.set(p0.x, p0.y, p1.x, p1.y, p2.x, p2.y);
    if (!u.usable()) { // no unsnapped area: the snapped triangle's weights at a sample it won
        pixelWeights(mesh, size_t(g.triangle), g.firstX, g.firstY, subpixelBits, perspective, b);
        return;
    }
    // λ_j at a point, as UnsnappedWeights::at does at a pixel centre.
    const auto at = [&u](double x, double y, double l[3]) {
        for (int j = 0; j < 3; ++j)
            l[j] = (u.ex[j] * (y - u.ya[j]) - u.ey[j] * (x - u.xa[j])) * u.invArea2;
    };
    double l[3];
    at(cx, cy, l);
    if (l[0] < 0 || l[1] < 0 || l[2] < 0) {
        // The centre is outside: the centroid of the triangle's samples, inside the snapped
        // triangle; clamping takes up the snapping's last fraction of a subpixel.
        double mx = 0, my = 0;
        centroid(g, mx, my);
        at(mx, my, l);
        l[0] = std::max(0.0, l[0]);
        l[1] = std::max(0.0, l[1]);
        l[2] = std::max(0.0, l[2]);
        const double sum = l[0] + l[1] + l[2]; // ≥ 1: the clamped λ summed to 1 before
        l[0] /= sum;
        l[1] /= sum;
        l[2] /= sum;
    }
    if (perspective) { // λ_i/w_i renormalized, as pixelWeights
        const double q0 = l[0] / p0.w, q1 = l[1] / p1.w, q2 = l[2] / p2.w;
        const double inv = 1.0 / (q0 + q1 + q2);
        l[0] = q0 * inv;
        l[1] = q1 * inv;
        l[2] = q2 * inv;
    }
    b[0] = l[0];
    b[1] = l[1];
    b[2] = l[2];
}

} // namespace

Framebuffer resolveMultisamples(const Framebuffer& samples, const Mesh& screenMesh, int n,
                                ResolveFilter filter, const FragmentShader& shade, int threads,
                                MultisampleCounters& counters) {
    checkSampleGrid(samples, n, "multisample resolve");
    const size_t count = size_t(samples.width) * size_t(samples.height);
    if (samples.triangle.empty())
        throw InputError("multisampling needs the G-buffer: set \"gbuffer\": true on the "
                         "visibility.zbuffer node that draws the samples");
    checkSamplePlanes(samples, "multisample resolve");
    if (!shade)
        throw InputError("multisample resolve: no fragment shader given");
    const size_t faces = screenMesh.triangleCount();
    for (size_t i = 0; i < count; ++i)
        if (samples.triangle[i] >= 0 && size_t(samples.triangle[i]) >= faces)
            throw InputError("the G-buffer names triangle " + std::to_string(samples.triangle[i]) +
                             " at sample (" + std::to_string(i % size_t(samples.width)) + ", " +
                             std::to_string(i / size_t(samples.width)) + "), the mesh has " +
                             std::to_string(faces) + " (is it the mesh the visibility drew?)");
    const int w = samples.width / n, h = samples.height / n;
    Framebuffer out = resolvedFramebuffer(samples, n);
    const std::vector<double> tent = tentWeights(n); // as resolveSamples
    const size_t sw = size_t(samples.width);
    const int bits = samples.gbufferSubpixelBits;
    const bool perspective = samples.gbufferPerspective;
    std::vector<MultisampleCounters> perRow(static_cast<size_t>(h));
    parallelFor(
        size_t(h), threads,
        [&](size_t begin, size_t end) {
            std::vector<Group> groups;
            for (size_t y = begin; y < end; ++y) {
                MultisampleCounters& c = perRow[y];
                for (size_t x = 0; x < size_t(w); ++x) {
                    const size_t i = y * size_t(w) + x;
                    const long sx0 = long(x) * n, sy0 = long(y) * n;
                    groups.clear();
                    Vec3 sum(0.0);
                    double weights = 0;
                    // The group of triangle t, added when new; `last` is the previous
                    // sample's, most often this one's.
                    size_t last = 0;
                    const auto groupOf = [&](int32_t t, long sx, long sy) -> Group& {
                        if (last < groups.size() && groups[last].triangle == t)
                            return groups[last];
                        last = 0;
                        while (last < groups.size() && groups[last].triangle != t)
                            ++last;
                        if (last == groups.size()) {
                            groups.push_back(Group{});
                            groups.back().triangle = t;
                            groups.back().firstX = int(sx);
                            groups.back().firstY = int(sy);
                        }
                        return groups[last];
                    };
                    // The samples weighed, the sample's filter weight on each.
                    const auto forWeighed = [&](const auto& visit) {
                        if (filter == ResolveFilter::Box) {
                            for (long sy = sy0; sy < sy0 + n; ++sy)
                                for (long sx = sx0; sx < sx0 + n; ++sx)
                                    visit(sx, sy, 1.0, true);
                            return;
                        }
                        for (int ky = 0; ky < 3 * n; ++ky) {
                            const long sy = sy0 - n + ky;
                            if (sy < 0 || sy >= samples.height || tent[size_t(ky)] == 0.0)
                                continue;
                            for (int kx = 0; kx < 3 * n; ++kx) {
                                const long sx = sx0 - n + kx;
                                if (sx < 0 || sx >= samples.width || tent[size_t(kx)] == 0.0)
                                    continue;
                                visit(sx, sy, tent[size_t(ky)] * tent[size_t(kx)],
                                      kx >= n && kx < 2 * n && ky >= n && ky < 2 * n);
                            }
                        }
                    };
                    // Box: weight 1 each, counted; the background's Σ 1 · colour, and with
                    // the groups' count · colour the same exact sum as resolveSamples'.
                    if (filter == ResolveFilter::Box) { // the same, in a tight loop
                        uint64_t covered = 0;
                        for (long sy = sy0; sy < sy0 + n; ++sy) {
                            const size_t row = size_t(sy) * sw;
                            for (long sx = sx0; sx < sx0 + n; ++sx) {
                                const int32_t t = samples.triangle[row + size_t(sx)];
                                if (t < 0) {
                                    sum += Vec3(samples.color[row + size_t(sx)]);
                                    continue;
                                }
                                ++covered;
                                ++groupOf(t, sx, sy).count;
                            }
                        }
                        for (Group& g : groups) {
                            g.weight = double(g.count);
                            g.inOwnBlock = true;
                        }
                        weights = double(n) * double(n);
                        c.samples += uint64_t(n) * uint64_t(n);
                        c.covered += covered;
                    } else
                        forWeighed([&](long sx, long sy, double wgt, bool own) {
                            const size_t s = size_t(sy) * sw + size_t(sx);
                            const int32_t t = samples.triangle[s];
                            weights += wgt;
                            if (own) {
                                ++c.samples;
                                c.covered += t >= 0 ? 1 : 0;
                            }
                            if (t < 0) {
                                sum += wgt * Vec3(samples.color[s]);
                                return;
                            }
                            Group& g = groupOf(t, sx, sy);
                            g.weight += wgt;
                            g.inOwnBlock = g.inOwnBlock || own;
                            ++g.count;
                        });
                    const auto centroid = [&](const Group& g, double& mx, double& my) {
                        double sumX = 0, sumY = 0;
                        forWeighed([&](long sx, long sy, double, bool) {
                            if (samples.triangle[size_t(sy) * sw + size_t(sx)] == g.triangle) {
                                sumX += double(sx) + 0.5;
                                sumY += double(sy) + 0.5;
                            }
                        });
                        mx = sumX / g.count;
                        my = sumY / g.count;
                    };
                    const double cx = (double(x) + 0.5) * n, cy = (double(y) + 0.5) * n;
                    bool over = false;
                    for (const Group& g : groups) {
                        double b[3];
                        groupWeights(screenMesh, g, cx, cy, bits, perspective, centroid, b);
                        bool gover = false;
                        const Vec3f colour = shade(size_t(g.triangle), b[0], b[1], b[2], &gover);
                        sum += g.weight * Vec3(colour);
                        over = over || (gover && g.inOwnBlock);
                        ++c.evaluations;
                    }
                    out.color[i] = Vec3f(sum / weights);
                    out.overflow[i] = over ? 1 : 0;
                    const size_t pick = size_t(sy0 + n / 2) * sw + size_t(sx0 + n / 2);
                    out.depth[i] = samples.depth[pick];
                    out.primId[i] = samples.primId[pick];
                }
            }
        },
        8); // rows per chunk
    counters = MultisampleCounters{};
    for (const MultisampleCounters& c : perRow) {
        counters.samples += c.samples;
        counters.covered += c.covered;
        counters.evaluations += c.evaluations;
    }
    return out;
}

} // namespace rf
