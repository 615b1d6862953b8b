#include "core/raster/Lines.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

namespace rf {

namespace {

void checkEndpoint(const char* fn, const char* what, const Vec3& p) {
    static const char* kAxis[3] = {"x", "y", "depth"};
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(p[i])) {
            std::ostringstream s;
            s << fn << ": " << what << "." << kAxis[i] << " is " << p[i]
              << " (screen coordinates must be finite)";
            throw InputError(s.str());
        }
    }
    for (int i = 0; i < 2; ++i) {
        if (std::abs(p[i]) > kMaxRasterCoordinate) {
            std::ostringstream s;
            s.precision(17);
            s << fn << ": " << what << "." << kAxis[i] << " = " << p[i] << " is beyond ±"
              << kMaxRasterCoordinate << " pixels (clip the segment first)";
            throw InputError(s.str());
        }
    }
}

/// The lecture's ytela = floor(y + 0.5), for coordinates whose pixel centres are the integers.
int64_t roundPixel(double v) { return int64_t(std::floor(v + 0.5)); }

/// Window coordinates (pixel (i, j) covers [i, i+1) × [j, j+1), centre (i + ½, j + ½)) to the
/// lecture's, whose pixel centres are the integers: x − ½, y − ½, exact below 2^52.
Vec3 centred(const Vec3& p) { return Vec3(p.x - 0.5, p.y - 0.5, p.z); }

/// The rounded endpoints in (major, minor) form, ordered so the major coordinate increases.
struct IntegerLine {
    bool xMajor = true;
    bool reversed = false;
    int64_t a0 = 0, v0 = 0; ///< start (lower major coordinate)
    int64_t da = 0;         ///< major extent ≥ 0
    int64_t dv = 0;         ///< signed minor extent
};

IntegerLine integerLine(const Vec3& window0, const Vec3& window1) {
    const Vec3 p0 = centred(window0), p1 = centred(window1);
    const int64_t x0 = roundPixel(p0.x), y0 = roundPixel(p0.y);
    const int64_t x1 = roundPixel(p1.x), y1 = roundPixel(p1.y);
    IntegerLine line;
    line.xMajor = std::llabs(x1 - x0) >= std::llabs(y1 - y0);
    int64_t a0 = line.xMajor ? x0 : y0, v0 = line.xMajor ? y0 : x0;
    int64_t a1 = line.xMajor ? x1 : y1, v1 = line.xMajor ? y1 : x1;
    // "Caso x1 > x2 inverter ordem dos pontos": walk towards increasing major coordinate.
    if (a1 < a0) {
        std::swap(a0, a1);
        std::swap(v0, v1);
        line.reversed = true;
    }
    line.a0 = a0, line.v0 = v0, line.da = a1 - a0, line.dv = v1 - v0;
    return line;
}

LinePixel makePixel(bool xMajor, int64_t a, int64_t v, double depth) {
    return xMajor ? LinePixel{int(a), int(v), depth} : LinePixel{int(v), int(a), depth};
}

bool tieAt(const IntegerLine& line, int64_t k) {
    if (line.da == 0 || k <= 0 || k >= line.da)
        return false;
    // The exact minor offset k·|dv|/da is j + 1/2 ⇔ 2·k·|dv| ≡ da (mod 2·da).
    return (2 * k * std::llabs(line.dv)) % (2 * line.da) == line.da;
}

} // namespace

