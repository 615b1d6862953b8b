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
    uint64_t idMismatches = 0; ///< pixels whose primitive id differs (coverage included)
    uint64_t coverageXor = 0;  ///< pixels covered in exactly one of the two
    int64_t coverageDelta = 0; ///< covered pixels of the variant minus the reference's
    double colorMaxError = 0;
    double colorMeanError = 0; ///< mean absolute error per channel
    double psnr = 0;           ///< dB; +inf when the colours are identical
    uint64_t depthCompared = 0;
    double depthMaxError = 0;
    double depthMeanError = 0;
    uint64_t colorDiffPixels = 0; ///< pixels whose colour differs beyond the threshold
    uint64_t depthDiffPixels = 0; ///< pixels covered in both whose depth differs beyond it
    double idMismatchPercent() const {
        return pixels ? 100.0 * double(idMismatches) / double(pixels) : 0;
    }
};

/// What counts as a difference for the pixel counts and diff images.
/// @brief Defaults: a colour differs when the 8-bit value a PNG stores differs in any channel
/// (round(255·c), as sink.image writes it); a depth differs by any amount; an id when unequal.
struct DiffThresholds {
    int colorLevels = 0; ///< 8-bit levels a channel may differ by and still count as equal
    double depth = 0.0;  ///< depth difference (in [0, 1]) still counted as equal
};

/// Compares `variant` with `reference`; different sizes are an InputError.
FramebufferDiff diffFramebuffers(const Framebuffer& reference, const Framebuffer& variant,
                                 const DiffThresholds& thresholds = {});

enum class DiffPlane { Color, Depth, PrimitiveId };
const char* diffPlaneName(DiffPlane plane); ///< "color", "depth", "id"

/// The reference's colour dimmed to a quarter, with the pixels that differ in `plane` beyond
/// the threshold in red (depth: only pixels covered in both; coverage changes show in id).
Image diffImage(const Framebuffer& reference, const Framebuffer& variant, DiffPlane plane,
                const DiffThresholds& thresholds = {});

} // namespace rf
