// Texture mapping: the mip chain, wrap modes, level-of-detail selection at known scales, the
// filters at texel centres, and a checkerboard floor at a grazing angle against the checker
// integrated over each pixel: nearest and bilinear alias far away, trilinear does not.
#include "core/shade/Texture.h"

#include "core/Error.h"
#include "core/raster/ZBuffer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace rf {
namespace {

Image imageOf(int w, int h, const std::vector<uint8_t>& gray) {
    Image im;
    im.width = w;
    im.height = h;
    for (uint8_t g : gray)
        im.rgba.insert(im.rgba.end(), {g, g, g, 255});
    return im;
}

TEST(Texture, MipChainHalvesToOneTexelWithMeans) {
    const MipChain chain = buildMipChain(imageOf(4, 2, {0, 255, 255, 255, 0, 0, 255, 51}));
    ASSERT_EQ(chain.levels.size(), 3u);
    EXPECT_EQ(chain.levels[1].width, 2);
    EXPECT_EQ(chain.levels[1].height, 1);
    EXPECT_FLOAT_EQ(chain.levels[1].texels[0].x, float((0 + 1 + 0 + 0) / 4.0));
    EXPECT_FLOAT_EQ(chain.levels[1].texels[1].x, float((1 + 1 + 1 + 0.2) / 4.0));
    EXPECT_EQ(chain.levels[2].width, 1);
    EXPECT_NEAR(chain.levels[2].texels[0].x, (0.25 + 0.8) / 2, 1e-6);
    EXPECT_THROW(buildMipChain(Image{}), InputError);
}

TEST(Texture, WrapModes) {
    EXPECT_DOUBLE_EQ(wrapTexel(5.5, 4, TextureWrap::Repeat), 1.5);
    EXPECT_DOUBLE_EQ(wrapTexel(-0.5, 4, TextureWrap::Repeat), 3.5);
    EXPECT_DOUBLE_EQ(wrapTexel(-1.0, 4, TextureWrap::Clamp), 0.0);
    EXPECT_LT(wrapTexel(5.5, 4, TextureWrap::Clamp), 4.0);
    EXPECT_GT(wrapTexel(5.5, 4, TextureWrap::Clamp), 3.99);
    EXPECT_DOUBLE_EQ(wrapTexel(4.5, 4, TextureWrap::Mirror), 3.5); // the repeat flipped
    EXPECT_DOUBLE_EQ(wrapTexel(8.5, 4, TextureWrap::Mirror), 0.5); // then upright again
    EXPECT_DOUBLE_EQ(wrapTexel(-0.5, 4, TextureWrap::Mirror), 0.5);
    EXPECT_LT(wrapTexel(4.0, 4, TextureWrap::Mirror), 4.0);
}

TEST(Texture, NearestReadsTheTexelOfWrapTexel) {
    // Each texel of an 8 × 4 image (power-of-two sides: the repeat's integer path) and of a
    // 6 × 3 one holds its own index; a nearest lookup at texel coordinate t must read column
    // min(w − 1, ⌊wrapTexel(t)⌋) and row likewise, at integers, just beside them, far out and
    // below zero, for every wrap mode.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (auto [w, h] : {std::pair{8, 4}, std::pair{6, 3}}) {
        Image im;
        im.width = w;
        im.height = h;
        for (int i = 0; i < w * h; ++i)
            im.rgba.insert(im.rgba.end(), {uint8_t(i), 0, 0, 255});
        const MipChain chain = buildMipChain(im);
        std::vector<double> ts;
        for (double k = -2 * w; k <= 3 * w; ++k)
            for (double d : {-1e-12, 0.0, 1e-12, 0.5})
                ts.push_back(std::nextafter(k + d, k - 1));
        for (int i = 0; i < 2000; ++i)
            ts.push_back(u(rng) * (i % 2 ? 1e6 : double(w)));
        for (TextureWrap wrap : {TextureWrap::Repeat, TextureWrap::Clamp, TextureWrap::Mirror})
            for (double t : ts) {
                const Vec2 uv(t / w, 0.5);  // row ⌊h / 2⌋
                const double tx = uv.x * w; // the coordinate the lookup computes
                const int x = std::min(w - 1, int(wrapTexel(tx, w, wrap)));
                const int y = std::min(h - 1, int(wrapTexel(0.5 * h, h, wrap)));
                const Vec3 got = sampleTexture(chain, uv, 0.0, TextureFilter::Nearest, wrap);
                ASSERT_EQ(got.x, double(float(y * w + x) / 255.0f)) << w << " " << tx;
            }
    }
}

