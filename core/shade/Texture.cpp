// Texture mapping after visibility: a mip chain, filtered lookups, wrap modes, level of detail.
#include "core/shade/Texture.h"

#include "core/Error.h"
#include "core/raster/ZBuffer.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace rf {

MipChain buildMipChain(const Image& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
        throw InputError("texture: the image is empty or its size does not match its pixels");
    MipChain chain;
    MipChain::Level base;
    base.width = image.width;
    base.height = image.height;
    base.texels.resize(size_t(image.width) * size_t(image.height));
    for (size_t i = 0; i < base.texels.size(); ++i)
        base.texels[i] =
            Vec3f(float(image.rgba[4 * i]) / 255.0f, float(image.rgba[4 * i + 1]) / 255.0f,
                  float(image.rgba[4 * i + 2]) / 255.0f);
    chain.levels.push_back(std::move(base));
    while (chain.levels.back().width > 1 || chain.levels.back().height > 1) {
        const MipChain::Level& up = chain.levels.back();
        MipChain::Level down;
        down.width = std::max(1, up.width / 2);
        down.height = std::max(1, up.height / 2);
        down.texels.resize(size_t(down.width) * size_t(down.height));
        for (int y = 0; y < down.height; ++y)
            for (int x = 0; x < down.width; ++x) {
                Vec3 sum(0.0);
                int count = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const int sx = 2 * x + dx, sy = 2 * y + dy;
                        if (sx < up.width && sy < up.height) {
                            sum += Vec3(up.texels[size_t(sy) * size_t(up.width) + size_t(sx)]);
                            ++count;
                        }
                    }
                down.texels[size_t(y) * size_t(down.width) + size_t(x)] =
                    Vec3f(sum / double(count));
            }
        chain.levels.push_back(std::move(down));
    }
    return chain;
}

double wrapTexel(double t, int size, TextureWrap wrap) {
    const double n = double(size);
    switch (wrap) {
    case TextureWrap::Repeat: {
        // t / n, as a product where 1/n is exact (n a power of two: the same double).
        const double q = (size & (size - 1)) == 0 ? t * (1.0 / n) : t / n;
        const double r = t - n * std::floor(q);
        return r >= n ? 0.0 : r; // t just below a multiple of n rounds up to n
    }
    case TextureWrap::Clamp: return std::clamp(t, 0.0, std::nextafter(n, 0.0));
    case TextureWrap::Mirror: {
        double r = t - 2 * n * std::floor(t / (2 * n)); // [0, 2n)
        if (r >= 2 * n)
            r = 0.0;
        if (r < n)
            return r;
        const double back = 2 * n - r; // (0, n]
        return back >= n ? std::nextafter(n, 0.0) : back;
    }
    }
    return 0.0;
}

double levelOfDetail(const Vec2& dUVdx, const Vec2& dUVdy, int width, int height) {
    const double ax = std::hypot(dUVdx.x * width, dUVdx.y * height);
    const double ay = std::hypot(dUVdy.x * width, dUVdy.y * height);
    const double rho = std::max(ax, ay);
    return rho > 0.0 ? std::log2(rho) : -1e9;
}

