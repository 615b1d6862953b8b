// Screen space → pixels: line rasterization by DDA (incremental) and Bresenham (midpoint,
// integer arithmetic), all octants, with depth interpolated along the major axis.
#pragma once

#include "core/Math.h"

#include <vector>

namespace rf {

/// A pixel of a rasterized line. Lines share the triangles' pixel grid: pixel (x, y) covers
/// [x, x+1) × [y, y+1) of window coordinates and its centre is (x + ½, y + ½). The lecture's
/// formulas, whose pixel centres are the integers (ytela = floor(y + 0.5)), are applied to
/// (x − ½, y − ½): a point lands in pixel (floor x, floor y).
struct LinePixel {
    int x = 0;
    int y = 0;
    double depth = 0.0;
    bool operator==(const LinePixel&) const = default;
};

/// Screen coordinates beyond ±kMaxRasterCoordinate are an InputError (clip first): it keeps the
/// integer decision variables and the pixel count bounded.
inline constexpr double kMaxRasterCoordinate = double(1 << 22);

/// How the DDA advances its minor coordinate v.
enum class DdaMinor {
    /// The lecture's incremental form: v += m at each major step (rounding error accumulates,
    /// so an exact half may land on either side).
    Incremental,
    /// The same line evaluated as v = v0 + (A − a0)·dv/da at each major column A: with
    /// endpoints at pixel centres an exact half stays exact and is always rounded up.
    ClosedForm,
};

// Both take window points (x, y, depth) and return one pixel per major-axis column (the major
// axis is x when |dx| ≥ |dy|, else y): the columns from the endpoints' pixels, ordered from p0
// to p1; depth = (1 − s)·depth0 + s·depth1 with s the fraction of the way along the major axis
// at the column's centre. Both walk from the lower-major endpoint whatever the order given, so
// a segment and its reverse give the same pixels (the list reversed). Horizontal, vertical and
// single-point segments are handled. Non-finite input or a coordinate beyond
// kMaxRasterCoordinate: InputError.

/// DDA: the major column A steps by 1 between the endpoints' columns, the minor coordinate
/// follows the line v = v0 + m·(A + ½ − a0), m = dv/da, at the column's centre, and the pixel
/// is floor(v): a centre exactly on a pixel boundary goes to the pixel of larger v.
std::vector<LinePixel> rasterLineDDA(Vec3 pScreen0, Vec3 pScreen1,
                                     DdaMinor minor = DdaMinor::Incremental);

/// Bresenham / midpoint: endpoints moved to their pixels' centres first, then integer
/// arithmetic only. Walking along increasing major coordinate (the endpoints are swapped when
/// needed and the pixels reported from p0 to p1), with |dv| = minor extent and da = major extent,
/// D starts at 2|dv| − da; D > 0 steps the minor coordinate (NE) and D −= 2da; D += 2|dv| each
/// step. Tie convention: D = 0 — the line passes exactly through the midpoint — picks E, the minor
/// coordinate is not advanced, i.e. the pixel on the side of the lower-major endpoint.
/// So at a tie, Bresenham and DDA(ClosedForm) choose the same pixel when the minor coordinate
/// decreases along the major axis and differ by one when it increases.
std::vector<LinePixel> rasterLineBresenham(Vec3 pScreen0, Vec3 pScreen1);

/// Whether the line through the endpoints' pixel centres passes exactly through a pixel
/// boundary at the centre of major column `major` (strictly between the endpoints), i.e. the exact
/// minor coordinate is k + 1/2: with k = major − A0, (2·k·|dv|) mod (2·da) = da. Integer
/// arithmetic.
bool isTieColumn(Vec3 pScreen0, Vec3 pScreen1, int major);
/// Number of tie columns of the segment.
int countTieColumns(Vec3 pScreen0, Vec3 pScreen1);
/// Pixels where rasterLineDDA(ClosedForm) and rasterLineBresenham differ for endpoints at pixel
/// centres:
/// every tie column when the minor coordinate increases along the major axis, none otherwise.
int countDdaBresenhamDifferences(Vec3 pScreen0, Vec3 pScreen1);

} // namespace rf
