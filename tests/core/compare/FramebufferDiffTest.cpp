// Error measures between framebuffers, against counts computed by hand.
#include "core/compare/FramebufferDiff.h"

#include "core/Error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rf {
namespace {

TEST(FramebufferDiff, IdenticalBuffersHaveNoError) {
    Framebuffer a(4, 3, Vec3f(0.2f));
    a.primId[5] = 7;
    a.depth[5] = 0.5;
    FramebufferDiff d = diffFramebuffers(a, a);
    EXPECT_EQ(d.pixels, 12u);
    EXPECT_EQ(d.idMismatches, 0u);
    EXPECT_EQ(d.coverageXor, 0u);
    EXPECT_EQ(d.colorMaxError, 0.0);
    EXPECT_TRUE(std::isinf(d.psnr));
    EXPECT_EQ(d.depthCompared, 1u);
    EXPECT_EQ(d.depthMaxError, 0.0);
}

TEST(FramebufferDiff, CountsMismatchesAndErrors) {
    Framebuffer a(2, 2), b(2, 2);
    a.primId = {1, 2, -1, 3};
    b.primId = {1, 5, 4, -1};
    a.depth = {0.5, 0.5, 1, 0.25};
    b.depth = {0.75, 0.5, 0.1, 1};
    b.color[0] = Vec3f(0.5f, 0, 0); // one channel off by 0.5
    FramebufferDiff d = diffFramebuffers(a, b);
    EXPECT_EQ(d.idMismatches, 3u); // pixels 1, 2, 3
    EXPECT_EQ(d.coverageXor, 2u);  // pixels 2 and 3
    EXPECT_EQ(d.coverageDelta, 0); // one gained, one lost
    EXPECT_DOUBLE_EQ(d.colorMaxError, 0.5);
    EXPECT_DOUBLE_EQ(d.colorMeanError, 0.5 / 12);
    EXPECT_DOUBLE_EQ(d.psnr, 10 * std::log10(12 / 0.25)); // MSE = 0.25 / 12
    EXPECT_EQ(d.depthCompared, 2u);                       // pixels 0 and 1
    EXPECT_DOUBLE_EQ(d.depthMaxError, 0.25);
    EXPECT_DOUBLE_EQ(d.depthMeanError, 0.125);
    EXPECT_DOUBLE_EQ(d.idMismatchPercent(), 75.0);
}

TEST(FramebufferDiff, DiffImageMarksDifferingPixelsRed) {
    Framebuffer a(2, 1, Vec3f(1.0f)), b(2, 1, Vec3f(1.0f));
    b.primId[1] = 9;
    Image image = diffImage(a, b, DiffPlane::PrimitiveId);
    EXPECT_EQ((std::vector<uint8_t>(image.rgba.begin(), image.rgba.end())),
              (std::vector<uint8_t>{64, 64, 64, 255, 255, 0, 0, 255}));
    // The colour and depth planes agree: nothing is red in their images.
    for (DiffPlane plane : {DiffPlane::Color, DiffPlane::Depth})
        EXPECT_EQ((std::vector<uint8_t>(diffImage(a, b, plane).rgba)),
                  (std::vector<uint8_t>{64, 64, 64, 255, 64, 64, 64, 255}))
            << diffPlaneName(plane);
}

TEST(FramebufferDiff, ColourDiffersWhenThePngValueDoes) {
    // 0.5 is written as round(127.5) = 128; 0.5 + 1e-4 still is: equal as 8-bit, unequal as
    // float. 0.503 is 128.265 → 128 too; 0.504 is 128.52 → 129: one level off.
    Framebuffer a(4, 1, Vec3f(0.5f)), b(4, 1, Vec3f(0.5f));
    b.color[1] = Vec3f(0.5f + 1e-4f, 0.5f, 0.5f);
    b.color[2] = Vec3f(0.5f, 0.503f, 0.5f);
    b.color[3] = Vec3f(0.5f, 0.5f, 0.504f);
    for (size_t i = 0; i < 4; ++i) {
        a.primId[i] = b.primId[i] = int32_t(i);
        a.depth[i] = b.depth[i] = 0.5;
    }
    b.depth[0] = 0.5 + 1e-9;
    FramebufferDiff d = diffFramebuffers(a, b);
    EXPECT_EQ(d.colorDiffPixels, 1u); // pixel 3 only
    EXPECT_EQ(d.depthDiffPixels, 1u); // pixel 0: any depth difference by default
    EXPECT_GT(d.colorMaxError, 0.0);
    // Thresholds: one 8-bit level and 1e-6 in depth count as equal.
    FramebufferDiff loose = diffFramebuffers(a, b, DiffThresholds{1, 1e-6});
    EXPECT_EQ(loose.colorDiffPixels, 0u);
    EXPECT_EQ(loose.depthDiffPixels, 0u);
    Image image = diffImage(a, b, DiffPlane::Color);
    EXPECT_EQ(image.rgba[3 * 4 + 0], 255); // pixel 3 red
    EXPECT_EQ(image.rgba[1 * 4 + 0], 32);  // pixel 1 dimmed: 0.25 · 0.5 · 255 = 31.9
}

TEST(FramebufferDiff, DifferentSizesAreRefused) {
    EXPECT_THROW(diffFramebuffers(Framebuffer(2, 2), Framebuffer(2, 3)), InputError);
}

} // namespace
} // namespace rf
