// ordered triangles → framebuffer: draws mesh triangles in a given order with no depth test
// (each fragment overwrites the pixel), optionally restricted to 2-D half-planes; shared by the
// painter's algorithm and the BSP tree.
#pragma once

#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"

#include <cstdint>
#include <vector>

namespace rf {

/// A 2-D half-plane L(x, y) = c + a·(x − x0) + b·(y − y0), keeping pixel centres with L ≥ 0
/// (keepNonNegative) or L < 0; the two choices partition the plane exactly.
struct HalfPlane {
    double x0 = 0, y0 = 0, a = 0, b = 0, c = 0;
    bool keepNonNegative = true;
    double value(double x, double y) const { return c + a * (x - x0) + b * (y - y0); }
    bool keeps(double x, double y) const {
        const double l = value(x, y);
        return keepNonNegative ? l >= 0.0 : l < 0.0;
    }
};

/// One draw: the fragments of mesh triangle `face` whose pixel lies in `bounds` and whose
/// centre every half-plane halfPlanes[clipBegin .. clipBegin + clipCount) keeps.
struct DrawItem {
    uint32_t face = 0;
    PixelRect bounds;
    uint32_t clipBegin = 0;
    uint32_t clipCount = 0;
};

struct OrderedDrawCounters {
    uint64_t fragments = 0;    ///< covered pixel centres inside the bounds and half-planes
    uint64_t depthClipped = 0; ///< of those, depth outside [0,1] (dropped, as the z-buffer does)
    uint64_t written = 0;      ///< fragments written
    uint64_t overdraw = 0;     ///< written over a pixel this call had already written
};

/// Draws `items` in order into `fb`: colour = shade(face, b0, b1, b2), depth = the fragment's
/// screen-linear depth (unquantized), primId, overflow. Rows are split into bands, one thread
/// each, every band drawing the items in order, so the output is the same bytes for every
/// thread count. The mesh must have been checked (checkScreenMesh).
void drawInOrder(const Mesh& screenMesh, Framebuffer& fb, const std::vector<DrawItem>& items,
                 const std::vector<HalfPlane>& halfPlanes, const RasterSettings& raster,
                 int threads, const FragmentShader& shade, OrderedDrawCounters& counters);

} // namespace rf
