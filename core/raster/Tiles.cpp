#include "core/raster/Tiles.h"

#include "core/Parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>

namespace rf {

std::vector<PixelRect> horizontalBands(const PixelRect& rect, int rowsPerBand) {
    std::vector<PixelRect> bands;
    if (rect.empty())
        return bands;
    const int rows = std::max(1, rowsPerBand);
    for (int y = rect.y0; y < rect.y1; y += rows)
        bands.push_back(
            {rect.x0, y, rect.x1, int(std::min<long long>(rect.y1, (long long)y + rows))});
    return bands;
}

void runBands(size_t bandCount, int threads, const std::function<void(size_t)>& work) {
    const size_t workers = std::min<size_t>(size_t(std::max(1, threads)), bandCount);
    if (workers <= 1) {
        for (size_t i = 0; i < bandCount; ++i)
            work(i);
        return;
    }
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::vector<std::exception_ptr> errors(bandCount);
    auto loop = [&] {
        for (;;) {
            const size_t i = next.fetch_add(1);
            if (i >= bandCount || failed.load())
                return;
            try {
                work(i);
            } catch (...) {
                errors[i] = std::current_exception();
                failed.store(true);
            }
        }
    };
    runOnWorkers(int(workers), loop);
    for (auto& e : errors)
        if (e)
            std::rethrow_exception(e);
}

} // namespace rf
