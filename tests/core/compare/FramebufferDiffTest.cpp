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
    EXPECT_EQ(d.idMismatches, 3u);   // pixels 1, 2, 3
    EXPECT_EQ(d.coverageXor, 2u);    // pixels 2 and 3
    EXPECT_EQ(d.coverageDelta, 0);   // one gained, one lost
    EXPECT_DOUBLE_EQ(d.colorMaxError, 0.5);
    EXPECT_DOUBLE_EQ(d.colorMeanError, 0.5 / 12);
    EXPECT_DOUBLE_EQ(d.psnr, 10 * std::log10(12 / 0.25)); // MSE = 0.25 / 12
    EXPECT_EQ(d.depthCompared, 2u);  // pixels 0 and 1
    EXPECT_DOUBLE_EQ(d.depthMaxError, 0.25);
    EXPECT_DOUBLE_EQ(d.depthMeanError, 0.125);
    EXPECT_DOUBLE_EQ(d.idMismatchPercent(), 75.0);
}

TEST(FramebufferDiff, DiffImageMarksDifferingPixelsRed) {
    Framebuffer a(2, 1, Vec3f(1.0f)), b(2, 1, Vec3f(1.0f));
    b.primId[1] = 9;
    Image image = diffImage(a, b);
    EXPECT_EQ((std::vector<uint8_t>(image.rgba.begin(), image.rgba.end())),
              (std::vector<uint8_t>{64, 64, 64, 255, 255, 0, 0, 255}));
}

TEST(FramebufferDiff, DifferentSizesAreRefused) {
    EXPECT_THROW(diffFramebuffers(Framebuffer(2, 2), Framebuffer(2, 3)), InputError);
}

} // namespace
} // namespace rf
