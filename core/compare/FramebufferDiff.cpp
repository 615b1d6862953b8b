#include "core/compare/FramebufferDiff.h"

#include "core/Error.h"
#include "core/io/Png.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rf {

namespace {
void checkSizes(const Framebuffer& a, const Framebuffer& b) {
    if (a.width != b.width || a.height != b.height)
        throw InputError("framebuffers differ in size: " + std::to_string(a.width) + "x" +
                         std::to_string(a.height) + " and " + std::to_string(b.width) + "x" +
                         std::to_string(b.height));
    for (const Framebuffer* fb : {&a, &b})
        if (fb->depth.size() != fb->color.size() || fb->primId.size() != fb->color.size())
            throw InputError("a framebuffer without its depth and primitive-id planes cannot be "
                             "compared (its visibility left out the planes nothing read)");
}

bool colorDiffers(const Vec3f& a, const Vec3f& b, const DiffThresholds& t) {
    for (int c = 0; c < 3; ++c)
        if (std::abs(int(colorByte(a[c])) - int(colorByte(b[c]))) > t.colorLevels)
            return true;
    return false;
}

bool depthDiffers(const Framebuffer& a, const Framebuffer& b, size_t i, const DiffThresholds& t) {
    return a.primId[i] >= 0 && b.primId[i] >= 0 && std::abs(a.depth[i] - b.depth[i]) > t.depth;
}
} // namespace

const char* diffPlaneName(DiffPlane plane) {
    switch (plane) {
    case DiffPlane::Color: return "color";
    case DiffPlane::Depth: return "depth";
    case DiffPlane::PrimitiveId: return "id";
    }
    return "?";
}

FramebufferDiff diffFramebuffers(const Framebuffer& reference, const Framebuffer& variant,
                                 const DiffThresholds& thresholds) {
    checkSizes(reference, variant);
    FramebufferDiff d;
    d.pixels = reference.color.size();
    double squared = 0, absolute = 0, depthSum = 0;
    for (size_t i = 0; i < d.pixels; ++i) {
        bool inRef = reference.primId[i] >= 0, inVar = variant.primId[i] >= 0;
        d.idMismatches += reference.primId[i] != variant.primId[i];
        d.coverageXor += inRef != inVar;
        d.coverageDelta += int64_t(inVar) - int64_t(inRef);
        for (int c = 0; c < 3; ++c) {
            double e = std::abs(double(reference.color[i][c]) - double(variant.color[i][c]));
            d.colorMaxError = std::max(d.colorMaxError, e);
            absolute += e;
            squared += e * e;
        }
        d.colorDiffPixels += colorDiffers(reference.color[i], variant.color[i], thresholds);
        d.depthDiffPixels += depthDiffers(reference, variant, i, thresholds);
        if (inRef && inVar) {
            double e = std::abs(reference.depth[i] - variant.depth[i]);
            d.depthMaxError = std::max(d.depthMaxError, e);
            depthSum += e;
            ++d.depthCompared;
        }
    }
    double channels = 3.0 * double(std::max<uint64_t>(d.pixels, 1));
    d.colorMeanError = absolute / channels;
    // PSNR = 10·log10(peak² / MSE) with peak 1.
    double mse = squared / channels;
    d.psnr = mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
    d.depthMeanError = d.depthCompared ? depthSum / double(d.depthCompared) : 0.0;
    return d;
}

Image diffImage(const Framebuffer& reference, const Framebuffer& variant, DiffPlane plane,
                const DiffThresholds& thresholds) {
    checkSizes(reference, variant);
    Image image;
    image.width = reference.width;
    image.height = reference.height;
    image.rgba.resize(reference.color.size() * 4);
    for (size_t i = 0; i < reference.color.size(); ++i) {
        const bool differs = plane == DiffPlane::Color
                                 ? colorDiffers(reference.color[i], variant.color[i], thresholds)
                             : plane == DiffPlane::Depth
                                 ? depthDiffers(reference, variant, i, thresholds)
                                 : reference.primId[i] != variant.primId[i];
        for (int c = 0; c < 3; ++c) {
            double grey = 0.25 * std::clamp(double(reference.color[i][c]), 0.0, 1.0);
            image.rgba[i * 4 + size_t(c)] =
                differs ? (c == 0 ? 255 : 0) : uint8_t(std::lround(grey * 255.0));
        }
        image.rgba[i * 4 + 3] = 255;
    }
    return image;
}

} // namespace rf
