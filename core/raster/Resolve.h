// Supersampling's last step: N×N samples per pixel filtered into one pixel.
#pragma once

#include "core/Values.h"

#include <string>
#include <vector>

namespace rf {

enum class ResolveFilter {
    Box, ///< the mean of the pixel's N×N samples
    Tent ///< a tent of radius one pixel about the pixel centre, over the samples of the 3×3
         ///< pixels around it: weight (1 − |dx|)(1 − |dy|), dx, dy in pixels, normalized
};
template <> struct ChoiceNames<ResolveFilter> {
    static constexpr std::array<std::pair<ResolveFilter, std::string_view>, 2> values{
        {{ResolveFilter::Box, "box"}, {ResolveFilter::Tent, "tent"}}};
};

/// The framebuffer of `samples` (width·n × height·n, n samples per pixel along each axis at
/// the centres of an ordered n×n grid) resolved to width × height: colour filtered by `filter`
/// in double and rounded to float once (samples outside the framebuffer are left out of the
/// tent and the weights renormalized); overflow set when any sample of the pixel's own n×n
/// block overflowed. Depth and primitive id are those of one sample, the one at (n/2, n/2) in
/// the pixel's block (n odd: the centre sample; n even: the one right of and below the
/// centre), so the id plane stays one id per pixel. The G-buffer, which indexes samples, is
/// not carried over (shade before resolving). n = 1 copies. Rows run on
/// `threads` workers, the same bytes for any count. With SamplePattern::Rotated the tent's
/// distances are those of the rotated sample positions (sampleOffset); the box and the sample
/// kept for depth and id are the same for both patterns. Throws InputError when n < 1 or the
/// size is not a multiple of n.
Framebuffer resolveSamples(const Framebuffer& samples, int n, ResolveFilter filter, int threads = 1,
                           SamplePattern pattern = SamplePattern::Ordered);

/// What every resolve checks first, its messages starting with `what`: InputError when n < 1 or
/// the size is not a multiple of n (checkSampleGrid), or when a plane's length is not the
/// framebuffer's (checkSamplePlanes; the G-buffer only when there is one).
void checkSampleGrid(const Framebuffer& samples, int n, const std::string& what);
void checkSamplePlanes(const Framebuffer& samples, const std::string& what);

/// The width/n × height/n framebuffer a resolve fills, its colour, depth, id and overflow
/// planes sized.
Framebuffer resolvedFramebuffer(const Framebuffer& samples, int n);

/// The tent's weight along one axis of sample k (0 … 3n − 1) of the three pixels around a
/// pixel, at (k + ½)/n − 1.5 pixels from its centre: max(0, 1 − |d|).
std::vector<double> tentWeights(int n);

} // namespace rf