TEST(Texture, LevelOfDetailIsExactAtKnownScales) {
    // A 64-texel texture with u moving 4 texels per pixel: level 2; 1 texel: 0; 1/2: −1.
    EXPECT_DOUBLE_EQ(levelOfDetail(Vec2(4.0 / 64, 0), Vec2(0, 0), 64, 64), 2.0);
    EXPECT_DOUBLE_EQ(levelOfDetail(Vec2(0, 0), Vec2(0, -1.0 / 64), 64, 64), 0.0);
    EXPECT_DOUBLE_EQ(levelOfDetail(Vec2(0.5 / 64, 0), Vec2(0, 0.25 / 64), 64, 64), -1.0);
    // The longer derivative decides: 8 texels along v.
    EXPECT_DOUBLE_EQ(levelOfDetail(Vec2(1.0 / 64, 0), Vec2(0, 8.0 / 32), 64, 32), 3.0);
}

TEST(Texture, FiltersAtTexelCentresAndBetween) {
    // 2 × 2: top row 0, 255; bottom row 255, 0 (v up: the top row is v in [0.5, 1]).
    const MipChain chain = buildMipChain(imageOf(2, 2, {0, 255, 255, 0}));
    const auto gray = [&](Vec2 uv, TextureFilter f, double lod = 0.0) {
        return sampleTexture(chain, uv, lod, f, TextureWrap::Clamp).x;
    };
    EXPECT_DOUBLE_EQ(gray({0.25, 0.75}, TextureFilter::Nearest), 0.0);
    EXPECT_DOUBLE_EQ(gray({0.75, 0.75}, TextureFilter::Nearest), 1.0);
    EXPECT_DOUBLE_EQ(gray({0.25, 0.25}, TextureFilter::Bilinear), 1.0);  // a texel centre
    EXPECT_NEAR(gray({0.5, 0.75}, TextureFilter::Bilinear), 0.5, 1e-12); // halfway
    EXPECT_NEAR(gray({0.5, 0.5}, TextureFilter::Bilinear), 0.5, 1e-12);
    // Trilinear at level 1 is the 1 × 1 level's mean; at 0.5 halfway between the levels.
    EXPECT_NEAR(gray({0.25, 0.75}, TextureFilter::Trilinear, 1.0), 0.5, 1e-7);
    EXPECT_NEAR(gray({0.25, 0.75}, TextureFilter::Trilinear, 0.5), 0.25, 1e-7);
    EXPECT_NEAR(gray({0.25, 0.75}, TextureFilter::Trilinear, -3.0), 0.0, 1e-12); // clamped
}

// A floor y = −1 from z = −1.5 to −60 (x in [−12, 12]) seen from the origin looking down −z,
// 160 × 120 pixels, fovy 60°: 32 × 64 repeats of a 64 × 64 texture of 8 × 8 checks.
constexpr int kW = 160, kH = 120;
const double kF = 1.0 / std::tan(30.0 * std::acos(-1.0) / 180.0);
constexpr double kX0 = -12, kX1 = 12, kZ0 = -1.5, kZ1 = -60, kU = 32, kV = 64;

Vec4 screenOf(double x, double z) {
    const double w = -z, aspect = double(kW) / kH;
    const double xn = kF / aspect * x / w, yn = kF * -1.0 / w;
    return Vec4((xn + 1) / 2 * kW, (1 - yn) / 2 * kH, 1.0 - 1.0 / w, w);
}

// The checker (0 or 1) at (u, v), as the texture's texels hold it.
double checker(double u, double v) {
    const double tx = wrapTexel(u * 64, 64, TextureWrap::Repeat);
    const double ty = wrapTexel((1 - v) * 64, 64, TextureWrap::Repeat);
    return (int(tx / 8) + int(ty / 8)) % 2 ? 1.0 : 0.0;
}