namespace {

Vec3 texel(const MipChain::Level& level, int x, int y) {
    return Vec3(level.texels[size_t(y) * size_t(level.width) + size_t(x)]);
}

// Texel coordinates of (u, v) in a level: x from the left, y from the top row, texel centres
// at k + ½.
Vec2 texelCoords(const MipChain::Level& level, Vec2 uv) {
    return Vec2(uv.x * level.width, (1.0 - uv.y) * level.height);
}

// The texel column (or row) of coordinate t in a level `size` texels long: the floor of
// wrapTexel(t). Repeating a power-of-two size with 0 ≤ t < 2⁵² it is floor(t) mod size, taken
// on the integer: there t − size·floor(t / size) is exact in double (t / size is, and the
// difference by Sterbenz's lemma), so both give the same texel. A negative t goes through
// wrapTexel, whose t + k·size rounds (to size itself, read as 0, for t just below 0).
int wrapIndex(double t, int size, TextureWrap wrap) {
    if (wrap == TextureWrap::Repeat && (size & (size - 1)) == 0 && t >= 0.0 && t < 0x1p52)
        return int(int64_t(std::floor(t)) & int64_t(size - 1));
    return std::min(size - 1, int(wrapTexel(t, size, wrap)));
}

Vec3 nearest(const MipChain::Level& level, Vec2 uv, TextureWrap wrap) {
    const Vec2 t = texelCoords(level, uv);
    return texel(level, wrapIndex(t.x, level.width, wrap), wrapIndex(t.y, level.height, wrap));
}

Vec3 bilinear(const MipChain::Level& level, Vec2 uv, TextureWrap wrap) {
    const Vec2 t = texelCoords(level, uv) - 0.5; // between the centres
    const double fx = std::floor(t.x), fy = std::floor(t.y);
    const double ax = t.x - fx, ay = t.y - fy;
    // The two columns and two rows of the four texels, each wrapped once.
    const int x0 = wrapIndex(fx + 0.5, level.width, wrap);
    const int x1 = wrapIndex(fx + 1 + 0.5, level.width, wrap);
    const int y0 = wrapIndex(fy + 0.5, level.height, wrap);
    const int y1 = wrapIndex(fy + 1 + 0.5, level.height, wrap);
    return (1 - ay) * ((1 - ax) * texel(level, x0, y0) + ax * texel(level, x1, y0)) +
           ay * ((1 - ax) * texel(level, x0, y1) + ax * texel(level, x1, y1));
}

} // namespace

Vec3 sampleTexture(const MipChain& chain, Vec2 uv, double lod, TextureFilter filter,
                   TextureWrap wrap) {
    if (chain.levels.empty())
        return Vec3(1.0);
    switch (filter) {
    case TextureFilter::Nearest: return nearest(chain.levels[0], uv, wrap);
    case TextureFilter::Bilinear: return bilinear(chain.levels[0], uv, wrap);
    case TextureFilter::Anisotropic: // without a footprint: trilinear at lod
    case TextureFilter::Trilinear: {
        const double top = double(chain.levels.size() - 1);
        const double l = std::clamp(lod, 0.0, top);
        const int l0 = int(std::floor(l));
        const double f = l - l0;
        const Vec3 a = bilinear(chain.levels[size_t(l0)], uv, wrap);
        if (f == 0.0 || l0 + 1 > int(top))
            return a;
        return (1 - f) * a + f * bilinear(chain.levels[size_t(l0 + 1)], uv, wrap);
    }
    }
    return Vec3(1.0);
}

Vec3 sampleAnisotropic(const MipChain& chain, Vec2 uv, Vec2 dUVdx, Vec2 dUVdy, int maxAnisotropy,
                       TextureWrap wrap) {
    if (chain.levels.empty())
        return Vec3(1.0);
    const double w = chain.levels[0].width, h = chain.levels[0].height;
    const double ax = std::hypot(dUVdx.x * w, dUVdx.y * h);
    const double ay = std::hypot(dUVdy.x * w, dUVdy.y * h);
    const double major = std::max(ax, ay), minor = std::min(ax, ay);
    if (!(major > 0.0)) // magnified without bound (or a degenerate footprint): one lookup
        return sampleTexture(chain, uv, -1e9, TextureFilter::Trilinear, wrap);
    const int cap = std::max(1, maxAnisotropy);
    const int n = minor > 0.0 ? int(std::min<double>(cap, std::ceil(major / minor))) : cap;
    const double lod = std::log2(n == 1 ? major : major / n);
    if (n == 1)
        return sampleTexture(chain, uv, lod, TextureFilter::Trilinear, wrap);
    const Vec2 axis = ax >= ay ? dUVdx : dUVdy;
    Vec3 sum(0.0);
    for (int i = 0; i < n; ++i)
        sum += sampleTexture(chain, uv + ((i + 0.5) / n - 0.5) * axis, lod,
                             TextureFilter::Trilinear, wrap);
    return sum / double(n);
}

void textureGBuffer(Framebuffer& fb, const Mesh& screenMesh, const MipChain& chain,
                    const TextureOptions& options, int threads, DeferredCounters& counters) {
    if (chain.levels.empty())
        throw InputError("texture: no image");
    std::vector<const MipChain*> chains(std::max<size_t>(1, screenMesh.materials.size()), &chain);
    textureGBuffer(fb, screenMesh, chains, options, threads, counters);
}

