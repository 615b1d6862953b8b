#include "core/visibility/OrderedDraw.h"

#include "core/raster/Tiles.h"
#include "core/visibility/ScreenTriangles.h"

#include <algorithm>

namespace rf {

void drawInOrder(const Mesh& mesh, Framebuffer& fb, const std::vector<DrawItem>& items,
                 const std::vector<HalfPlane>& halfPlanes, const RasterSettings& raster,
                 int threads, const FragmentShader& shade, OrderedDrawCounters& counters) {
    counters = {};
    PixelRect rect = PixelRect::ofSize(fb.width, fb.height);
    if (raster.scissor)
        rect = rect.intersect(*raster.scissor);
    if (rect.empty() || items.empty())
        return;
    const size_t n = size_t(fb.width) * size_t(fb.height);
    std::vector<uint8_t> written(n, 0);
    const int bandCount = threads == 1 ? 1 : std::min(rect.height(), threads * 4);
    const int rows = (rect.height() + bandCount - 1) / bandCount;
    const std::vector<PixelRect> bands = horizontalBands(rect, rows);
    std::vector<OrderedDrawCounters> bandCounters(bands.size());
    runBands(bands.size(), threads, [&](size_t bi) {
        const PixelRect& band = bands[bi];
        OrderedDrawCounters& c = bandCounters[bi];
        for (const DrawItem& item : items) {
            const PixelRect r = item.bounds.intersect(band);
            if (r.empty())
                continue;
            Vec4 v[3];
            gatherTriangle(mesh, item.face, v);
            const TriangleSetup t = setupTriangle(v, raster);
            const int32_t id = primIdOf(mesh, item.face);
            const HalfPlane* hp = halfPlanes.data() + item.clipBegin;
            rasterTriangle(t, r, [&](int x, int y, double depth, double b0, double b1, double b2) {
                const double cx = x + 0.5, cy = y + 0.5;
                for (uint32_t k = 0; k < item.clipCount; ++k)
                    if (!hp[k].keeps(cx, cy))
                        return;
                ++c.fragments;
                if (!(depth >= 0.0 && depth <= 1.0)) {
                    ++c.depthClipped;
                    return;
                }
                const size_t i = fb.index(x, y);
                ++c.written;
                if (written[i])
                    ++c.overdraw;
                written[i] = 1;
                bool overflow = false;
                fb.color[i] = shade(item.face, b0, b1, b2, &overflow);
                fb.depth[i] = depth;
                fb.primId[i] = id;
                fb.overflow[i] = overflow ? 1 : 0;
            });
        }
    });
    for (const OrderedDrawCounters& c : bandCounters) {
        counters.fragments += c.fragments;
        counters.depthClipped += c.depthClipped;
        counters.written += c.written;
        counters.overdraw += c.overdraw;
    }
}

} // namespace rf