// (u, v) of the floor point under screen point (sx, sy): the ray through it meets y = −1.
bool uvUnder(double sx, double sy, Vec2& uv) {
    const double aspect = double(kW) / kH;
    const double xn = sx / kW * 2 - 1, yn = 1 - sy / kH * 2;
    if (yn >= 0)
        return false;          // at or above the horizon
    const double w = kF / -yn; // −z where the ray meets y = −1
    const double x = xn * aspect * w / kF, z = -w;
    if (x < kX0 || x > kX1 || z > kZ0 || z < kZ1)
        return false;
    uv = Vec2((x - kX0) / (kX1 - kX0) * kU, (z - kZ0) / (kZ1 - kZ0) * kV);
    return true;
}

TEST(Texture, GrazingCheckerboardAliasesWithoutMipMapsAndConvergesWithThem) {
    std::vector<uint8_t> texels(64 * 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            texels[size_t(y * 64 + x)] = ((x / 8 + y / 8) % 2) ? 255 : 0;
    const MipChain chain = buildMipChain(imageOf(64, 64, texels));
    Mesh m;
    m.space = Space::Screen;
    m.positions = {screenOf(kX0, kZ0), screenOf(kX1, kZ0), screenOf(kX1, kZ1), screenOf(kX0, kZ1)};
    m.texcoords = {Vec2(0, 0), Vec2(kU, 0), Vec2(kU, kV), Vec2(0, kV)};
    m.indices = {0, 1, 2, 0, 2, 3};
    m.faceColors = {Vec3(1.0), Vec3(1.0)};
    ZBufferSettings s;
    s.gbuffer = true;
    Framebuffer drawn(kW, kH);
    ZBufferCounters c;
    renderZBuffer(m, drawn, s, defaultSurfaceShading(m), c);
    // The reference: the checker averaged over 16 × 16 points of each pixel (pixels wholly on
    // the floor only), near rows (bottom quarter) and far rows (the quarter below the horizon).
    std::vector<double> reference(size_t(kW * kH), -1.0);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            double sum = 0;
            bool whole = true;
            for (int j = 0; j < 16 && whole; ++j)
                for (int i = 0; i < 16 && whole; ++i) {
                    Vec2 uv;
                    whole = uvUnder(x + (i + 0.5) / 16, y + (j + 0.5) / 16, uv);
                    sum += whole ? checker(uv.x, uv.y) : 0.0;
                }
            if (whole)
                reference[size_t(y * kW + x)] = sum / 256;
        }
    const auto meanError = [&](TextureFilter filter, int rowLo, int rowHi) {
        Framebuffer fb = drawn;
        DeferredCounters counters;
        TextureOptions options;
        options.filter = filter;
        options.modulate = false;
        textureGBuffer(fb, m, chain, options, 1, counters);
        double sum = 0;
        int n = 0;
        for (int y = rowLo; y < rowHi; ++y)
            for (int x = 0; x < kW; ++x)
                if (const double r = reference[size_t(y * kW + x)]; r >= 0) {
                    sum += std::abs(double(fb.color[size_t(y * kW + x)].x) - r);
                    ++n;
                }
        EXPECT_GT(n, 500);
        return sum / n;
    };
    const int horizon = kH / 2; // the rows just below it are the farthest floor
    const double nearN = meanError(TextureFilter::Nearest, 3 * kH / 4, kH);
    const double farN = meanError(TextureFilter::Nearest, horizon + 2, horizon + 14);
    const double farB = meanError(TextureFilter::Bilinear, horizon + 2, horizon + 14);
    const double farT = meanError(TextureFilter::Trilinear, horizon + 2, horizon + 14);
    const double farA = meanError(TextureFilter::Anisotropic, horizon + 2, horizon + 14);
    // Between, where a pixel's footprint is long across the depth and short across the floor:
    // trilinear takes the long side's level and blurs the squares that are still resolved
    // across; anisotropic takes the short side's, several times along the long one.
    const int midLo = horizon + 20, midHi = horizon + 60;
    const double midT = meanError(TextureFilter::Trilinear, midLo, midHi);
    const double midA = meanError(TextureFilter::Anisotropic, midLo, midHi);
    // Near, a pixel spans few texels: every filter is close. Far, nearest picks one texel of
    // the dozens a pixel covers (about half wrong: error near ½); bilinear averages four
    // neighbours and aliases as much; trilinear reads the level whose texels are the pixel's
    // size, close to the average.
    EXPECT_LT(nearN, 0.2);
    EXPECT_GT(farN, 0.3);
    EXPECT_GT(farB, 0.25);
    EXPECT_LT(farT, 0.5 * farB);
    EXPECT_LT(farT, 0.5 * farN);
    EXPECT_LT(farT, 0.15);
    EXPECT_LT(farA, farT);
    EXPECT_LT(midA, 0.75 * midT);
    RecordProperty("errors", "near nearest " + std::to_string(nearN) + ", far nearest " +
                                 std::to_string(farN) + " bilinear " + std::to_string(farB) +
                                 " trilinear " + std::to_string(farT) + " anisotropic " +
                                 std::to_string(farA) + "; middle trilinear " +
                                 std::to_string(midT) + " anisotropic " + std::to_string(midA));
}