std::vector<LinePixel> rasterLineDDA(Vec3 pScreen0, Vec3 pScreen1, DdaMinor minor) {
    checkEndpoint("rasterLineDDA", "p0", pScreen0);
    checkEndpoint("rasterLineDDA", "p1", pScreen1);
    const Vec3 c0 = centred(pScreen0), c1 = centred(pScreen1);
    const bool xMajor = std::abs(c1.x - c0.x) >= std::abs(c1.y - c0.y);
    // Walk towards increasing major coordinate, from the lower end, so a segment and its
    // reverse evaluate the same line at the same columns (and give the same pixels).
    const double a0 = xMajor ? c0.x : c0.y, a1 = xMajor ? c1.x : c1.y;
    const bool reversed = a1 < a0;
    const Vec3& lo = reversed ? c1 : c0;
    const Vec3& hi = reversed ? c0 : c1;
    const double aLo = xMajor ? lo.x : lo.y, vLo = xMajor ? lo.y : lo.x;
    const double aHi = xMajor ? hi.x : hi.y, vHi = xMajor ? hi.y : hi.x;
    const double da = aHi - aLo, dv = vHi - vLo;
    // |da| ≥ |dv|, so da = 0 only for a single point.
    const double m = da != 0.0 ? dv / da : 0.0;
    const int64_t aStart = roundPixel(aLo), aEnd = roundPixel(aHi);
    const int64_t n = aEnd - aStart + 1;

    std::vector<LinePixel> pixels;
    pixels.reserve(size_t(n));
    // y = y1 + m·(x − x1) at the first pixel column, then y = y + m per column.
    double v = vLo + (double(aStart) - aLo) * m;
    for (int64_t i = 0; i < n; ++i) {
        const int64_t a = aStart + i;
        const double vHere = minor == DdaMinor::Incremental ? v
                             : da != 0.0                    ? vLo + ((double(a) - aLo) * dv) / da
                                                            : vLo;
        pixels.push_back(makePixel(xMajor, a, roundPixel(vHere), 0.0));
        v += m;
    }
    if (reversed)
        std::reverse(pixels.begin(), pixels.end());
    // Depth from p0 to p1 by the fraction of the major extent at the pixel's centre.
    const double span = a1 - a0;
    for (LinePixel& px : pixels) {
        const double a = double(xMajor ? px.x : px.y);
        const double s = span != 0.0 ? std::clamp((a - a0) / span, 0.0, 1.0) : 0.0;
        px.depth = (1.0 - s) * pScreen0.z + s * pScreen1.z;
    }
    return pixels;
}

std::vector<LinePixel> rasterLineBresenham(Vec3 pScreen0, Vec3 pScreen1) {
    checkEndpoint("rasterLineBresenham", "p0", pScreen0);
    checkEndpoint("rasterLineBresenham", "p1", pScreen1);
    const IntegerLine line = integerLine(pScreen0, pScreen1);
    const int64_t adv = std::llabs(line.dv);
    const int64_t s = line.dv >= 0 ? 1 : -1;

    std::vector<LinePixel> pixels;
    pixels.reserve(size_t(line.da + 1));
    // D = 2·|dv| − da is 2·da times the signed distance of the first midpoint below the line.
    int64_t d = 2 * adv - line.da;
    int64_t v = line.v0;
    for (int64_t k = 0; k <= line.da; ++k) {
        pixels.push_back(makePixel(line.xMajor, line.a0 + k, v, 0.0));
        if (d > 0) { // the line passes beyond the midpoint: NE
            v += s;
            d -= 2 * line.da;
        } // d ≤ 0: E (the tie d = 0 included)
        d += 2 * adv;
    }
    if (line.reversed)
        std::reverse(pixels.begin(), pixels.end());
    const double da = double(line.da);
    for (size_t i = 0; i < pixels.size(); ++i) {
        const double t = line.da != 0 ? double(i) / da : 0.0;
        pixels[i].depth = (1.0 - t) * pScreen0.z + t * pScreen1.z;
    }
    return pixels;
}

bool isTieColumn(Vec3 pScreen0, Vec3 pScreen1, int major) {
    checkEndpoint("isTieColumn", "p0", pScreen0);
    checkEndpoint("isTieColumn", "p1", pScreen1);
    const IntegerLine line = integerLine(pScreen0, pScreen1);
    return tieAt(line, int64_t(major) - line.a0);
}

int countTieColumns(Vec3 pScreen0, Vec3 pScreen1) {
    checkEndpoint("countTieColumns", "p0", pScreen0);
    checkEndpoint("countTieColumns", "p1", pScreen1);
    const IntegerLine line = integerLine(pScreen0, pScreen1);
    int ties = 0;
    for (int64_t k = 1; k < line.da; ++k)
        ties += tieAt(line, k) ? 1 : 0;
    return ties;
}

int countDdaBresenhamDifferences(Vec3 pScreen0, Vec3 pScreen1) {
    const int ties = countTieColumns(pScreen0, pScreen1);
    const IntegerLine line = integerLine(pScreen0, pScreen1);
    // DDA rounds a half towards +v, Bresenham towards the start's minor coordinate.
    return line.dv > 0 ? ties : 0;
}

} // namespace rf
