// Texture mapping after visibility: a mip chain, filtered lookups, wrap modes, level of detail.
#pragma once

#include "core/Choices.h"
#include "core/Values.h"
#include "core/shade/Deferred.h"

#include <cstdint>
#include <span>
#include <vector>

namespace rf {

enum class TextureFilter {
    Nearest,   ///< the texel under the point, at full resolution
    Bilinear,  ///< the four texels around it, weighted by distance, at full resolution
    Trilinear, ///< bilinear in the two mip levels around the level of detail, blended
    /// trilinear lookups spread along the footprint's longer axis, at the level of its shorter
    /// one (see sampleAnisotropic)
    Anisotropic
};
template <> struct ChoiceNames<TextureFilter> {
    static constexpr std::array<std::pair<TextureFilter, std::string_view>, 4> values{
        {{TextureFilter::Nearest, "nearest"},
         {TextureFilter::Bilinear, "bilinear"},
         {TextureFilter::Trilinear, "trilinear"},
         {TextureFilter::Anisotropic, "anisotropic"}}};
};

enum class TextureWrap {
    Repeat, ///< u + k for every integer k is the same point
    Clamp,  ///< outside [0, 1] the edge texels
    Mirror  ///< every other repeat flipped, so the edges meet
};
template <> struct ChoiceNames<TextureWrap> {
    static constexpr std::array<std::pair<TextureWrap, std::string_view>, 3> values{
        {{TextureWrap::Repeat, "repeat"},
         {TextureWrap::Clamp, "clamp"},
         {TextureWrap::Mirror, "mirror"}}};
};

/// Level 0 is the image (RGB in [0, 1], linear: byte / 255, row 0 at the top = v 1, as OBJ and
/// GL put v up); level k + 1 halves level k's width and height (rounded down, at least 1),
/// each texel the mean of the 2 × 2 (or fewer, at an odd edge) texels under it.
struct MipChain {
    struct Level {
        int width = 0, height = 0;
        std::vector<Vec3f> texels; ///< row-major, row 0 at v = 1
    };
    std::vector<Level> levels;
};

/// The chain of `image` down to 1 × 1. Throws InputError for an empty image.
MipChain buildMipChain(const Image& image);

/// The coordinate `t` (in texels of a level `size` texels long) wrapped into [0, size).
double wrapTexel(double t, int size, TextureWrap wrap);

/// The level of detail of a pixel's footprint: log2 of the longer of the two screen-space
/// derivatives of (u, v) per pixel, measured in texels of level 0 (width·du, height·dv); 0
/// where a pixel spans one texel, negative where it spans less (magnification).
double levelOfDetail(const Vec2& dUVdx, const Vec2& dUVdy, int width, int height);

/// The colour at (u, v) (u right, v up, [0, 1] across the image) filtered with `filter` at
/// level of detail `lod` (nearest and bilinear read level 0 whatever lod is; trilinear blends
/// the levels floor(lod) and floor(lod) + 1, lod clamped to the chain).
Vec3 sampleTexture(const MipChain& chain, Vec2 uv, double lod, TextureFilter filter,
                   TextureWrap wrap);

/// Anisotropic filtering of a pixel whose footprint in the texture is spanned by dUVdx and
/// dUVdy (the (u, v) steps of one pixel right and one down): with a and b the longer and the
/// shorter of the two in level-0 texels, N = min(⌈a / b⌉, maxAnisotropy) trilinear lookups at
/// level of detail log2(a / N), at uv + ((i + ½)/N − ½)·d for i < N, d the longer step; their
/// mean. A round footprint (a = b) takes one lookup at log2(a): trilinear's, bit for bit. The
/// footprint of a pixel at a grazing angle is long and thin: trilinear reads the level of its
/// long side and blurs across the short one, this reads the short side's level N times.
Vec3 sampleAnisotropic(const MipChain& chain, Vec2 uv, Vec2 dUVdx, Vec2 dUVdy, int maxAnisotropy,
                       TextureWrap wrap);

struct TextureOptions {
    TextureFilter filter = TextureFilter::Trilinear;
    int maxAnisotropy = 16; ///< the most lookups of the anisotropic filter
    TextureWrap wrap = TextureWrap::Repeat;
    bool modulate = true;    ///< the lit colour times the texel; false: the texel alone
    bool perspective = true; ///< (u, v) interpolated with 1/w; false: screen-linear (affine)
};

/// Textures every pixel of `fb`'s G-buffer (see shadeGBuffer) with `chain` at the texture
/// coordinates of `screenMesh` (the mesh the visibility drew), interpolated with the weights
/// of pixelWeights, once per pixel. The level of detail comes from the (u, v) of the same
/// triangle one pixel right and one down (its plane extends past its edges): forward
/// differences of the exact interpolation, the screen-space gradient. Modulate multiplies
/// the colour fb holds. Throws InputError when the mesh has no texture coordinates per vertex.
void textureGBuffer(Framebuffer& fb, const Mesh& screenMesh, const MipChain& chain,
                    const TextureOptions& options, int threads, DeferredCounters& counters);

/// The same with a texture per material: the pixels of a triangle of material k (the mesh's
/// faceMaterials, 0 without them) with chainOfMaterial[k], where that is not null; the pixels
/// of a material without one (null, or past the span's end) keep their colour. Texture
/// coordinates are needed all the same.
void textureGBuffer(Framebuffer& fb, const Mesh& screenMesh,
                    std::span<const MipChain* const> chainOfMaterial, const TextureOptions& options,
                    int threads, DeferredCounters& counters);

} // namespace rf