namespace {

/// Which textureGBuffer call a thread's cache belongs to (a mesh freed and another allocated
/// at its address must not find the old triangle's set-up).
std::atomic<uint64_t> weightsGeneration{0};

struct ThreadWeights {
    uint64_t generation = ~uint64_t(0);
    PixelWeightsCache cache;
};
thread_local ThreadWeights threadWeights;

} // namespace

void textureGBuffer(Framebuffer& fb, const Mesh& screenMesh,
                    std::span<const MipChain* const> chainOfMaterial, const TextureOptions& options,
                    int threads, DeferredCounters& counters) {
    const Mesh& m = screenMesh;
    if (m.texcoords.size() != m.vertexCount())
        throw InputError("the mesh has no texture coordinates (" +
                         std::to_string(m.texcoords.size()) + " for " +
                         std::to_string(m.vertexCount()) +
                         " vertices): read them from a mesh file (OBJ vt, PLY u v)");
    for (const MipChain* c : chainOfMaterial)
        if (c && c->levels.empty())
            throw InputError("texture: no image");
    const auto chainOf = [&](size_t face) -> const MipChain* {
        const size_t material = m.faceMaterials.empty() ? 0 : m.faceMaterials[face];
        return material < chainOfMaterial.size() ? chainOfMaterial[material] : nullptr;
    };
    const int bits = fb.gbufferSubpixelBits;
    const uint64_t call = ++weightsGeneration;
    const auto uvAt = [&m, &options, bits, call](size_t face, int x, int y) {
        double b[3];
        if (threadWeights.generation != call) {
            threadWeights.cache.reset();
            threadWeights.generation = call;
        }
        threadWeights.cache.at(m, face, x, y, bits, options.perspective, b);
        const uint32_t* v = &m.indices[3 * face];
        return b[0] * m.texcoords[v[0]] + b[1] * m.texcoords[v[1]] + b[2] * m.texcoords[v[2]];
    };
    const size_t width = size_t(std::max(0, fb.width));
    // Each pixel's call reads the colour and flag that fb holds for it before they are
    // replaced with what it returns; a material without a texture keeps them.
    shadeGBufferPixelsWith(
        fb, m,
        [&](size_t face, int x, int y, const double* weights, bool* over) {
            const size_t i = size_t(y) * width + size_t(x);
            *over = fb.overflow[i] != 0;
            const MipChain* chain = chainOf(face);
            if (!chain)
                return fb.color[i];
            // The pixel's own weights are the G-buffer's (pixelWeights with the visibility's
            // settings) when the texture interpolates as the visibility did.
            const uint32_t* v = &m.indices[3 * face];
            const Vec2 uv = options.perspective == fb.gbufferPerspective
                                ? weights[0] * m.texcoords[v[0]] + weights[1] * m.texcoords[v[1]] +
                                      weights[2] * m.texcoords[v[2]]
                                : uvAt(face, x, y);
            Vec3 t;
            if (options.filter == TextureFilter::Nearest ||
                options.filter == TextureFilter::Bilinear) {
                t = sampleTexture(*chain, uv, 0.0, options.filter, options.wrap); // level 0 only
            } else {
                const Vec2 dx = uvAt(face, x + 1, y) - uv, dy = uvAt(face, x, y + 1) - uv;
                t = options.filter == TextureFilter::Anisotropic
                        ? sampleAnisotropic(*chain, uv, dx, dy, options.maxAnisotropy, options.wrap)
                        : sampleTexture(*chain, uv,
                                        levelOfDetail(dx, dy, chain->levels[0].width,
                                                      chain->levels[0].height),
                                        options.filter, options.wrap);
            }
            return options.modulate ? Vec3f(Vec3(fb.color[i]) * t) : Vec3f(t);
        },
        threads, counters);
    uint64_t textured = 0;
    for (int32_t face : fb.triangle)
        textured += face >= 0 && chainOf(size_t(face)) ? 1 : 0;
    counters.textured = textured;
}

} // namespace rf
