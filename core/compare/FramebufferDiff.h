// framebuffer × framebuffer → error measures: how far a variant's picture is from a reference.
#pragma once

#include "core/Values.h"

#include <cstdint>

namespace rf {

/// @brief Differences between two framebuffers of the same size. Colour errors are per
/// channel in [0, 1] units; PSNR is over all channels with peak 1 (infinite when equal).
/// Depth errors are over pixels covered in both.
struct FramebufferDiff {
    uint64_t pixels = 0;
    uint64_t idMismatches = 0;     ///< pixels whose primitive id differs (coverage included)
    uint64_t coverageXor = 0;      ///< pixels covered in exactly one of the two
    int64_t coverageDelta = 0;     ///< covered pixels of the variant minus the reference's
    double colorMaxError = 0;
    double colorMeanError = 0;     ///< mean absolute error per channel
    double psnr = 0;               ///< dB; +inf when the colours are identical
    uint64_t depthCompared = 0;
    double depthMaxError = 0;
    double depthMeanError = 0;
    double idMismatchPercent() const { return pixels ? 100.0 * double(idMismatches) / double(pixels) : 0; }
};

/// Compares `variant` with `reference`; different sizes are an InputError.
FramebufferDiff diffFramebuffers(const Framebuffer& reference, const Framebuffer& variant);

/// The reference image dimmed, with pixels whose id or colour differ in red.
Image diffImage(const Framebuffer& reference, const Framebuffer& variant);

} // namespace rf
