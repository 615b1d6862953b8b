// screen → bands: splits a pixel rectangle into horizontal bands and runs them on worker
// threads, each band owned by exactly one worker.
#pragma once

#include "core/raster/Triangle.h"

#include <functional>
#include <vector>

namespace rf {

/// Rows of `rect` cut into consecutive bands of `rowsPerBand` rows (the last may be shorter);
/// every row of the rect is in exactly one band. Empty rect → no bands.
std::vector<PixelRect> horizontalBands(const PixelRect& rect, int rowsPerBand);

/// Runs work(bandIndex) for every band index in [0, bandCount) on up to `threads` workers of
/// the persistent pool (runOnWorkers; 1: on the calling thread), handing out bands in order as
/// workers become free. The first
/// exception a band throws (lowest band index) is rethrown on the calling thread after all
/// workers stop; bands not yet started are skipped once one has failed.
void runBands(size_t bandCount, int threads, const std::function<void(size_t)>& work);

} // namespace rf