// A round footprint (the same length along x and y) is one trilinear lookup, bit for bit; a
// footprint four times as long as wide is four lookups at the level of its width, their mean.
TEST(Texture, AnisotropicIsTrilinearOnARoundFootprintAndAveragesAlongALongOne) {
    std::vector<uint8_t> texels(64 * 64);
    for (size_t i = 0; i < texels.size(); ++i)
        texels[i] = uint8_t((i * 37) % 251);
    const MipChain chain = buildMipChain(imageOf(64, 64, texels));
    const Vec2 uv(0.3, 0.6);
    for (double step : {1.0 / 64, 3.0 / 64, 0.3 / 64}) {
        const Vec2 dx(step, 0.0), dy(0.0, step);
        const double lod = levelOfDetail(dx, dy, 64, 64);
        const Vec3 tri =
            sampleTexture(chain, uv, lod, TextureFilter::Trilinear, TextureWrap::Repeat);
        EXPECT_EQ(sampleAnisotropic(chain, uv, dx, dy, 16, TextureWrap::Repeat), tri) << step;
    }
    const Vec2 dx(8.0 / 64, 0.0), dy(0.0, 2.0 / 64); // 8 texels by 2: four lookups at level 1
    Vec3 want(0.0);
    for (int i = 0; i < 4; ++i)
        want += sampleTexture(chain, uv + ((i + 0.5) / 4 - 0.5) * dx, 1.0, TextureFilter::Trilinear,
                              TextureWrap::Repeat);
    EXPECT_EQ(sampleAnisotropic(chain, uv, dx, dy, 16, TextureWrap::Repeat), want / 4.0);
    // Capped at 2 lookups: level log2(8 / 2) = 2.
    want =
        sampleTexture(chain, uv - 0.25 * dx, 2.0, TextureFilter::Trilinear, TextureWrap::Repeat) +
        sampleTexture(chain, uv + 0.25 * dx, 2.0, TextureFilter::Trilinear, TextureWrap::Repeat);
    EXPECT_EQ(sampleAnisotropic(chain, uv, dx, dy, 2, TextureWrap::Repeat), want / 2.0);
}

TEST(Texture, NoTextureCoordinatesIsABadInput) {
    Mesh m;
    m.space = Space::Screen;
    m.positions = {Vec4(1, 1, 0.5, 1), Vec4(9, 1, 0.5, 1), Vec4(1, 9, 0.5, 1)};
    m.indices = {0, 1, 2};
    ZBufferSettings s;
    s.gbuffer = true;
    Framebuffer fb(10, 10);
    ZBufferCounters c;
    renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    DeferredCounters counters;
    const MipChain chain = buildMipChain(imageOf(1, 1, {128}));
    EXPECT_THROW(textureGBuffer(fb, m, chain, TextureOptions{}, 1, counters), InputError);
}

} // namespace
} // namespace rf
