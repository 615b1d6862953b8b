#include "core/raster/ZBuffer.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/raster/Tiles.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#if (defined(__x86_64__) || defined(__i386__)) && !defined(RF_NO_AVX2_PATH)
#include <immintrin.h>
#define RF_ZBUFFER_AVX2 1 // the four-lane span loop, chosen at run time when the CPU has AVX2
#else
#define RF_ZBUFFER_AVX2 0
#endif
#include <limits>
#include <memory>
#include <thread>

namespace rf {

ZBufferCounters& ZBufferCounters::operator+=(const ZBufferCounters& o) {
    trianglesIn += o.trianglesIn;
    culled += o.culled;
    degenerate += o.degenerate;
    offscreen += o.offscreen;
    rasterized += o.rasterized;
    fragments += o.fragments;
    depthClipped += o.depthClipped;
    depthTests += o.depthTests;
    depthPassed += o.depthPassed;
    overdraw += o.overdraw;
    shaded += o.shaded;
    return *this;
}

namespace {

void checkFaceColors(const Mesh& mesh) {
    if (mesh.faceColors.size() != mesh.triangleCount())
        throw InputError("mesh: " + std::to_string(mesh.faceColors.size()) + " face colours for " +
                         std::to_string(mesh.triangleCount()) + " triangles");
}

void checkVertexColors(const Mesh& mesh) {
    if (mesh.colors.size() != mesh.vertexCount())
        throw InputError("mesh: " + std::to_string(mesh.colors.size()) + " vertex colours for " +
                         std::to_string(mesh.vertexCount()) + " vertices");
}

// Σ b_i · colour(v_i), in double, rounded to float once: the Gouraud colour of a pixel.
inline Vec3f vertexColorAt(const Mesh& mesh, size_t face, double b0, double b1, double b2) {
    const uint32_t* v = &mesh.indices[3 * face];
    return Vec3f(b0 * mesh.colors[v[0]] + b1 * mesh.colors[v[1]] + b2 * mesh.colors[v[2]]);
}

} // namespace

FragmentShader defaultFragmentShader(const Mesh& mesh) {
    if (!mesh.faceColors.empty()) {
        checkFaceColors(mesh);
        return [&mesh](size_t face, double, double, double, bool*) {
            return Vec3f(mesh.faceColors[face]);
        };
    }
    if (!mesh.colors.empty()) {
        checkVertexColors(mesh);
        return [&mesh](size_t face, double b0, double b1, double b2, bool*) {
            return vertexColorAt(mesh, face, b0, b1, b2);
        };
    }
    return [](size_t, double, double, double, bool*) { return Vec3f(1.0f); };
}

SurfaceShading defaultSurfaceShading(const Mesh& mesh) {
    SurfaceShading s;
    s.mesh = &mesh;
    if (!mesh.faceColors.empty()) {
        checkFaceColors(mesh);
        s.kind = SurfaceShading::Kind::FaceColors;
    } else if (!mesh.colors.empty()) {
        checkVertexColors(mesh);
        s.kind = SurfaceShading::Kind::VertexColors;
    } else {
        s.kind = SurfaceShading::Kind::White;
    }
    return s;
}

namespace {

using detail::Int128;

// Tiles of kTile × kTile pixels; each is owned by one worker for the whole frame.
constexpr int kTile = 64;
// The most pixels a lane loop handles at once (AVX-512; four with AVX2).
constexpr int kMaxLanes = 8;

// A triangle set up for scanning, kept once per frame in mesh order. Vertices are in the
// units of TriangleSetup (2^-(s+1) pixel, oriented so the doubled area is positive).
struct Setup {
    int64_t x[3], y[3];
    double z[3];
    double invArea;   ///< 1 / (2A) in units², the integer doubled area rounded once
    PixelRect bounds; ///< candidate pixels inside the drawn rect (not empty)
    double offset;    ///< polygon offset added to each fragment's depth (0: none)
    uint32_t face;
    bool wide;
    bool swapped;
    /// Its vertices span at most kCompactUnits in x and in y: the edge functions over every
    /// lane group of a tile that its bounds reach are integers below 2^51 (lanesExact holds).
    bool compact;
};
// |E| ≤ |dx|·|cy − y_a| + |dy|·|cx − x_a| + step with |dx|, |dy| ≤ 2^24 and every lane's
// centre within 2^24 + 16 pixels (2^21 units at most) of each vertex: below 2^50.
constexpr int64_t kCompactUnits = int64_t(1) << 24;

// How many triangles ahead a tile's loop fetches setups, and the fetch of every cache line
// of one (a Setup spans two or three).
constexpr size_t kSetupsAhead = 8;
inline void prefetchSetup(const Setup* t) {
    const char* p = reinterpret_cast<const char*>(t);
    __builtin_prefetch(p);
    __builtin_prefetch(p + 64);
    __builtin_prefetch(p + sizeof(Setup) - 1);
}

// llround for |v| < 2^63 without a libm call: truncate, then step away from zero when the
// dropped fraction (exact: v − trunc(v) has no rounding error) is at least ½.
inline int64_t roundHalfAway(double v) {
    const int64_t t = int64_t(v);
    const double frac = v - double(t);
    return t + (frac >= 0.5 ? 1 : 0) - (frac <= -0.5 ? 1 : 0);
}

// Raster: scanned (RasterEmpty: scanned at setup already, its few candidate pixel centres
// all outside, so there is nothing to bin).
enum class Fate : uint8_t { Raster, RasterEmpty, Culled, Degenerate, Offscreen };

// Whether any pixel centre of a small rect (at most kTinyPixels) lies inside the oriented
// triangle: the edge functions and top-left rule of scanInTile, evaluated directly.
constexpr int kTinyPixels = 4;
bool coversAnyCentre(const int64_t x[3], const int64_t y[3], const PixelRect& r, int64_t half,
                     int64_t step, FillRule rule) {
    for (int py = r.y0; py < r.y1; ++py)
        for (int px = r.x0; px < r.x1; ++px) {
            const int64_t cx = int64_t(px) * step + half, cy = int64_t(py) * step + half;
            bool inside = true;
            for (int i = 0; i < 3 && inside; ++i) {
                const int a = (i + 1) % 3, b = (i + 2) % 3;
                const int64_t dx = x[b] - x[a], dy = y[b] - y[a];
                const int64_t e = dx * (cy - y[a]) - dy * (cx - x[a]);
                inside = detail::ownsEdge(rule, dx, dy) ? e >= 0 : e > 0;
            }
            if (inside)
                return true;
        }
    return false;
}

// setupTriangle's snapping and classification, plus what the scan needs, without building a
// TriangleSetup. Bad vertices go to setupTriangle itself so the message is the same.
struct SetupContext {
    const RasterSettings* raster;
    PixelRect rect;
    bool cull;
    Winding front;
    double scale, fastLimit, wideLimit;
    double unit; ///< 1 / scale: the snapping grid, pixels
    int64_t half, step;
    int shift; ///< s + 1: step = 2^shift
};

// The context of a frame drawn with `raster`'s subpixel bits into `rect` (raster is kept by
// reference).
SetupContext setupContext(const RasterSettings& raster, PixelRect rect, bool cull, Winding front) {
    const int s = raster.subpixelBits;
    SetupContext sc;
    sc.raster = &raster;
    sc.rect = rect;
    sc.cull = cull;
    sc.front = front;
    sc.scale = std::ldexp(1.0, s);
    sc.unit = std::ldexp(1.0, -s);
    sc.fastLimit = rasterFastLimit(s);
    sc.wideLimit = rasterWideLimit(s);
    sc.half = int64_t(1) << s;
    sc.step = int64_t(1) << (s + 1);
    sc.shift = s + 1;
    return sc;
}

// A vertex snapped once for all the triangles that use it: x, y in units of 2^-(s+1) pixel
// (even: the pixel centres are the odd multiples), the depth, and whether it can be drawn.
struct SnappedVertex {
    int64_t x, y;
    double z;
    double rx, ry;  ///< snapped − unsnapped position, pixels
    uint32_t flags; ///< kVertexBad, kVertexWide
};
constexpr uint32_t kVertexBad = 1;  ///< not finite, w ≤ 0, 1/w not finite, or beyond wideLimit
constexpr uint32_t kVertexWide = 2; ///< beyond fastLimit: 128-bit edge functions

inline SnappedVertex snapVertex(const SetupContext& c, const Vec4& p) {
    SnappedVertex v{0, 0, p.z, 0.0, 0.0, 0};
    const double m = std::max(std::abs(p.x), std::abs(p.y));
    const bool ok = isFinite(p) && p.w > 0.0 && std::isfinite(1.0 / p.w) && m <= c.wideLimit;
    if (!ok) {
        v.flags = kVertexBad;
        return v;
    }
    v.flags = m > c.fastLimit ? kVertexWide : 0;
    v.x = 2 * roundHalfAway(p.x * c.scale);
    v.y = 2 * roundHalfAway(p.y * c.scale);
    v.rx = double(v.x / 2) * c.unit - p.x;
    v.ry = double(v.y / 2) * c.unit - p.y;
    return v;
}

// Throws the InputError setupTriangle gives for the first bad vertex of v.
[[noreturn]] void throwBadVertex(const SetupContext& c, const Vec4 v[3]) {
    setupTriangle(v, *c.raster); // throws the InputError describing the vertex
    throw InputError("rasterizer: a vertex is invalid");
}

// Classification and what the scan needs, from the triangle's snapped vertices (none bad).
[[gnu::always_inline]] inline Fate prepare(const SetupContext& c, const SnappedVertex* v[3],
                                           uint32_t face, Setup& t) {
    const bool wide = ((v[0]->flags | v[1]->flags | v[2]->flags) & kVertexWide) != 0;
    for (int i = 0; i < 3; ++i) {
        t.x[i] = v[i]->x;
        t.y[i] = v[i]->y;
    }
    const int64_t ex1 = t.x[1] - t.x[0], ey1 = t.y[1] - t.y[0];
    const int64_t ex2 = t.x[2] - t.x[0], ey2 = t.y[2] - t.y[0];
    int sign;
    Int128 area2;
    if (wide) {
        area2 = Int128(ex1) * ey2 - Int128(ey1) * ex2;
    } else {
        area2 = ex1 * ey2 - ey1 * ex2;
    }
    sign = area2 > 0 ? 1 : (area2 < 0 ? -1 : 0);
    if (sign == 0)
        return Fate::Degenerate;
    const Winding winding = sign > 0 ? Winding::Clockwise : Winding::CounterClockwise;
    if (c.cull && winding != c.front)
        return Fate::Culled;
    const int64_t minX = std::min({t.x[0], t.x[1], t.x[2]});
    const int64_t maxX = std::max({t.x[0], t.x[1], t.x[2]});
    const int64_t minY = std::min({t.y[0], t.y[1], t.y[2]});
    const int64_t maxY = std::max({t.y[0], t.y[1], t.y[2]});
    // Pixel px is a candidate when its centre (2px + 1)·2^s lies in [min, max]; the step is
    // 2^(s+1), so floor division is an arithmetic shift (and ceil(a/2^k) = −floor(−a/2^k)).
    const int k = c.shift;
    const int64_t px0 = std::max<int64_t>(-((c.half - minX) >> k), c.rect.x0);
    const int64_t px1 = std::min<int64_t>(((maxX - c.half) >> k) + 1, c.rect.x1);
    const int64_t py0 = std::max<int64_t>(-((c.half - minY) >> k), c.rect.y0);
    const int64_t py1 = std::min<int64_t>(((maxY - c.half) >> k) + 1, c.rect.y1);
    if (px1 <= px0 || py1 <= py0)
        return Fate::Offscreen;
    t.bounds = {int(px0), int(py0), int(px1), int(py1)};
    t.offset = 0.0;
    t.wide = wide;
    t.compact = !wide && maxX - minX <= kCompactUnits && maxY - minY <= kCompactUnits;
    t.face = face;
    t.swapped = sign < 0;
    // The depths are worked on in a local array and stored once, in their final order: a
    // swap in place reloaded two 8-byte stores as one 16-byte load, which the store buffer
    // cannot forward (a stall per triangle).
    double rx[3], ry[3], z[3];
    for (int i = 0; i < 3; ++i) {
        z[i] = v[i]->z;
        rx[i] = v[i]->rx;
        ry[i] = v[i]->ry;
    }
    depthsOfUnsnappedPlane(t.x, t.y, rx, ry, 0.5 * c.unit, z);
    const int second = t.swapped ? 2 : 1, third = t.swapped ? 1 : 2;
    t.z[0] = z[0];
    t.z[1] = z[second];
    t.z[2] = z[third];
    if (t.swapped) {
        std::swap(t.x[1], t.x[2]);
        std::swap(t.y[1], t.y[2]);
    }
    t.invArea = 1.0 / double(sign > 0 ? area2 : -area2);
    if (!wide && t.bounds.width() * t.bounds.height() <= kTinyPixels &&
        !coversAnyCentre(t.x, t.y, t.bounds, c.half, c.step, c.raster->fillRule))
        return Fate::RasterEmpty;
    return Fate::Raster;
}

// Stored depth of a fragment whose depth is known to lie in [0,1]: encodeDepth inline
// (decimalScale = 10^digits, for the decimal format only).
template <DepthFormat F> inline uint32_t encodeInRange(double d, double decimalScale = 0.0) {
    if constexpr (F == DepthFormat::Decimal) {
        return uint32_t(roundHalfAway(d * decimalScale));
    } else if constexpr (F == DepthFormat::Unorm16) {
        return uint32_t(roundHalfAway(d * 65535.0));
    } else if constexpr (F == DepthFormat::Unorm24) {
        return uint32_t(roundHalfAway(d * 16777215.0));
    } else if constexpr (F == DepthFormat::Float32) {
        return std::bit_cast<uint32_t>(float(d + 0.0)); // −0 → +0, as encodeDepth's clamp
    } else {
        return std::bit_cast<uint32_t>(float(1.0 - d));
    }
}

template <DepthFormat F, DepthCompare C> inline bool passes(uint32_t incoming, uint32_t stored) {
    return depthPasses(F, C, incoming, stored);
}

// What one tile keeps while its triangles are drawn: the stored depth and, per pixel, the
// triangle of the last fragment that passed (null: none yet in this call).
struct TileState {
    PixelRect rect;
    bool depthWrite = true;    ///< a passing fragment stores its depth (glDepthMask)
    double decimalScale = 0.0; ///< 10^digits for the decimal depth format
    FillRule fillRule = FillRule::TopLeft;
    // Padding: a group of lanes starting in the last column reads the entries after it, up
    // to kMaxLanes − 1 of each (the eight-lane scans from a triangle's first column, the
    // resolve as it decodes the depths); the four-lane span loop writes back what it read.
    alignas(64) uint32_t stored[kTile * kTile + kMaxLanes];
    alignas(64) const Setup* winner[kTile * kTile + kMaxLanes];
    /// Per 8×8 block, a stored value at least as far as every stored value of the block (the
    /// largest bits; the smallest for reversed float32). Passing fragments only bring stored
    /// values nearer, so the bound stays true between refreshes.
    uint32_t bound[(kTile / 8) * (kTile / 8)];
    /// Per 8×8 block, the pixels (bit 8·row + column) that may hold a value nearer than far:
    /// those a fragment wrote since the tile started at the far plane, and those outside the
    /// rect. While a bit is clear the block's farthest value is far, which `bound` already
    /// says, so the scans that keep these bits (the per-pixel and the eight-lane one) refresh
    /// a block's bound only once all its bits are set. (A bit set too early would only cost a
    /// refresh; the bound stays true either way.)
    /// (One more: the narrow scan ors a row's bits into the block after its first without a
    /// branch, none when that block is past the tile's last.)
    uint64_t written[(kTile / 8) * (kTile / 8) + 1];
};

// The farthest stored value of the 8×8 block at `origin` (row pitch kTile): the block's eight
// rows are combined as 8-lane vectors, then the lanes are folded in three steps (with AVX2,
// where the scan inlines it, a row is one register; a chain of 64 scalar steps was a tenth
// of the scan of small triangles).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi" // internal and inlined: no vector crosses an ABI
template <bool kReversed>
[[gnu::always_inline]] inline uint32_t farthestOf8x8(const uint32_t* origin) {
    typedef uint32_t U __attribute__((vector_size(32)));
    const auto farther = [](U a, U b) { // vpminud / vpmaxud
        if constexpr (kReversed)
            return a < b ? a : b;
        else
            return a > b ? a : b;
    };
    U m;
    std::memcpy(&m, origin, sizeof m);
    for (int y = 1; y < 8; ++y) {
        U row;
        std::memcpy(&row, origin + y * kTile, sizeof row);
        m = farther(m, row);
    }
    m = farther(m, __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3));
    m = farther(m, __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5));
    m = farther(m, __builtin_shufflevector(m, m, 1, 0, 3, 2, 5, 4, 7, 6));
    return m[0];
}
#pragma GCC diagnostic pop

[[gnu::always_inline]] inline uint32_t blockFarthest(const uint32_t* origin, bool reversed) {
    return reversed ? farthestOf8x8<true>(origin) : farthestOf8x8<false>(origin);
}

inline uint32_t* blockOrigin(TileState& st, int b) {
    return st.stored + (b / (kTile / 8)) * 8 * kTile + (b % (kTile / 8)) * 8;
}

struct TileCounters {
    uint64_t fragments = 0, depthClipped = 0, depthTests = 0, depthPassed = 0, overdraw = 0;
};

// Visibility of one triangle inside one tile: for every covered pixel centre the depth is
// tested and the stored depth and winner updated. Same integer edge functions, top-left rule
// and depth arithmetic as detail::scanTriangle, evaluated from the tile's first pixel.
template <class T, DepthFormat F, DepthCompare C>
void scanInTile(const Setup& t, const PixelRect& r, int s, TileState& st, TileCounters& c) {
    T e[3], dEx[3], dEy[3], bias[3];
    detail::edgeFunctions<T>(t.x, t.y, s, r.x0, r.y0, e, dEx, dEy, bias, st.fillRule);
    const double invArea = t.invArea;
    const double z0 = t.z[0], z1 = t.z[1], z2 = t.z[2];
    const double offset = t.offset;
    const int tx = st.rect.x0, ty = st.rect.y0;
    uint64_t fragments = 0, clipped = 0, tests = 0, passed = 0, over = 0;
    for (int py = r.y0; py < r.y1; ++py) {
        T w0 = e[0], w1 = e[1], w2 = e[2];
        uint32_t* stored = st.stored + (py - ty) * kTile - tx;
        const Setup** winner = st.winner + (py - ty) * kTile - tx;
        for (int px = r.x0; px < r.x1; ++px) {
            if ((w0 | w1 | w2) >= 0) {
                ++fragments;
                const double l0 = double(w0 + bias[0]) * invArea;
                const double l1 = double(w1 + bias[1]) * invArea;
                const double l2 = double(w2 + bias[2]) * invArea;
                const double depth = l0 * z0 + l1 * z1 + l2 * z2;
                if (!(depth >= 0.0 && depth <= 1.0)) {
                    ++clipped;
                } else {
                    ++tests;
                    const uint32_t incoming = encodeInRange<F>(
                        offset == 0.0 ? depth : std::clamp(depth + offset, 0.0, 1.0),
                        st.decimalScale);
                    if (passes<F, C>(incoming, stored[px])) {
                        ++passed;
                        over += winner[px] != nullptr;
                        winner[px] = &t;
                        if (st.depthWrite) {
                            stored[px] = incoming;
                            const int bx = px - tx, by = py - ty;
                            st.written[(by >> 3) * (kTile / 8) + (bx >> 3)] |=
                                uint64_t(1) << ((by & 7) * 8 + (bx & 7));
                        }
                    }
                }
            }
            w0 += dEx[0];
            w1 += dEx[1];
            w2 += dEx[2];
        }
        e[0] += dEy[0];
        e[1] += dEy[1];
        e[2] += dEy[2];
    }
    c.fragments += fragments;
    c.depthClipped += clipped;
    c.depthTests += tests;
    c.depthPassed += passed;
    c.overdraw += over;
}

#if RF_ZBUFFER_AVX2
// W = 4 pixels of a row at a time (AVX2), exact: the edge functions are integers below 2^51
// here (checked per triangle and tile), so double holds them and their sums without rounding,
// and double(E + bias) · invArea, the depth Σ λ_i z_i, the encode and the compare are the same
// IEEE operations per lane as scanInTile's per pixel (no fused multiply-add: the build does not
// enable FMA, and ZBuffer.cpp is compiled with -ffp-contract=off for the AVX-512 target, which
// implies it). GCC vector extensions; the loops are written for a lane count W and inlined
// into entry points whose target attribute decides the code. The span loop stays on four
// lanes: with eight, GCC 12 scalarized the vector extensions' 64-bit masks (the level-4 sphere
// took 70 % longer); the eight-lane scan below is written with AVX-512 intrinsics and masks.
// The helpers below are internal and inlined: the vector ABI note does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"
template <int W> struct Lanes;
template <> struct Lanes<4> {
    typedef double D __attribute__((vector_size(32)));
    typedef int64_t L __attribute__((vector_size(32)));
    typedef float F __attribute__((vector_size(16)));
    typedef int32_t I __attribute__((vector_size(16)));
    static constexpr D index = {0.0, 1.0, 2.0, 3.0};
    static constexpr L indexL = {0, 1, 2, 3};
};
template <> struct Lanes<8> {
    typedef double D __attribute__((vector_size(64)));
    typedef int64_t L __attribute__((vector_size(64)));
    typedef float F __attribute__((vector_size(32)));
    typedef int32_t I __attribute__((vector_size(32)));
    static constexpr D index = {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0};
    static constexpr L indexL = {0, 1, 2, 3, 4, 5, 6, 7};
};
// (They pay in the resolve, whose work per pixel is the lane arithmetic: 4 % on the level-4
// sphere, 2 % on the level-6 one, with runs of up to four pixels kept on four lanes.)
constexpr int kVecMinWidth = 6; // narrower spans stay on the per-pixel loop

#define RF_TARGET_AVX2 __attribute__((target("avx2")))
#define RF_TARGET_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl")))

// (A loop over the lanes here cost a seventh of the scan: one test instruction instead.)
[[gnu::always_inline]] RF_TARGET_AVX2 inline bool anyLane(Lanes<4>::L m) {
    return !_mm256_testz_si256(__m256i(m), __m256i(m));
}
template <class L, class D> [[gnu::always_inline]] inline D selectOrZero(L m, D v) {
    return (D)((L)v & m);
}
template <class L> [[gnu::always_inline]] inline uint64_t sumLanes(L v) {
    int64_t sum = 0;
    for (int i = 0; i < int(sizeof(L) / sizeof(int64_t)); ++i)
        sum += v[i];
    return uint64_t(sum);
}

// The scan's depth test in doubles, so that its masks stay 64-bit lanes like the edge
// functions' (converting masks between 64- and 32-bit lanes was a fifth of the lane loop).
// Every stored value is exact in a double: the unorm formats' integers (below 2^24) and the
// float formats' floats, whose order for the non-negative values stored is that of their
// bits. So the comparisons give what the integer test gives. storedLanes: the values of raw
// stored lanes; encodedLanes: encodeInRange's value, as a double; packLanes: back to stored
// bits.
// The conversions are single AVX instructions (vcvtdq2pd, vcvtps2pd, vroundpd, vcvtpd2ps):
// GCC 12 splits __builtin_convertvector between 32-bit and 64-bit lanes into two halves and
// a shuffle, a tenth of the lane loop's instructions.
template <int W, DepthFormat F>
[[gnu::always_inline]] RF_TARGET_AVX2 inline typename Lanes<W>::D
storedLanes(typename Lanes<W>::I raw) {
    static_assert(W == 4);
    if constexpr (F == DepthFormat::Unorm16 || F == DepthFormat::Unorm24)
        return typename Lanes<W>::D(_mm256_cvtepi32_pd(__m128i(raw)));
    else
        return typename Lanes<W>::D(_mm256_cvtps_pd(__m128(raw)));
}

template <int W, DepthFormat F>
[[gnu::always_inline]] RF_TARGET_AVX2 inline typename Lanes<W>::D
encodedLanes(typename Lanes<W>::D d) {
    using X = Lanes<W>; // d ∈ [0,1] in every lane
    if constexpr (F == DepthFormat::Unorm16 || F == DepthFormat::Unorm24) {
        const double k = F == DepthFormat::Unorm16 ? 65535.0 : 16777215.0;
        const typename X::D v = d * k;
        // Truncation (v ≥ 0), then half away from zero: encodeInRange's roundHalfAway.
        const typename X::D t =
            typename X::D(_mm256_round_pd(__m256d(v), _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC));
        return t + selectOrZero(v - t >= 0.5, typename X::D{} + 1.0);
    } else if constexpr (F == DepthFormat::Float32) {
        return typename X::D(_mm256_cvtps_pd(_mm256_cvtpd_ps(__m256d(d + 0.0))));
    } else {
        return typename X::D(_mm256_cvtps_pd(_mm256_cvtpd_ps(__m256d(1.0 - d))));
    }
}

template <int W, DepthFormat F>
[[gnu::always_inline]] RF_TARGET_AVX2 inline typename Lanes<W>::I
packLanes(typename Lanes<W>::D v) {
    using X = Lanes<W>; // exact: v is one of the values above
    if constexpr (F == DepthFormat::Unorm16 || F == DepthFormat::Unorm24)
        return typename X::I(_mm256_cvttpd_epi32(__m256d(v)));
    else
        return typename X::I(_mm_castps_si128(_mm256_cvtpd_ps(__m256d(v))));
}

template <DepthFormat F, DepthCompare C, class D>
[[gnu::always_inline]] inline auto passesLanes(D incoming, D stored) {
    if constexpr (F == DepthFormat::Float32Reversed)
        return C == DepthCompare::Less ? incoming > stored : incoming >= stored;
    else
        return C == DepthCompare::Less ? incoming < stored : incoming <= stored;
}

// Whether every edge function over r (and W − 1 pixels past its right end) stays below 2^51
// in magnitude.
inline bool lanesExact(const Setup& t, const PixelRect& r, int64_t step, int64_t half, int w) {
    const double limit = 0x1p51;
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const double dx = std::abs(double(t.x[b] - t.x[a])), dy = std::abs(double(t.y[b] - t.y[a]));
        const double cyA = std::abs(double(int64_t(r.y0) * step + half - t.y[a]));
        const double cyB = std::abs(double(int64_t(r.y1) * step + half - t.y[a]));
        const double cxA = std::abs(double(int64_t(r.x0) * step + half - t.x[a]));
        const double cxB = std::abs(double(int64_t(r.x1 + w) * step + half - t.x[a]));
        if (dx * std::max(cyA, cyB) + dy * std::max(cxA, cxB) + double(step) >= limit)
            return false;
    }
    return true;
}

// A row's covered pixels k = px − x0, [kLo, kHi), from its three edge functions w (with the
// bias, inside ⇔ w ≥ 0) and their steps dEx along the row. Two ways, giving the same ends:
// - edges: edge by edge, the quotient estimated by a product with 1 / dEx (with a division
//   per edge and row the soup's kernel took a tenth longer), then stepped to the exact end on
//   the integers;
// - lanes: the three edges at once, one lane each (the fourth bounds nothing), without a
//   branch. With f = ⌊w / |dEx|⌋, a rising edge's (dEx > 0) first covered k is −f and a
//   falling edge's last is f. The estimate w·(1/|dEx|) is within one of the quotient wherever
//   the clamp to the lane's range does not decide, and one exact step each way gives f:
//   w + k·dEx is an integer below 2^51 here (lanesExact), which double holds.
// The soup's triangles, mostly rejected by blocks after their ends are known, took 10 % less
// time with the lanes; the grid's, a few rows each, 3 % more: the lanes' chain of dependent
// operations comes before each row's pixels, where the branches are predicted past.
constexpr int kLaneEndsMinRows = 8;
struct RowEnds {
    using V = typename Lanes<4>::D;
    using M = typename Lanes<4>::L;
    V first, step;           ///< the edge functions at the first row, and a row's step
    V q, invAbs, fMin, fMax; ///< −|dEx|, 1 / |dEx| (0 where dEx = 0), f's range
    M rising, falling, flat; ///< per lane: dEx > 0, < 0, = 0
    V widthV;
    int64_t dEx[3], width;
    double invDx[3];

    RF_TARGET_AVX2 RowEnds(const int64_t e[3], const int64_t dx[3], const int64_t dy[3], int64_t w)
        : width(w) {
        for (int i = 0; i < 3; ++i) {
            dEx[i] = dx[i];
            invDx[i] = dx[i] != 0 ? 1.0 / double(dx[i]) : 0.0;
        }
        // Each vector is built from its scalars at once: lanes written one by one cost a
        // store-forwarding stall each, per triangle.
        first = V{double(e[0]), double(e[1]), double(e[2]), 0.0};
        step = V{double(dy[0]), double(dy[1]), double(dy[2]), 0.0};
        const V dv = {double(dx[0]), double(dx[1]), double(dx[2]), 0.0};
        rising = dv > 0.0;
        falling = dv < 0.0;
        flat = ~(rising | falling);
        q = (V)((M)dv | (M)V{-0.0, -0.0, -0.0, -0.0}); // the sign bit set
        invAbs = selectOrZero(~flat, -1.0 / q);
        widthV = V{} + double(w);
        // k in [0, width + 1] for a rising edge, [−1, width] for a falling one.
        fMin = (V)(((M)(V{} - (widthV + 1.0)) & rising) | ((M)(V{} - 1.0) & ~rising));
        fMax = selectOrZero(~rising, widthV);
    }

    [[gnu::always_inline]] RF_TARGET_AVX2 void lanes(V ew, int64_t& kLo, int64_t& kHi) const {
        const V one = V{} + 1.0;
        V f = _mm256_min_pd(_mm256_max_pd(_mm256_floor_pd(ew * invAbs), fMin), fMax);
        f = f + selectOrZero((f < fMax) & (ew + (f + 1.0) * q >= 0.0), one) -
            selectOrZero((f > fMin) & (ew + f * q < 0.0), one);
        const M flatOut = flat & (ew < 0.0);
        const V los = selectOrZero(rising, -f);
        const V his = (V)(((M)(f + 1.0) & falling) | ((M)widthV & ~falling & ~flatOut));
        kLo = int64_t(std::max({los[0], los[1], los[2]}));
        kHi = int64_t(std::min({his[0], his[1], his[2]}));
    }

    [[gnu::always_inline]] void edges(const int64_t e[3], int64_t& kLo, int64_t& kHi) const {
        for (int i = 0; i < 3 && kLo < kHi; ++i) {
            const int64_t w = e[i], d = dEx[i];
            if (d == 0) {
                if (w < 0)
                    kHi = 0;
            } else if (d > 0) { // rising: the first k with w + k·d ≥ 0
                if (w < 0) {
                    int64_t k = int64_t(std::ceil(double(-w) * invDx[i]));
                    k = std::clamp<int64_t>(k, 0, width + 1);
                    while (k > 0 && w + (k - 1) * d >= 0)
                        --k;
                    while (k <= width && w + k * d < 0)
                        ++k;
                    kLo = std::max(kLo, k);
                }
            } else { // falling: the last k with w + k·d ≥ 0
                if (w < 0) {
                    kHi = 0;
                } else {
                    int64_t k = int64_t(std::floor(double(w) * -invDx[i]));
                    k = std::clamp<int64_t>(k, -1, width);
                    while (k < width && w + (k + 1) * d >= 0)
                        ++k;
                    while (k >= 0 && w + k * d < 0)
                        --k;
                    kHi = std::min(kHi, k + 1);
                }
            }
        }
    }
};

// Block reject: every fragment's depth Σ λ_i z_i lies within the vertices' range up to
// rounding (λ_i ≥ 0 summing to 1, a few ulps each), so with the range widened by far more
// than that and inside [0,1] (on), no fragment is clipped and none is nearer than the widened
// range's near end, stored as lo. Where even lo fails against a block's bound, every fragment
// there fails.
template <DepthFormat F, DepthCompare C> struct BlockReject {
    bool on = false;
    uint32_t lo = 0;
    explicit BlockReject(const Setup& t) {
        const double zMin = std::min({t.z[0], t.z[1], t.z[2]});
        const double zMax = std::max({t.z[0], t.z[1], t.z[2]});
        const double tol = 1e-12 * (1.0 + std::max(std::abs(zMin), std::abs(zMax)));
        on = zMin - tol >= 0.0 && zMax + tol <= 1.0;
        lo = on ? encodeInRange<F>(zMin - tol) : 0;
    }
    bool rejects(uint32_t far) const {
        if constexpr (F == DepthFormat::Float32Reversed)
            return C == DepthCompare::Less ? lo <= far : lo < far;
        else
            return C == DepthCompare::Less ? lo >= far : lo > far;
    }
};

// Row spans: per row the covered pixels [lo, hi) are found from the three edge functions
// (RowEnds), so only covered pixels are visited and counted. With the block reject below, a span's
// part in an 8×8 block where no fragment of the triangle can pass is only counted.
template <int W, DepthFormat F, DepthCompare C>
[[gnu::always_inline]] RF_TARGET_AVX2 inline void scanSpans(const Setup& t, const PixelRect& r,
                                                            int s, TileState& st, TileCounters& c) {
    using D = typename Lanes<W>::D;
    using L = typename Lanes<W>::L;
    using I = typename Lanes<W>::I;
    const int64_t step = int64_t(1) << (s + 1);
    const int64_t half = int64_t(1) << s;
    if (r.width() < kVecMinWidth || !lanesExact(t, r, step, half, W))
        return scanInTile<int64_t, F, C>(t, r, s, st, c);
    const int64_t cx0 = int64_t(r.x0) * step + half;
    const int64_t cy0 = int64_t(r.y0) * step + half;
    int64_t e[3], dEy[3], dEx[3];
    D lane[3], bias[3], stepW[3];
    double dExd[3];
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, b = (i + 2) % 3;
        const int64_t dx = t.x[b] - t.x[a], dy = t.y[b] - t.y[a];
        const int64_t bi = detail::ownsEdge(st.fillRule, dx, dy) ? 0 : 1;
        e[i] = dx * (cy0 - t.y[a]) - dy * (cx0 - t.x[a]) - bi; // inside ⇔ ≥ 0
        dEy[i] = dx * step;
        dEx[i] = -dy * step;
        dExd[i] = double(dEx[i]);
        lane[i] = Lanes<W>::index * dExd[i]; // exact: integers below 2^51
        bias[i] = D{} + double(bi);
        stepW[i] = D{} + double(W) * dExd[i];
    }
    const double invArea = t.invArea;
    const double z0 = t.z[0], z1 = t.z[1], z2 = t.z[2];
    const int tx = st.rect.x0, ty = st.rect.y0;
    const int64_t width = r.width();
    const L self = L{} + int64_t(reinterpret_cast<intptr_t>(&t));
    const BlockReject<F, C> reject(t);
    uint64_t dirty = 0; // blocks where a fragment passed: their bounds are refreshed at the end
    uint64_t fragments = 0;
    L clipped = {}, passed = {}, over = {};
    // Short triangles find their rows' ends edge by edge, taller ones with the three edges in
    // lanes (see RowEnds).
    const bool laneEnds = r.height() >= kLaneEndsMinRows;
    const RowEnds ends(e, dEx, dEy, width);
    typename Lanes<4>::D ew = ends.first;
    for (int py = r.y0; py < r.y1; ++py, ew += ends.step) {
        // Covered k = px − x0 of this row: [kLo, kHi).
        int64_t kLo = 0, kHi = width;
        if (laneEnds)
            ends.lanes(ew, kLo, kHi);
        else
            ends.edges(e, kLo, kHi);
        e[0] += dEy[0];
        e[1] += dEy[1];
        e[2] += dEy[2];
        if (kLo < kHi) {
            fragments += uint64_t(kHi - kLo);
            const D row0 = ew[0] + lane[0], row1 = ew[1] + lane[1], row2 = ew[2] + lane[2];
            uint32_t* stored = st.stored + (py - ty) * kTile - tx;
            const Setup** winner = st.winner + (py - ty) * kTile - tx;
            const int blockRow = ((py - ty) >> 3) * (kTile / 8);
            const int spanEnd = r.x0 + int(kHi);
            // The span is drawn in segments of consecutive blocks that the block reject lets
            // through (the whole span without it); the lanes run on across the blocks of a
            // segment (a segment per block: the level-4 sphere took 2 % longer).
            const auto blockEnd = [tx, spanEnd](int x) {
                return std::min(spanEnd, tx + (((x - tx) >> 3) + 1) * 8);
            };
            for (int sx = r.x0 + int(kLo); sx < spanEnd;) {
                int segEnd = spanEnd;
                if (reject.on) {
                    if (reject.rejects(st.bound[blockRow + ((sx - tx) >> 3)])) {
                        sx = blockEnd(sx);
                        continue;
                    }
                    segEnd = blockEnd(sx);
                    while (segEnd < spanEnd &&
                           !reject.rejects(st.bound[blockRow + ((segEnd - tx) >> 3)]))
                        segEnd = blockEnd(segEnd);
                }
                // E + bias at sx: the row's start plus (sx − x0)·dEx, then W·dEx a step. All
                // are integers below 2^51 (lanesExact), so every sum is exact: the same
                // values as computing each from the row's start.
                const double off = double(sx - r.x0);
                D wb0 = row0 + off * dExd[0] + bias[0], wb1 = row1 + off * dExd[1] + bias[1],
                  wb2 = row2 + off * dExd[2] + bias[2];
                L lanePx = (L{} + int64_t(sx)) + Lanes<W>::indexL;
                for (int px = sx; px < segEnd; px += W) {
                    const L valid = lanePx < int64_t(segEnd);
                    const D l0 = wb0 * invArea;
                    const D l1 = wb1 * invArea;
                    const D l2 = wb2 * invArea;
                    wb0 += stepW[0];
                    wb1 += stepW[1];
                    wb2 += stepW[2];
                    lanePx += int64_t(W);
                    const D depth = l0 * z0 + l1 * z1 + l2 * z2;
                    const L inRange = valid & (depth >= 0.0) & (depth <= 1.0);
                    clipped -= valid & ~inRange;
                    I old;
                    std::memcpy(&old, stored + px, sizeof old);
                    const D oldValue = storedLanes<W, F>(old);
                    const D incoming = encodedLanes<W, F>(selectOrZero(inRange, depth));
                    const L pass = inRange & passesLanes<F, C>(incoming, oldValue);
                    if (anyLane(pass)) {
                        if (st.depthWrite) {
                            const I next =
                                packLanes<W, F>((D)(((L)incoming & pass) | ((L)oldValue & ~pass)));
                            std::memcpy(stored + px, &next, sizeof next);
                        }
                        L who;
                        std::memcpy(&who, winner + px, sizeof who);
                        passed -= pass;
                        over -= pass & (who != 0);
                        const L nextWho = (self & pass) | (who & ~pass);
                        std::memcpy(winner + px, &nextWho, sizeof nextWho);
                        // The blocks of the group's first and last pixel (one or two).
                        const int last = std::min(px + W, segEnd) - 1;
                        if (reject.on)
                            dirty |= (uint64_t(1) << (blockRow + ((px - tx) >> 3))) |
                                     (uint64_t(1) << (blockRow + ((last - tx) >> 3)));
                        else
                            dirty = ~uint64_t(0);
                    }
                }
                // A segment ends at the span's end or at a block the reject skips.
                sx = segEnd < spanEnd ? blockEnd(segEnd) : segEnd;
            }
        }
    }
    // Bounds of blocks where fragments passed (all of them after an unblocked span).
    for (; dirty; dirty &= dirty - 1) {
        const int b = std::countr_zero(dirty);
        st.bound[b] = blockFarthest(blockOrigin(st, b), F == DepthFormat::Float32Reversed);
    }
    c.fragments += fragments;
    c.depthClipped += sumLanes(clipped);
    c.depthTests += fragments - sumLanes(clipped);
    c.depthPassed += sumLanes(passed);
    c.overdraw += sumLanes(over);
}

template <DepthFormat F, DepthCompare C>
RF_TARGET_AVX2 void scanInTileSpans(const Setup& t, const PixelRect& r, int s, TileState& st,
                                    TileCounters& c) {
    scanSpans<4, F, C>(t, r, s, st, c);
}

// The same visibility eight pixels at a time with AVX-512, by 8×8 blocks instead of spans: per
// row of a block the three edge functions of its eight pixels are compared with their biases
// (a covered centre: every E_i ≥ bias_i), so no row's ends are searched for. Exact as the
// span loop: the edge functions are integers below 2^51 over the blocks' pixels (lanesExact
// on the block-aligned rect), so every lane holds E_i exactly and λ_i = E_i · invArea, the
// depth, the encode and the compare are the same IEEE operations as scanInTile's. The order
// of a triangle's pixels does not show: each is tested once, against a value no other pixel
// of the triangle changes, and the block bounds are refreshed after the triangle. Triangles
// at most 8 pixels wide in the tile, and at most 16 where no block rejects them, take the
// lane groups from their first column instead (scanInTileRows8).

template <DepthFormat F>
[[gnu::always_inline]] RF_TARGET_AVX512 inline __m512d storedLanes8(__m256i raw) {
    if constexpr (F == DepthFormat::Unorm16 || F == DepthFormat::Unorm24)
        return _mm512_cvtepi32_pd(raw); // below 2^24: the signed conversion is exact
    else
        return _mm512_cvtps_pd(_mm256_castsi256_ps(raw));
}

// encodeInRange of eight depths in [0,1] (a lane outside that range gives some value, masked
// off by the caller).
template <DepthFormat F>
[[gnu::always_inline]] RF_TARGET_AVX512 inline __m512d encodedLanes8(__m512d d) {
    if constexpr (F == DepthFormat::Unorm16 || F == DepthFormat::Unorm24) {
        const double k = F == DepthFormat::Unorm16 ? 65535.0 : 16777215.0;
        const __m512d v = _mm512_mul_pd(d, _mm512_set1_pd(k));
        // Truncation (v ≥ 0), then half away from zero: roundHalfAway.
        const __m512d t = _mm512_roundscale_pd(v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
        const __mmask8 up =
            _mm512_cmp_pd_mask(_mm512_sub_pd(v, t), _mm512_set1_pd(0.5), _CMP_GE_OQ);
        return _mm512_mask_add_pd(t, up, t, _mm512_set1_pd(1.0));
    } else if constexpr (F == DepthFormat::Float32) {
        return _mm512_cvtps_pd(_mm512_cvtpd_ps(_mm512_add_pd(d, _mm512_setzero_pd())));
    } else {
        return _mm512_cvtps_pd(_mm512_cvtpd_ps(_mm512_sub_pd(_mm512_set1_pd(1.0), d)));
    }
}

template <DepthFormat F>
[[gnu::always_inline]] RF_TARGET_AVX512 inline __m256i packLanes8(__m512d v) {
    if constexpr (F == DepthFormat::Unorm16 || F == DepthFormat::Unorm24)
        return _mm512_cvttpd_epi32(v);
    else
        return _mm256_castps_si256(_mm512_cvtpd_ps(v));
}

// The three edge functions of t on eight pixels of a row from the pixel centre (cx0, cy0)
// (units of TriangleSetup), lane k at pixel k: unbiased, with a row's step, a block's step
// (eight pixels) and the bias of the fill rule (inside ⇔ E ≥ bias). Exact where lanesExact
// holds over the pixels scanned.
struct Edges8 {
    __m512d row[3], dRow[3], dBlock[3], bias[3];
    [[gnu::always_inline]] RF_TARGET_AVX512 Edges8(const Setup& t, int64_t cx0, int64_t cy0,
                                                   int64_t step, FillRule rule) {
        const __m512d index = _mm512_set_pd(7, 6, 5, 4, 3, 2, 1, 0);
        for (int i = 0; i < 3; ++i) {
            const int a = (i + 1) % 3, b = (i + 2) % 3;
            const int64_t dx = t.x[b] - t.x[a], dy = t.y[b] - t.y[a];
            const int64_t bi = detail::ownsEdge(rule, dx, dy) ? 0 : 1;
            const int64_t e = dx * (cy0 - t.y[a]) - dy * (cx0 - t.x[a]);
            const double dEx = double(-dy * step);
            // Lane k: E + k·dEx, all integers below 2^51 (exact).
            row[i] =
                _mm512_add_pd(_mm512_set1_pd(double(e)), _mm512_mul_pd(index, _mm512_set1_pd(dEx)));
            dRow[i] = _mm512_set1_pd(double(dx * step));
            dBlock[i] = _mm512_set1_pd(8.0 * dEx);
            bias[i] = _mm512_set1_pd(double(bi));
        }
    }
    [[gnu::always_inline]] RF_TARGET_AVX512 __mmask8 covered(__m512d e0, __m512d e1,
                                                             __m512d e2) const {
        return _mm512_cmp_pd_mask(e0, bias[0], _CMP_GE_OQ) &
               _mm512_cmp_pd_mask(e1, bias[1], _CMP_GE_OQ) &
               _mm512_cmp_pd_mask(e2, bias[2], _CMP_GE_OQ);
    }
};

// The depth test of eight pixels of a row that t covers (cov) from their edge functions:
// the depth, the clip to [0,1], the encode and compare against the stored values, then the
// stores of the passing ones' depth and winner. Returns the passing pixels.
template <DepthFormat F, DepthCompare C> struct DepthLanes8 {
    __m512d invArea, z0, z1, z2;
    __m512i self;
    uint64_t clipped = 0, passed = 0, over = 0;
    [[gnu::always_inline]] RF_TARGET_AVX512 explicit DepthLanes8(const Setup& t)
        : invArea(_mm512_set1_pd(t.invArea)), z0(_mm512_set1_pd(t.z[0])),
          z1(_mm512_set1_pd(t.z[1])), z2(_mm512_set1_pd(t.z[2])),
          self(_mm512_set1_epi64(int64_t(reinterpret_cast<intptr_t>(&t)))) {}
    template <bool kBranches = true>
    [[gnu::always_inline]] RF_TARGET_AVX512 __mmask8 test(__m512d e0, __m512d e1, __m512d e2,
                                                          __mmask8 cov, bool depthWrite,
                                                          uint32_t* stored, const Setup** winner) {
        const __m512d l0 = _mm512_mul_pd(e0, invArea);
        const __m512d l1 = _mm512_mul_pd(e1, invArea);
        const __m512d l2 = _mm512_mul_pd(e2, invArea);
        const __m512d depth = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(l0, z0), _mm512_mul_pd(l1, z1)), _mm512_mul_pd(l2, z2));
        const __mmask8 inRange = _mm512_mask_cmp_pd_mask(
            _mm512_mask_cmp_pd_mask(cov, depth, _mm512_setzero_pd(), _CMP_GE_OQ), depth,
            _mm512_set1_pd(1.0), _CMP_LE_OQ);
        clipped += uint64_t(std::popcount(unsigned(cov & ~inRange)));
        const __m256i old = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(stored));
        const __m512d oldValue = storedLanes8<F>(old);
        const __m512d incoming = encodedLanes8<F>(_mm512_maskz_mov_pd(inRange, depth));
        __mmask8 pass;
        if constexpr (F == DepthFormat::Float32Reversed)
            pass = _mm512_mask_cmp_pd_mask(inRange, incoming, oldValue,
                                           C == DepthCompare::Less ? _CMP_GT_OQ : _CMP_GE_OQ);
        else
            pass = _mm512_mask_cmp_pd_mask(inRange, incoming, oldValue,
                                           C == DepthCompare::Less ? _CMP_LT_OQ : _CMP_LE_OQ);
        if (!kBranches || pass) {
            if (depthWrite)
                _mm256_mask_storeu_epi32(stored, pass, packLanes8<F>(incoming));
            const __m512i who = _mm512_loadu_si512(winner);
            passed += uint64_t(std::popcount(unsigned(pass)));
            over += uint64_t(std::popcount(unsigned(_mm512_mask_test_epi64_mask(pass, who, who))));
            _mm512_mask_storeu_epi64(winner, pass, self);
        }
        return pass;
    }
    [[gnu::always_inline]] void count(TileCounters& c, uint64_t fragments) const {
        c.fragments += fragments;
        c.depthClipped += clipped;
        c.depthTests += fragments - clipped;
        c.depthPassed += passed;
        c.overdraw += over;
    }
};

// A triangle whose pixels in the tile lie in G groups of eight lanes from r.x0 (r no wider
// than 8G): each row is G groups, starting at r.x0 rather than at a block (where such a
// triangle would often straddle one more), without a branch on the coverage. As scanInTile,
// the written bits are kept and the blocks' bounds are not refreshed (refreshed here, the
// grid's visibility took 6 % longer).
template <DepthFormat F, DepthCompare C, int G>
RF_TARGET_AVX512 void scanInTileRows8(const Setup& t, const PixelRect& r, int s, TileState& st,
                                      TileCounters& c) {
    const int64_t step = int64_t(1) << (s + 1);
    const int64_t half = int64_t(1) << s;
    if (!t.compact && !lanesExact(t, {r.x0, r.y0, r.x0 + 8 * G, r.y1}, step, half, 0))
        return scanInTile<int64_t, F, C>(t, r, s, st, c);
    const int tx = st.rect.x0, ty = st.rect.y0;
    const Edges8 edges(t, int64_t(r.x0) * step + half, int64_t(r.y0) * step + half, step,
                       st.fillRule);
    DepthLanes8<F, C> lanes(t);
    __mmask8 inside[G];
    for (int g = 0; g < G; ++g)
        inside[g] = __mmask8(0xffu >> std::clamp(8 * (g + 1) - r.width(), 0, 8));
    const int column = r.x0 - tx;                       // in the tile
    const int block0 = column >> 3, shift = column & 7; // the lanes' first block, lane 0's bit
    __m512d e0 = edges.row[0], e1 = edges.row[1], e2 = edges.row[2];
    uint64_t fragments = 0;
    for (int py = r.y0; py < r.y1; ++py) {
        __m512d g0 = e0, g1 = e1, g2 = e2;
        for (int g = 0; g < G; ++g) {
            const __mmask8 cov = edges.covered(g0, g1, g2) & inside[g];
            fragments += uint64_t(std::popcount(unsigned(cov)));
            const int offset = (py - ty) * kTile + column + 8 * g;
            const unsigned pass = lanes.template test<false>(
                g0, g1, g2, cov, st.depthWrite, st.stored + offset, st.winner + offset);
            if (st.depthWrite) {
                // The pixels' bits in the two blocks the group reaches.
                const int b = ((py - ty) >> 3) * (kTile / 8) + block0 + g;
                const int bit = 8 * ((py - ty) & 7);
                const unsigned bits = pass << shift;
                st.written[b] |= uint64_t(bits & 0xffu) << bit;
                st.written[b + 1] |= uint64_t(bits >> 8) << bit;
            }
            if (G > 1) {
                g0 = _mm512_add_pd(g0, edges.dBlock[0]);
                g1 = _mm512_add_pd(g1, edges.dBlock[1]);
                g2 = _mm512_add_pd(g2, edges.dBlock[2]);
            }
        }
        e0 = _mm512_add_pd(e0, edges.dRow[0]);
        e1 = _mm512_add_pd(e1, edges.dRow[1]);
        e2 = _mm512_add_pd(e2, edges.dRow[2]);
    }
    lanes.count(c, fragments);
}

template <DepthFormat F, DepthCompare C>
RF_TARGET_AVX512 void scanInTileBlocks8(const Setup& t, const PixelRect& r, int s, TileState& st,
                                        TileCounters& c) {
    const int64_t step = int64_t(1) << (s + 1);
    const int64_t half = int64_t(1) << s;
    const int tx = st.rect.x0, ty = st.rect.y0;
    // The blocks' columns over r: [bx0, bx1), in whole blocks of the tile.
    const int bx0 = tx + ((r.x0 - tx) & ~7), bx1 = tx + ((r.x1 - tx + 7) & ~7);
    if (r.width() <= 8)
        return scanInTileRows8<F, C, 1>(t, r, s, st, c);
    if (!t.compact && !lanesExact(t, {bx0, r.y0, bx1, r.y1}, step, half, 0))
        return scanInTile<int64_t, F, C>(t, r, s, st, c);
    const Edges8 edges(t, int64_t(bx0) * step + half, int64_t(r.y0) * step + half, step,
                       st.fillRule);
    __m512d rowE[3] = {edges.row[0], edges.row[1], edges.row[2]};
    DepthLanes8<F, C> lanes(t);
    const BlockReject<F, C> reject(t);
    const int cols = (bx1 - bx0) >> 3;
    const int col0 = (bx0 - tx) >> 3;
    // The lanes of the first and last block column inside r.
    const __mmask8 firstMask = __mmask8(0xffu << (r.x0 - bx0));
    const __mmask8 lastMask = __mmask8(0xffu >> (bx1 - r.x1));
    uint64_t rejected = 0; // per block of the tile (the bounds do not change until the end)
    if (reject.on)
        for (int by = (r.y0 - ty) >> 3; by <= (r.y1 - 1 - ty) >> 3; ++by)
            for (int j = 0; j < cols; ++j) {
                const int b = by * (kTile / 8) + col0 + j;
                if (reject.rejects(st.bound[b]))
                    rejected |= uint64_t(1) << b;
            }
    if (r.width() <= 16 && rejected == 0)
        return scanInTileRows8<F, C, 2>(t, r, s, st, c);
    uint64_t dirty = 0;
    uint64_t fragments = 0;
    // A triangle of one or two block columns keeps the written bits pixel by pixel; a wider
    // one covers most of the blocks it reaches, which then count as written whole (at worst a
    // refresh too many, where the bits were worth less than they cost).
    const bool track = cols <= 2;
    for (int py = r.y0; py < r.y1; ++py) {
        uint32_t* stored = st.stored + (py - ty) * kTile + (bx0 - tx);
        const Setup** winner = st.winner + (py - ty) * kTile + (bx0 - tx);
        const int blockRow = ((py - ty) >> 3) * (kTile / 8) + col0;
        __m512d e0 = rowE[0], e1 = rowE[1], e2 = rowE[2];
        for (int j = 0; j < cols; ++j) {
            __mmask8 cov = edges.covered(e0, e1, e2);
            if (j == 0)
                cov &= firstMask;
            if (j == cols - 1)
                cov &= lastMask;
            if (cov) {
                fragments += uint64_t(std::popcount(unsigned(cov)));
                const int b = blockRow + j;
                if (!((rejected >> b) & 1)) {
                    const __mmask8 pass =
                        lanes.test(e0, e1, e2, cov, st.depthWrite, stored + 8 * j, winner + 8 * j);
                    if (pass) {
                        if (st.depthWrite && track)
                            st.written[b] |= uint64_t(pass) << (8 * ((py - ty) & 7));
                        dirty |= uint64_t(1) << b;
                    }
                }
            }
            e0 = _mm512_add_pd(e0, edges.dBlock[0]);
            e1 = _mm512_add_pd(e1, edges.dBlock[1]);
            e2 = _mm512_add_pd(e2, edges.dBlock[2]);
        }
        rowE[0] = _mm512_add_pd(rowE[0], edges.dRow[0]);
        rowE[1] = _mm512_add_pd(rowE[1], edges.dRow[1]);
        rowE[2] = _mm512_add_pd(rowE[2], edges.dRow[2]);
    }
    for (; dirty; dirty &= dirty - 1) {
        const int b = std::countr_zero(dirty);
        if (!track && st.depthWrite)
            st.written[b] = ~uint64_t(0);
        if (st.written[b] == ~uint64_t(0))
            st.bound[b] = blockFarthest(blockOrigin(st, b), F == DepthFormat::Float32Reversed);
    }
    lanes.count(c, fragments);
}

#endif // RF_ZBUFFER_AVX2

// The perspective-correct (or screen-linear) weights of the caller's vertices 0, 1, 2 at
// pixel (px, py), computed exactly as detail::scanTriangle does for the fragment there.
template <class T>
inline void weightsAt(const Setup& t, const double invW[3], int px, int py, int s, bool perspective,
                      double b[3]) {
    const int64_t step = int64_t(1) << (s + 1);
    const int64_t half = int64_t(1) << s;
    const int64_t cx = int64_t(px) * step + half, cy = int64_t(py) * step + half;
    double l[3];
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, bb = (i + 2) % 3;
        const int64_t dx = t.x[bb] - t.x[a], dy = t.y[bb] - t.y[a];
        const T e = T(dx) * T(cy - t.y[a]) - T(dy) * T(cx - t.x[a]);
        l[i] = double(e) * t.invArea;
    }
    if (perspective) {
        const double q0 = l[0] * invW[0], q1 = l[1] * invW[1], q2 = l[2] * invW[2];
        const double inv = 1.0 / (q0 + q1 + q2);
        l[0] = q0 * inv;
        l[1] = q1 * inv;
        l[2] = q2 * inv;
    }
    b[0] = l[0];
    b[1] = t.swapped ? l[2] : l[1];
    b[2] = t.swapped ? l[1] : l[2];
}

struct FrameContext {
    const Mesh* mesh;
    Framebuffer* fb;
    const SurfaceShading* shading;
    DepthFormat format;
    bool reversedRange; ///< the mesh's depth is reversed (1 near): fb.depth gets 1 − decoded
    int subpixelBits;
    bool perspective;
    bool depthWrite;     ///< off: the depth plane keeps what it held (1 when the frame clears)
    double decimalScale; ///< 10^digits for the decimal depth format
    bool clear;          ///< pixels no fragment reached get the background: the frame clears
    Vec3f background;    ///< when clear
    bool gbuffer;        ///< fb.triangle gets each shaded pixel's triangle
    ZBufferPlanes planes; ///< the planes written besides colour
    uint64_t frame;      ///< this call's number, which the resolve's cache entries carry
    /// With clear and a usable ZBufferClearRecord: its flags, per pixel row tilesX of them
    /// (a row of a tile known to hold the cleared values is not cleared again); else null.
    uint8_t* clean;
    size_t tilesX;
};

// What the resolve looks up for a winning triangle (its id, colours, 1/w and unsnapped
// weights), kept per worker thread so that the runs of the triangle on the next rows of its
// band find it instead of gathering its vertices again: small triangles give a run or two per
// row, and the gather's cache misses were most of their resolve. The same values, so the
// same bytes; entries of an earlier call (whose setups may sit at the same addresses) are
// told apart by the call's number.
struct ResolveEntry {
    const Setup* key = nullptr;
    uint64_t frame = 0;
    int32_t id = -1;
    Vec3f faceColor{1.0f};
    double invW[3] = {1, 1, 1};  // the setup's vertex order
    double invWu[3] = {1, 1, 1}; // the caller's vertex order
    UnsnappedWeights unsnapped;
    Vec3 vc[3] = {Vec3(0.0), Vec3(0.0), Vec3(0.0)};
};
constexpr size_t kResolveEntries = 1024; // direct-mapped, by the setup's index in its array
std::atomic<uint64_t> resolveFrames{0};

ResolveEntry* resolveCache() {
    thread_local std::vector<ResolveEntry> cache(kResolveEntries);
    return cache.data();
}

inline size_t resolveSlot(const Setup* t) {
    return (reinterpret_cast<uintptr_t>(t) / sizeof(Setup)) & (kResolveEntries - 1);
}

// Pixels [x0, x1) of row y as a new framebuffer has them: background, far, no id, no overflow
// (and no triangle in the G-buffer, when there is one).
void clearRow(Framebuffer& fb, int y, int x0, int x1, Vec3f background) {
    fb.clearPixels(fb.index(x0, y), fb.index(x1, y), background);
}

// Above this many, the resolve prefetches each row's winners before shading it.
constexpr size_t kBandPrefetchBytes = 2 * 1024 * 1024;

// Longest run of pixels resolveRow handles at once (a tile row), plus lane padding.
constexpr int kRunBuffer = kTile + kMaxLanes;

// The weights weightsAt gives at pixels px0 … px0 + n − 1 of row py, into b0, b1, b2.
void runWeightsScalar(const Setup& t, const double invW[3], int px0, int n, int py, int s,
                      bool perspective, double* b0, double* b1, double* b2) {
    for (int k = 0; k < n; ++k) {
        double b[3];
        if (t.wide)
            weightsAt<Int128>(t, invW, px0 + k, py, s, perspective, b);
        else
            weightsAt<int64_t>(t, invW, px0 + k, py, s, perspective, b);
        b0[k] = b[0];
        b1[k] = b[1];
        b2[k] = b[2];
    }
}

// The unsnapped triangle's weights (UnsnappedWeights::at, perspective-corrected with the 1/w
// of the caller's vertices) at pixels px0 … px0 + n − 1 of row py.
void runUnsnappedScalar(const UnsnappedWeights& u, const double invW[3], int px0, int n, int py,
                        bool perspective, double* b0, double* b1, double* b2) {
    for (int k = 0; k < n; ++k) {
        double l[3];
        u.at(px0 + k, py, l);
        if (perspective) {
            const double q0 = l[0] * invW[0], q1 = l[1] * invW[1], q2 = l[2] * invW[2];
            const double inv = 1.0 / (q0 + q1 + q2);
            l[0] = q0 * inv;
            l[1] = q1 * inv;
            l[2] = q2 * inv;
        }
        b0[k] = l[0];
        b1[k] = l[1];
        b2[k] = l[2];
    }
}

// The resolve's lane loops (defined with the AVX2 path; declared for every build, so the
// resolve's body, which calls them only when its kLanes is true, compiles everywhere).
template <int W>
bool weightsLanes(const Setup& t, const double invW[3], int px0, int n, int py, int s,
                  bool perspective, double* b0, double* b1, double* b2);
template <int W>
void unsnappedLanes(const UnsnappedWeights& u, const double invW[3], int px0, int n, int py,
                    bool perspective, double* b0, double* b1, double* b2);
template <int W>
void vertexColorLanes(const double* b0, const double* b1, const double* b2, const Vec3 vc[3], int n,
                      int room, Vec3f* color);
template <int W>
void decodeDepthLanes(DepthFormat format, const uint32_t* from, int n, bool reversedRange,
                      double decimalScale, double* depth);

#if RF_ZBUFFER_AVX2
// runWeightsScalar W pixels at a time, exact: along the row each edge function is E + k·D with
// integers E, D; while |E| + (n + W − 1)·|D| < 2^52 every lane's E + k·D is an integer below
// 2^52, which double holds exactly, so each lane computes double(E_k) · invArea and the
// perspective division as weightsAt does (no fused multiply-add). False when the run is
// outside that range (the caller then uses runWeightsScalar); b0, b1, b2 hold n rounded up to
// a multiple of W entries.
template <int W>
[[gnu::always_inline]] inline bool weightsLanes(const Setup& t, const double invW[3], int px0,
                                                int n, int py, int s, bool perspective, double* b0,
                                                double* b1, double* b2) {
    using D = typename Lanes<W>::D;
    if (t.wide)
        return false;
    const int64_t step = int64_t(1) << (s + 1);
    const int64_t half = int64_t(1) << s;
    const int64_t cx = int64_t(px0) * step + half, cy = int64_t(py) * step + half;
    double e[3], d[3];
    for (int i = 0; i < 3; ++i) {
        const int a = (i + 1) % 3, bb = (i + 2) % 3;
        const int64_t dx = t.x[bb] - t.x[a], dy = t.y[bb] - t.y[a];
        const int64_t edge = dx * (cy - t.y[a]) - dy * (cx - t.x[a]);
        e[i] = double(edge);
        d[i] = -double(dy) * double(step); // exact: step is a power of two
        if (std::abs(e[i]) + double(n + W) * std::abs(d[i]) >= 0x1p52)
            return false;
    }
    const double invArea = t.invArea;
    double* out1 = t.swapped ? b2 : b1;
    double* out2 = t.swapped ? b1 : b2;
    for (int k = 0; k < n; k += W) {
        const D kk = double(k) + Lanes<W>::index;
        D l0 = (e[0] + kk * d[0]) * invArea;
        D l1 = (e[1] + kk * d[1]) * invArea;
        D l2 = (e[2] + kk * d[2]) * invArea;
        if (perspective) {
            const D q0 = l0 * invW[0], q1 = l1 * invW[1], q2 = l2 * invW[2];
            const D inv = 1.0 / (q0 + q1 + q2);
            l0 = q0 * inv;
            l1 = q1 * inv;
            l2 = q2 * inv;
        }
        std::memcpy(b0 + k, &l0, sizeof l0);
        std::memcpy(out1 + k, &l1, sizeof l1);
        std::memcpy(out2 + k, &l2, sizeof l2);
    }
    return true;
}

// runUnsnappedScalar W pixels at a time: per lane the same IEEE operations in the same order
// (the centre double(px) + 0.5 is exact either way; no fused multiply-add).
template <int W>
[[gnu::always_inline]] inline void unsnappedLanes(const UnsnappedWeights& u, const double invW[3],
                                                  int px0, int n, int py, bool perspective,
                                                  double* b0, double* b1, double* b2) {
    using D = typename Lanes<W>::D;
    const double cy = double(py) + 0.5;
    double rowTerm[3];
    for (int j = 0; j < 3; ++j)
        rowTerm[j] = u.ex[j] * (cy - u.ya[j]);
    const double inv2 = u.invArea2;
    for (int k = 0; k < n; k += W) {
        const D cx = (double(px0 + k) + Lanes<W>::index) + 0.5;
        D l0 = (rowTerm[0] - u.ey[0] * (cx - u.xa[0])) * inv2;
        D l1 = (rowTerm[1] - u.ey[1] * (cx - u.xa[1])) * inv2;
        D l2 = (rowTerm[2] - u.ey[2] * (cx - u.xa[2])) * inv2;
        if (perspective) {
            const D q0 = l0 * invW[0], q1 = l1 * invW[1], q2 = l2 * invW[2];
            const D inv = 1.0 / (q0 + q1 + q2);
            l0 = q0 * inv;
            l1 = q1 * inv;
            l2 = q2 * inv;
        }
        std::memcpy(b0 + k, &l0, sizeof l0);
        std::memcpy(b1 + k, &l1, sizeof l1);
        std::memcpy(b2 + k, &l2, sizeof l2);
    }
}

// Bit i set where w[i] (i < width ≤ 64) starts a run: i = 0 or w[i] ≠ w[i − 1]. Reads
// w[0 .. 63] whatever the width.
RF_TARGET_AVX512 uint64_t runStarts8(const Setup* const* w, int width) {
    uint64_t starts = 0;
    for (int g = 0; g < 8; ++g) {
        const __m512i cur = _mm512_loadu_si512(w + 8 * g);
        // w[8g − 1 .. 8g + 6]; for g = 0 lane 0 is zero, and bit 0 is set below
        const __m512i left =
            g == 0 ? _mm512_maskz_expandloadu_epi64(0xfe, w) : _mm512_loadu_si512(w + 8 * g - 1);
        starts |= uint64_t(_mm512_cmpneq_epi64_mask(cur, left)) << (8 * g);
    }
    const uint64_t inside = width >= 64 ? ~uint64_t(0) : (uint64_t(1) << width) - 1;
    return (starts | 1) & inside;
}

// Channels r, g, b of W pixels as W Vec3fs in two vectors: lo the first floats (16 of 24, 8
// of 12), hi the rest.
template <int W> struct Interleaved;
template <> struct Interleaved<4> {
    typedef float Lo __attribute__((vector_size(32)));
    typedef float Hi __attribute__((vector_size(16)));
    Lo lo;
    Hi hi;
    [[gnu::always_inline]] Interleaved(Lanes<4>::F r, Lanes<4>::F g, Lanes<4>::F b) {
        const Lo rg = __builtin_shufflevector(r, g, 0, 1, 2, 3, 4, 5, 6, 7);
        const Lo bb = __builtin_shufflevector(b, b, 0, 1, 2, 3, 4, 5, 6, 7);
        // r_p at p, g_p at 4 + p, b_p at 8 + p of (rg, bb)
        lo = __builtin_shufflevector(rg, bb, 0, 4, 8, 1, 5, 9, 2, 6);
        hi = __builtin_shufflevector(rg, bb, 10, 3, 7, 11);
    }
};
template <> struct Interleaved<8> {
    typedef float Lo __attribute__((vector_size(64)));
    typedef float Hi __attribute__((vector_size(32)));
    Lo lo;
    Hi hi;
    [[gnu::always_inline]] Interleaved(Lanes<8>::F r, Lanes<8>::F g, Lanes<8>::F b) {
        const Lo rg =
            __builtin_shufflevector(r, g, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        const Lo bb =
            __builtin_shufflevector(b, b, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        // r_p at p, g_p at 8 + p, b_p at 16 + p of (rg, bb)
        lo =
            __builtin_shufflevector(rg, bb, 0, 8, 16, 1, 9, 17, 2, 10, 18, 3, 11, 19, 4, 12, 20, 5);
        hi = __builtin_shufflevector(rg, bb, 13, 21, 6, 14, 22, 7, 15, 23);
    }
};

// color[k] = Vec3f(b0[k]·vc[0] + b1[k]·vc[1] + b2[k]·vc[2]) for k < n, W pixels at a time:
// per channel the same products and sums in the same order as the Vec3 expression, then the
// same rounding to float. The pixels are stored W at a time as two vectors. color[n .. room)
// (room ≥ n) may be written with anything: the caller writes them again later. A last group
// that does not fit in room ends the run with the group of its last W pixels when n ≥ W
// (which rewrites some pixels with the same values), and a shorter run without room is stored
// a pixel at a time.
template <int W>
[[gnu::always_inline]] inline void vertexColorLanes(const double* b0, const double* b1,
                                                    const double* b2, const Vec3 vc[3], int n,
                                                    int room, Vec3f* color) {
    using D = typename Lanes<W>::D;
    using F = typename Lanes<W>::F;
    using Lo = typename Interleaved<W>::Lo;
    using Hi = typename Interleaved<W>::Hi;
    static_assert(sizeof(Vec3f) == 12 && sizeof(Lo) + sizeof(Hi) == size_t(W) * 12);
    const auto group = [&](int k, F ch[3]) {
        D l0, l1, l2;
        std::memcpy(&l0, b0 + k, sizeof l0);
        std::memcpy(&l1, b1 + k, sizeof l1);
        std::memcpy(&l2, b2 + k, sizeof l2);
        for (int c = 0; c < 3; ++c)
            ch[c] = __builtin_convertvector(l0 * vc[0][c] + l1 * vc[1][c] + l2 * vc[2][c], F);
    };
    const auto store = [&](int k, F ch[3]) {
        const Interleaved<W> v(ch[0], ch[1], ch[2]);
        char* out = reinterpret_cast<char*>(color + k);
        std::memcpy(out, &v.lo, sizeof v.lo);
        std::memcpy(out + sizeof(Lo), &v.hi, sizeof v.hi);
    };
    F ch[3];
    if (n < W && room < W) {
        group(0, ch);
        for (int j = 0; j < n; ++j)
            color[j] = Vec3f(ch[0][j], ch[1][j], ch[2][j]);
        return;
    }
    int k = 0;
    for (; k + W <= n; k += W) {
        group(k, ch);
        store(k, ch);
    }
    if (k < n) {
        const int at = k + W <= room ? k : n - W;
        group(at, ch);
        store(at, ch);
    }
}

// The depth plane's values of n stored depths: decodeDepth of each (then 1 − it for a
// reversed range), W at a time, the same IEEE operations per lane as per value.
template <int W>
[[gnu::always_inline]] inline void decodeDepthLanes(DepthFormat format, const uint32_t* from, int n,
                                                    bool reversedRange, double decimalScale,
                                                    double* depth) {
    using D = typename Lanes<W>::D;
    using F = typename Lanes<W>::F;
    using I = typename Lanes<W>::I;
    for (int k = 0; k < n; k += W) {
        I raw;
        std::memcpy(&raw, from + k, sizeof raw);
        D v;
        switch (format) {
        case DepthFormat::Unorm16: v = __builtin_convertvector(raw, D) / 65535.0; break;
        case DepthFormat::Unorm24: v = __builtin_convertvector(raw, D) / 16777215.0; break;
        case DepthFormat::Float32: v = __builtin_convertvector((F)raw, D); break;
        case DepthFormat::Float32Reversed: v = 1.0 - __builtin_convertvector((F)raw, D); break;
        case DepthFormat::Decimal: v = __builtin_convertvector(raw, D) / decimalScale; break;
        }
        if (reversedRange)
            v = 1.0 - v;
        const int m = std::min(W, n - k);
        if (m == W)
            std::memcpy(depth + k, &v, sizeof v);
        else
            for (int j = 0; j < m; ++j)
                depth[k + j] = v[j];
    }
}

#endif

// Bit i set where pixel x0 + i of row py of the tile starts a run of one winner (or of none):
// found without a branch per pixel, so a run's end costs no mispredicted loop exit.
template <int W> [[gnu::always_inline]] inline uint64_t runStarts(const TileState& st, int py) {
    const Setup* const* w = st.winner + (py - st.rect.y0) * kTile;
    const int width = st.rect.width();
#if RF_ZBUFFER_AVX2
    if constexpr (W == 8)
        return runStarts8(w, width);
#endif
    uint64_t starts = 1;
    for (int i = 1; i < width; ++i)
        starts |= uint64_t(w[i] != w[i - 1]) << i;
    return starts;
}

// What the resolve needs of winning triangle t (its id, colours, 1/w and unsnapped weights),
// from the worker's cache, filled from the mesh on t's first run in this call.
template <SurfaceShading::Kind K>
[[gnu::always_inline]] inline const ResolveEntry&
resolveEntry(const FrameContext& f, ResolveEntry* cache, const Setup* t) {
    constexpr bool kWeights =
        K == SurfaceShading::Kind::VertexColors || K == SurfaceShading::Kind::Custom;
    ResolveEntry& c = cache[resolveSlot(t)];
    if (c.key == t && c.frame == f.frame)
        return c;
    const Mesh& mesh = *f.mesh;
    const size_t face = t->face;
    const uint32_t* v = &mesh.indices[3 * face];
    c.key = t;
    c.frame = f.frame;
    c.id = mesh.faceIds.empty() ? int32_t(face) : int32_t(mesh.faceIds[face]);
    // Every field this kind reads is set: the entry may hold another call's triangle of
    // another kind.
    c.faceColor =
        K == SurfaceShading::Kind::FaceColors ? Vec3f(mesh.faceColors[face]) : Vec3f(1.0f);
    if constexpr (K == SurfaceShading::Kind::VertexColors)
        for (int k = 0; k < 3; ++k)
            c.vc[k] = mesh.colors[v[k]];
    if constexpr (kWeights) {
        const Vec4* pos = mesh.positions.data();
        const Vec4 &p0 = pos[v[0]], &p1 = pos[v[1]], &p2 = pos[v[2]];
        c.unsnapped.set(p0.x, p0.y, p1.x, p1.y, p2.x, p2.y);
        if (f.perspective) {
            c.invWu[0] = 1.0 / p0.w;
            c.invWu[1] = 1.0 / p1.w;
            c.invWu[2] = 1.0 / p2.w;
            c.invW[0] = c.invWu[0];
            c.invW[1] = t->swapped ? c.invWu[2] : c.invWu[1];
            c.invW[2] = t->swapped ? c.invWu[1] : c.invWu[2];
        } else {
            for (int k = 0; k < 3; ++k)
                c.invW[k] = c.invWu[k] = 1.0;
        }
    }
    return c;
}

// Shades pixels [px, px + n) of row py (n ≤ kTile), all won by t (whose entry is e): colour
// with t's weights there, depth from the tile's stored value, id, overflow and the G-buffer.
// The colours of pixels [px + n, px + room) may be written with anything (the row's later
// runs write them again).
// W: the lane loops' width (0: none, 4: AVX2, 8: AVX-512), inlined here; the callers are
// compiled once per entry point below, whose target attribute decides the code.
template <SurfaceShading::Kind K, int W>
[[gnu::always_inline]] inline void shadeRun(const FrameContext& f, const TileState& st,
                                            const Setup& t, const ResolveEntry& e, int py, int px,
                                            int n, int room, bool overflowCleared) {
    constexpr bool kWeights =
        K == SurfaceShading::Kind::VertexColors || K == SurfaceShading::Kind::Custom;
    constexpr bool kLanes = W > 0;
    Framebuffer& fb = *f.fb;
    alignas(64) double b0[kRunBuffer], b1[kRunBuffer], b2[kRunBuffer];
    const size_t at = fb.index(px, py);
    const size_t face = t.face;
    if constexpr (kWeights) {
        // The attributes follow the unsnapped triangle; the snapped one's weights only when
        // the unsnapped triangle has no area.
        if (e.unsnapped.usable()) {
            if constexpr (kLanes)
                unsnappedLanes<W>(e.unsnapped, e.invWu, px, n, py, f.perspective, b0, b1, b2);
            else
                runUnsnappedScalar(e.unsnapped, e.invWu, px, n, py, f.perspective, b0, b1, b2);
        } else {
            bool done = false;
            if constexpr (kLanes)
                done = weightsLanes<W>(t, e.invW, px, n, py, f.subpixelBits, f.perspective, b0, b1,
                                       b2);
            if (!done)
                runWeightsScalar(t, e.invW, px, n, py, f.subpixelBits, f.perspective, b0, b1, b2);
        }
    }
    Vec3f* color = &fb.color[at];
    uint8_t* overflow = f.planes.overflow ? &fb.overflow[at] : nullptr;
    if constexpr (K == SurfaceShading::Kind::VertexColors) {
        const Vec3* vc = e.vc;
        if constexpr (kLanes)
            vertexColorLanes<W>(b0, b1, b2, vc, n, room, color);
        else
            for (int k = 0; k < n; ++k)
                color[k] = Vec3f(b0[k] * vc[0] + b1[k] * vc[1] + b2[k] * vc[2]);
        if (overflow && !overflowCleared)
            std::fill(overflow, overflow + n, uint8_t(0));
    } else if constexpr (K == SurfaceShading::Kind::Custom) {
        for (int k = 0; k < n; ++k) {
            bool over = false;
            color[k] = f.shading->custom(face, b0[k], b1[k], b2[k], &over);
            if (overflow)
                overflow[k] = over ? 1 : 0;
        }
    } else {
        std::fill(color, color + n, e.faceColor);
        if (overflow && !overflowCleared)
            std::fill(overflow, overflow + n, uint8_t(0));
    }
    double* depth = f.planes.depth ? &fb.depth[at] : nullptr;
    const uint32_t* from = st.stored + (py - st.rect.y0) * kTile + (px - st.rect.x0);
    if (!depth) {
        // left out: nothing after the visibility reads it
    } else if (!f.depthWrite) {
        if (f.clear)
            std::fill(depth, depth + n, 1.0);
    } else if constexpr (kLanes) {
        decodeDepthLanes<W>(f.format, from, n, f.reversedRange, f.decimalScale, depth);
    } else {
        switch (f.format) {
        case DepthFormat::Unorm16:
            for (int k = 0; k < n; ++k)
                depth[k] = double(from[k]) / 65535.0;
            break;
        case DepthFormat::Unorm24:
            for (int k = 0; k < n; ++k)
                depth[k] = double(from[k]) / 16777215.0;
            break;
        case DepthFormat::Float32:
            for (int k = 0; k < n; ++k)
                depth[k] = double(std::bit_cast<float>(from[k]));
            break;
        case DepthFormat::Float32Reversed:
            for (int k = 0; k < n; ++k)
                depth[k] = 1.0 - double(std::bit_cast<float>(from[k]));
            break;
        case DepthFormat::Decimal:
            for (int k = 0; k < n; ++k)
                depth[k] = double(from[k]) / f.decimalScale;
            break;
        }
        if (f.reversedRange)
            for (int k = 0; k < n; ++k)
                depth[k] = 1.0 - depth[k];
    }
    if (f.planes.primId)
        std::fill(&fb.primId[at], &fb.primId[at] + n, e.id);
    if (f.gbuffer)
        std::fill(&fb.triangle[at], &fb.triangle[at] + n, int32_t(face));
}

// Shades every pixel of row py of the tile that a fragment passed, once, with the winner's
// weights, a run of pixels with the same winner at a time: what depends only on the winning
// triangle (its 1/w, vertex colours, id) is looked up once per run, and the weights along the
// run are computed together. With f.clear the pixels no fragment reached are cleared.
template <SurfaceShading::Kind K, int W>
[[gnu::always_inline]] inline uint64_t resolveRowBody(const FrameContext& f, const TileState& st,
                                                      int py, bool prefetch) {
    Framebuffer& fb = *f.fb;
    const Mesh& mesh = *f.mesh;
    const Vec4* pos = mesh.positions.data();
    const uint32_t* indices = mesh.indices.data();
    uint64_t shaded = 0;
    const Setup* last = nullptr;
    ResolveEntry* const cache = resolveCache();
    const ResolveEntry* e = nullptr; // last's
    const Setup* const* winner = st.winner + (py - st.rect.y0) * kTile - st.rect.x0;
    if (K == SurfaceShading::Kind::VertexColors && prefetch) {
        // Small triangles give a new winner every pixel or two, and each needs its setup, its
        // indices, then its vertices: a chain of cache misses. Walking a row once per link
        // first lets the misses of different winners overlap (where the setups fit in the
        // cache, the walks cost more than they save). The walks run ahead of the resolve:
        // the indices two rows ahead, the vertices (whose indices arrived meanwhile) one row
        // ahead, so a row's time passes between each fetch and its use.
        const auto cached = [&](const Setup* t) {
            const ResolveEntry& c = cache[resolveSlot(t)];
            return c.key == t && c.frame == f.frame;
        };
        const uint32_t* faceIds = mesh.faceIds.empty() ? nullptr : mesh.faceIds.data();
        const auto fetchIndices = [&](int row) {
            const Setup* const* w = st.winner + (row - st.rect.y0) * kTile;
            for (uint64_t m = runStarts<W>(st, row); m; m &= m - 1)
                if (const Setup* t = w[std::countr_zero(m)]; t && !cached(t)) {
                    __builtin_prefetch(&indices[3 * size_t(t->face)]);
                    if (faceIds)
                        __builtin_prefetch(&faceIds[t->face]);
                }
        };
        const auto fetchVertices = [&](int row) {
            const Setup* const* w = st.winner + (row - st.rect.y0) * kTile;
            for (uint64_t m = runStarts<W>(st, row); m; m &= m - 1)
                if (const Setup* t = w[std::countr_zero(m)]; t && !cached(t)) {
                    const uint32_t* v = &indices[3 * size_t(t->face)];
                    for (int k = 0; k < 3; ++k) {
                        __builtin_prefetch(&mesh.colors[v[k]]);
                        __builtin_prefetch(&pos[v[k]]);
                    }
                }
        };
        if (py == st.rect.y0) {
            fetchIndices(py);
            if (py + 1 < st.rect.y1)
                fetchIndices(py + 1);
            fetchVertices(py);
        }
        if (py + 2 < st.rect.y1)
            fetchIndices(py + 2);
        if (py + 1 < st.rect.y1)
            fetchVertices(py + 1);
    }
    // The row of the tile is known to hold the cleared values (background, far, no id, no
    // overflow): only the pixels won are written.
    uint8_t* const clean =
        f.clean ? &f.clean[size_t(py) * f.tilesX + size_t(st.rect.x0 / kTile)] : nullptr;
    const bool wasClean = clean && *clean;
    // When the frame clears, every pixel of the row is written below; the kinds that never
    // overflow then clear the row's flags in one call rather than one per run.
    const bool overflowCleared = K != SurfaceShading::Kind::Custom && f.clear;
    if (overflowCleared && !wasClean && f.planes.overflow)
        std::memset(&fb.overflow[fb.index(st.rect.x0, py)], 0, size_t(st.rect.width()));
    const int x0 = st.rect.x0;
    uint64_t starts = runStarts<W>(st, py);
    while (starts) {
        const int px = x0 + std::countr_zero(starts);
        starts &= starts - 1;
        const int end = starts ? x0 + std::countr_zero(starts) : st.rect.x1;
        const Setup* t = winner[px];
        if (!t) {
            if (f.clear && !wasClean)
                clearRow(fb, py, px, end, f.background);
            continue;
        }
        shaded += uint64_t(end - px);
        if (t != last) {
            last = t;
            e = &resolveEntry<K>(f, cache, t);
        }
        // Every pixel after the run is written again by a later run of the row, unless it is
        // neither won nor cleared.
        const int room = f.clear && !wasClean ? st.rect.x1 - px : end - px;
        if (W == 8 && end - px <= 4) // eight lanes would compute mostly padding
            shadeRun<K, W == 8 ? 4 : W>(f, st, *t, *e, py, px, end - px, room, overflowCleared);
        else
            shadeRun<K, W>(f, st, *t, *e, py, px, end - px, room, overflowCleared);
    }
    if (clean)
        *clean = shaded == 0 ? 1 : 0;
    return shaded;
}

template <SurfaceShading::Kind K>
uint64_t resolveRow(const FrameContext& f, const TileState& st, int py, bool prefetch) {
    return resolveRowBody<K, 0>(f, st, py, prefetch);
}

#if RF_ZBUFFER_AVX2
template <SurfaceShading::Kind K>
RF_TARGET_AVX2 uint64_t resolveRowLanes(const FrameContext& f, const TileState& st, int py,
                                        bool prefetch) {
    return resolveRowBody<K, 4>(f, st, py, prefetch);
}
template <SurfaceShading::Kind K>
RF_TARGET_AVX512 uint64_t resolveRowLanes8(const FrameContext& f, const TileState& st, int py,
                                           bool prefetch) {
    return resolveRowBody<K, 8>(f, st, py, prefetch);
}
#endif

using ScanFn = void (*)(const Setup&, const PixelRect&, int, TileState&, TileCounters&);

// Whether the four-lane loops can run here (AVX2 without FMA, so no contraction changes a
// result).
bool lanesAvailable() {
#if RF_ZBUFFER_AVX2
    static const bool lanes = __builtin_cpu_supports("avx2");
    return lanes;
#else
    return false;
#endif
}

using ResolveFn = uint64_t (*)(const FrameContext&, const TileState&, int, bool);

bool lanes8Available() {
#if RF_ZBUFFER_AVX2
    static const bool lanes = __builtin_cpu_supports("avx512f") &&
                              __builtin_cpu_supports("avx512dq") &&
                              __builtin_cpu_supports("avx512vl");
    return lanes;
#else
    return false;
#endif
}

// The resolve with `lanes` lanes (0: one pixel at a time).
template <SurfaceShading::Kind K> ResolveFn pickResolve(int lanes) {
#if RF_ZBUFFER_AVX2
    if (lanes == 8)
        return &resolveRowLanes8<K>;
    if (lanes == 4)
        return &resolveRowLanes<K>;
#else
    (void)lanes;
#endif
    return &resolveRow<K>;
}

// The scan of a triangle: fast (spans where they apply), wide (128-bit edge functions) and
// pixels (the per-pixel loop: offset triangles, and the span loop's narrow fallback).
struct ScanFns {
    ScanFn fast, wide, pixels;
};

// lanes: 0 (one pixel at a time), 4 (AVX2 spans) or 8 (AVX-512 blocks).
template <DepthFormat F, DepthCompare C> void pickScan(int lanes, ScanFns& fns) {
    fns.pixels = &scanInTile<int64_t, F, C>;
    fns.fast = fns.pixels;
    fns.wide = &scanInTile<Int128, F, C>;
#if RF_ZBUFFER_AVX2
    // The span loop and its block reject are for the tests where a passing fragment only
    // brings the stored depth nearer (the blocks' farthest bound stays true).
    if constexpr ((C == DepthCompare::Less || C == DepthCompare::LessEqual) &&
                  F != DepthFormat::Decimal) {
        if (lanes == 8)
            fns.fast = &scanInTileBlocks8<F, C>;
        else if (lanes == 4)
            fns.fast = &scanInTileSpans<F, C>;
    }
#else
    (void)lanes;
#endif
}

template <DepthFormat F> void pickScanFor(DepthCompare compare, int lanes, ScanFns& fns) {
    switch (compare) {
    case DepthCompare::Never: return pickScan<F, DepthCompare::Never>(lanes, fns);
    case DepthCompare::Less: return pickScan<F, DepthCompare::Less>(lanes, fns);
    case DepthCompare::Equal: return pickScan<F, DepthCompare::Equal>(lanes, fns);
    case DepthCompare::LessEqual: return pickScan<F, DepthCompare::LessEqual>(lanes, fns);
    case DepthCompare::Greater: return pickScan<F, DepthCompare::Greater>(lanes, fns);
    case DepthCompare::NotEqual: return pickScan<F, DepthCompare::NotEqual>(lanes, fns);
    case DepthCompare::GreaterEqual: return pickScan<F, DepthCompare::GreaterEqual>(lanes, fns);
    case DepthCompare::Always: return pickScan<F, DepthCompare::Always>(lanes, fns);
    }
}

void scanFunctions(DepthFormat format, DepthCompare compare, int lanes, ScanFns& fns) {
    switch (format) {
    case DepthFormat::Unorm16: return pickScanFor<DepthFormat::Unorm16>(compare, lanes, fns);
    case DepthFormat::Unorm24: return pickScanFor<DepthFormat::Unorm24>(compare, lanes, fns);
    case DepthFormat::Float32: return pickScanFor<DepthFormat::Float32>(compare, lanes, fns);
    case DepthFormat::Float32Reversed:
        return pickScanFor<DepthFormat::Float32Reversed>(compare, lanes, fns);
    case DepthFormat::Decimal: return pickScanFor<DepthFormat::Decimal>(compare, lanes, fns);
    }
}

void checkInputs(const Mesh& mesh, const Framebuffer& fb, const ZBufferPlanes& planes) {
    if (fb.width < 0 || fb.height < 0)
        throw InputError("z-buffer: framebuffer size " + std::to_string(fb.width) + "x" +
                         std::to_string(fb.height) + " is negative");
    const size_t n = size_t(fb.width) * size_t(fb.height);
    if (fb.color.size() != n || fb.depth.size() != (planes.depth ? n : 0) ||
        fb.primId.size() != (planes.primId ? n : 0))
        throw InputError("z-buffer: framebuffer arrays do not match its size " +
                         std::to_string(fb.width) + "x" + std::to_string(fb.height));
    if (mesh.indices.size() % 3 != 0)
        throw InputError("z-buffer: mesh has " + std::to_string(mesh.indices.size()) +
                         " indices, not a multiple of 3");
    const size_t nv = mesh.vertexCount();
    const uint32_t* idx = mesh.indices.data();
    if (const size_t i = firstIndexAtLeast(idx, mesh.indices.size(), nv); i < mesh.indices.size())
        throw InputError("z-buffer: triangle " + std::to_string(i / 3) + " uses vertex " +
                         std::to_string(idx[i]) + " but the mesh has " + std::to_string(nv) +
                         " vertices");
    if (!mesh.faceIds.empty()) {
        if (mesh.faceIds.size() != mesh.triangleCount())
            throw InputError("z-buffer: mesh has " + std::to_string(mesh.faceIds.size()) +
                             " face ids for " + std::to_string(mesh.triangleCount()) +
                             " triangles");
        for (size_t f = 0; f < mesh.faceIds.size(); ++f)
            if (mesh.faceIds[f] > uint32_t(std::numeric_limits<int32_t>::max()))
                throw InputError("z-buffer: face id " + std::to_string(mesh.faceIds[f]) +
                                 " of triangle " + std::to_string(f) +
                                 " does not fit the int32 id buffer");
    } else if (mesh.triangleCount() > size_t(std::numeric_limits<int32_t>::max())) {
        throw InputError("z-buffer: too many triangles for the int32 id buffer");
    }
}

// One chunk of consecutive triangles, set up by one worker: its setups in mesh order and, per
// tile, the indices of the setups that may cover it.
struct Chunk {
    size_t begin = 0, end = 0;
    std::vector<Setup> setups;
    std::vector<std::vector<uint32_t>> bins;
    ZBufferCounters counters;
};

// What one worker keeps while it draws a band: the state of the tile it draws. Page-aligned,
// its arrays on cache lines: where the heap put it shifted with its size, and with it the
// grid's visibility by 5 % (8 bytes more in TileState: 23.1 → 24.1 ms at one thread).
struct alignas(4096) BandState {
    TileState tile;
};

// Band states handed to workers one at a time and kept from frame to frame.
class BandStates {
public:
    std::unique_ptr<BandState> take() {
        std::unique_ptr<BandState> band;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            if (!free_.empty()) {
                band = std::move(free_.back());
                free_.pop_back();
            }
        }
        if (!band)
            band = std::make_unique<BandState>();
        return band;
    }
    void give(std::unique_ptr<BandState> band) {
        const std::lock_guard<std::mutex> lock(mutex_);
        free_.push_back(std::move(band));
    }

private:
    std::mutex mutex_;
    std::vector<std::unique_ptr<BandState>> free_;
};

struct BandLease {
    explicit BandLease(BandStates& from) : states(from), band(from.take()) {}
    ~BandLease() { states.give(std::move(band)); }
    BandLease(const BandLease&) = delete;
    BandLease& operator=(const BandLease&) = delete;
    BandStates& states;
    std::unique_ptr<BandState> band;
};

} // namespace

struct ZBufferWorkspace::Impl {
    std::vector<SnappedVertex> snapped;
    std::vector<Chunk> chunks;
    BandStates bands;
};

ZBufferWorkspace::ZBufferWorkspace() : impl_(std::make_unique<Impl>()) {}
ZBufferWorkspace::~ZBufferWorkspace() = default;

ZBufferWorkspacePool::Lease::~Lease() {
    if (pool_ && workspace_) {
        const std::lock_guard<std::mutex> lock(pool_->mutex_);
        pool_->free_.push_back(std::move(workspace_));
    }
}

ZBufferWorkspacePool::Lease ZBufferWorkspacePool::acquire() {
    Lease lease;
    lease.pool_ = this;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!free_.empty()) {
            lease.workspace_ = std::move(free_.back());
            free_.pop_back();
        }
    }
    if (!lease.workspace_)
        lease.workspace_ = std::make_unique<ZBufferWorkspace>();
    return lease;
}

namespace {

// clearFramebuffer's pass over the pixels, on the planes fb has (sized already).
void clearPlanes(Framebuffer& fb, Vec3f background, int threads) {
    if (threads <= 0)
        threads = int(std::max(1u, std::thread::hardware_concurrency()));
    constexpr size_t kRows = 64;
    const size_t rows = size_t(std::max(0, fb.height)), width = size_t(std::max(0, fb.width));
    runBands((rows + kRows - 1) / kRows, threads, [&](size_t band) {
        fb.clearPixels(band * kRows * width, std::min(rows, (band + 1) * kRows) * width,
                       background);
    });
}

} // namespace

void clearFramebuffer(Framebuffer& fb, Vec3f background, int threads) {
    const size_t n = size_t(std::max(0, fb.width)) * size_t(std::max(0, fb.height));
    fb.color.resize(n);
    fb.depth.resize(n);
    fb.primId.resize(n);
    fb.overflow.resize(n);
    if (!fb.triangle.empty())
        fb.triangle.resize(n);
    clearPlanes(fb, background, threads);
}

void pixelWeights(const Mesh& screenMesh, size_t face, int px, int py, int subpixelBits,
                  bool perspective, double b[3]) {
    const Mesh& mesh = screenMesh;
    if (face >= mesh.triangleCount())
        throw InputError("G-buffer: triangle " + std::to_string(face) + " of a mesh of " +
                         std::to_string(mesh.triangleCount()) +
                         " (is it the mesh the visibility drew?)");
    const uint32_t* v = &mesh.indices[3 * face];
    for (int k = 0; k < 3; ++k)
        if (v[k] >= mesh.vertexCount())
            throw InputError("G-buffer: triangle " + std::to_string(face) + " uses vertex " +
                             std::to_string(v[k]) + " of " + std::to_string(mesh.vertexCount()));
    const Vec4 &p0 = mesh.positions[v[0]], &p1 = mesh.positions[v[1]], &p2 = mesh.positions[v[2]];
    // As resolveRow does for a run of one pixel.
    double invWu[3] = {1, 1, 1};
    if (perspective) {
        invWu[0] = 1.0 / p0.w;
        invWu[1] = 1.0 / p1.w;
        invWu[2] = 1.0 / p2.w;
    }
    UnsnappedWeights unsnapped;
    unsnapped.set(p0.x, p0.y, p1.x, p1.y, p2.x, p2.y);
    if (unsnapped.usable()) {
        runUnsnappedScalar(unsnapped, invWu, px, 1, py, perspective, &b[0], &b[1], &b[2]);
        return;
    }
    RasterSettings raster;
    raster.subpixelBits = subpixelBits;
    // Not culled, and a rect no triangle that won a pixel is outside of.
    const SetupContext sc =
        setupContext(raster, PixelRect{-(1 << 30), -(1 << 30), 1 << 30, 1 << 30}, false,
                     Winding::CounterClockwise);
    const SnappedVertex snapped[3] = {snapVertex(sc, p0), snapVertex(sc, p1), snapVertex(sc, p2)};
    const SnappedVertex* sv[3] = {&snapped[0], &snapped[1], &snapped[2]};
    Setup t;
    const bool bad = (snapped[0].flags | snapped[1].flags | snapped[2].flags) & kVertexBad;
    const Fate fate = bad ? Fate::Degenerate : prepare(sc, sv, uint32_t(face), t);
    if (fate == Fate::Degenerate || fate == Fate::Offscreen) {
        b[0] = b[1] = b[2] = 1.0 / 3.0; // no area either way: the z-buffer never draws it
        return;
    }
    const double invW[3] = {invWu[0], t.swapped ? invWu[2] : invWu[1],
                            t.swapped ? invWu[1] : invWu[2]};
    runWeightsScalar(t, invW, px, 1, py, subpixelBits, perspective, &b[0], &b[1], &b[2]);
}

void PixelWeightsCache::at(const Mesh& screenMesh, size_t face, int px, int py, int subpixelBits,
                           bool perspective, double b[3]) {
    if (mesh_ != &screenMesh || face != face_ || subpixelBits != bits_ ||
        perspective != perspective_) {
        pixelWeights(screenMesh, face, px, py, subpixelBits, perspective, b); // checks the face
        mesh_ = &screenMesh;
        face_ = face;
        bits_ = subpixelBits;
        perspective_ = perspective;
        const uint32_t* v = &screenMesh.indices[3 * face];
        const Vec4 &p0 = screenMesh.positions[v[0]], &p1 = screenMesh.positions[v[1]],
                   &p2 = screenMesh.positions[v[2]];
        invW_[0] = invW_[1] = invW_[2] = 1.0;
        if (perspective) {
            invW_[0] = 1.0 / p0.w;
            invW_[1] = 1.0 / p1.w;
            invW_[2] = 1.0 / p2.w;
        }
        unsnapped_.set(p0.x, p0.y, p1.x, p1.y, p2.x, p2.y);
        usable_ = unsnapped_.usable();
        return;
    }
    if (!usable_) { // the snapped triangle's weights
        pixelWeights(screenMesh, face, px, py, subpixelBits, perspective, b);
        return;
    }
    runUnsnappedScalar(unsnapped_, invW_, px, 1, py, perspective, &b[0], &b[1], &b[2]);
}

void renderZBuffer(const Mesh& screenMesh, Framebuffer& fb, const ZBufferSettings& settings,
                   const SurfaceShading& shading, ZBufferCounters& counters) {
    ZBufferWorkspace workspace;
    renderZBuffer(screenMesh, fb, settings, shading, counters, workspace);
}

void renderZBuffer(const Mesh& screenMesh, Framebuffer& fb, const ZBufferSettings& settings,
                   const FragmentShader& shade, ZBufferCounters& counters) {
    if (!shade)
        throw InputError("z-buffer: no fragment shader given");
    SurfaceShading shading;
    shading.kind = SurfaceShading::Kind::Custom;
    shading.mesh = &screenMesh;
    shading.custom = shade;
    renderZBuffer(screenMesh, fb, settings, shading, counters);
}

void renderZBuffer(const Mesh& screenMesh, Framebuffer& fb, const ZBufferSettings& settings,
                   const SurfaceShading& shading, ZBufferCounters& counters,
                   ZBufferWorkspace& workspace) {
    const Mesh& mesh = screenMesh;
    bool clear = settings.clearTo.has_value();
    // The record describes the framebuffer again only when this frame has run to its end.
    ZBufferClearRecord* const record = settings.clearRecord;
    ZBufferClearRecord known;
    if (record) {
        known = std::move(*record);
        record->forget();
    }
    const ZBufferPlanes planes = settings.planes;
    if (!planes.all() && !clear)
        throw InputError("z-buffer: a frame that leaves out planes must clear (clearTo)");
    if (clear && fb.width >= 0 && fb.height >= 0) {
        const size_t pixels = size_t(fb.width) * size_t(fb.height);
        const size_t depths = planes.depth ? pixels : 0, ids = planes.primId ? pixels : 0,
                     flags = planes.overflow ? pixels : 0;
        if (fb.color.size() != pixels || fb.depth.size() != depths || fb.primId.size() != ids ||
            fb.overflow.size() != flags)
            known.forget(); // arrays that were not the frame's: nothing known of them
        fb.color.resize(pixels);
        // A plane left out gives its memory back.
        const auto size = [](auto& plane, size_t n) {
            if (n == 0)
                std::decay_t<decltype(plane)>().swap(plane);
            else
                plane.resize(n);
        };
        size(fb.depth, depths);
        size(fb.primId, ids);
        size(fb.overflow, flags);
    }
    checkInputs(mesh, fb, planes);
    if (settings.threads < 0)
        throw InputError("z-buffer: threads must be >= 0, got " + std::to_string(settings.threads));
    if (shading.kind == SurfaceShading::Kind::Custom && !shading.custom)
        throw InputError("z-buffer: no fragment shader given");
    if (shading.kind == SurfaceShading::Kind::FaceColors)
        checkFaceColors(mesh);
    if (shading.kind == SurfaceShading::Kind::VertexColors)
        checkVertexColors(mesh);
    const size_t faces = mesh.triangleCount();
    const size_t n = size_t(fb.width) * size_t(fb.height);
    if (planes.overflow && fb.overflow.size() != n)
        fb.overflow.assign(n, 0);
    if (!settings.gbuffer) {
        fb.triangle.clear();
    } else {
        if (mesh.triangleCount() > size_t(std::numeric_limits<int32_t>::max()))
            throw InputError(
                "z-buffer: a G-buffer holds at most 2^31 − 1 triangles, the mesh has " +
                std::to_string(mesh.triangleCount()));
        if (fb.triangle.size() != n)
            fb.triangle.assign(n, -1);
        fb.gbufferSubpixelBits = settings.raster.subpixelBits;
        fb.gbufferPerspective = settings.raster.perspectiveCorrect;
    }
    const int s = settings.raster.subpixelBits;
    if (s < 0 || s > 16) { // setupTriangle's message for the first triangle, as it would fail
        if (faces == 0) {
            if (clear)
                clearPlanes(fb, *settings.clearTo, settings.threads);
            counters = ZBufferCounters{};
            return;
        }
        throw InputError("z-buffer: triangle 0: rasterizer: subpixel_bits must be in 0..16, "
                         "got " +
                         std::to_string(s));
    }

    PixelRect rect = PixelRect::ofSize(fb.width, fb.height);
    if (settings.raster.scissor)
        rect = rect.intersect(*settings.raster.scissor);
    if (rect.empty())
        rect = {0, 0, 0, 0};

    int threads = settings.threads;
    if (threads == 0)
        threads = int(std::max(1u, std::thread::hardware_concurrency()));
    // The tiles cover the drawn rect; with a scissor the rest is cleared beforehand. Either
    // way the depth buffer starts at the far plane.
    const bool startFar = clear;
    const bool reversedRange = mesh.depthRange == DepthRange::Reversed;
    if (clear && rect != PixelRect::ofSize(fb.width, fb.height)) {
        clearPlanes(fb, *settings.clearTo, threads);
        clear = false;
    }

    const int tilesX = (rect.width() + kTile - 1) / kTile;
    const int tilesY = (rect.height() + kTile - 1) / kTile;
    const size_t tileCount = size_t(tilesX) * size_t(tilesY);
    // The record applies to a frame that clears the whole framebuffer to its background with
    // the same planes; any other frame starts it afresh (nothing known).
    const bool recording = record && clear && fb.width > 0 && fb.height > 0;
    if (recording) {
        const size_t flags = size_t(tilesX) * size_t(fb.height);
        if (known.width != fb.width || known.height != fb.height ||
            known.background != *settings.clearTo || known.gbuffer != settings.gbuffer ||
            known.planes != planes || known.clean.size() != flags)
            known.clean.assign(flags, 0);
        known.width = fb.width;
        known.height = fb.height;
        known.background = *settings.clearTo;
        known.gbuffer = settings.gbuffer;
        known.planes = planes;
    }

    // Pass 1: set up, classify and bin every triangle once, in fixed chunks of consecutive
    // triangles. An error names the first bad triangle: chunks start in order, so every chunk
    // before a failing one runs to its end and the lowest failing chunk's error is rethrown.
    const size_t chunkCount =
        std::max<size_t>(1, std::min<size_t>(size_t(threads), (faces + 4095) / 4096));
    std::vector<Chunk>& chunks = workspace.impl_->chunks;
    if (chunks.size() < chunkCount)
        chunks.resize(chunkCount);
    const SetupContext sc =
        setupContext(settings.raster, rect, settings.cullBackFaces, settings.frontFace);
    const Vec4* positions = mesh.positions.data();
    const uint32_t* indices = mesh.indices.data();
    if (settings.format == DepthFormat::Decimal &&
        (settings.decimalDigits < 1 || settings.decimalDigits > kMaxDecimalDigits))
        throw InputError("z-buffer: decimal depth needs 1 to " + std::to_string(kMaxDecimalDigits) +
                         " digits, got " + std::to_string(settings.decimalDigits));
    const double decimalScale = std::pow(10.0, double(settings.decimalDigits));
    bool anyOffset = false;
    for (const Material& material : mesh.materials) {
        if (!std::isfinite(material.offsetFactor) || !std::isfinite(material.offsetUnits))
            throw InputError("z-buffer: polygon offset must be finite, got factor " +
                             std::to_string(material.offsetFactor) + ", units " +
                             std::to_string(material.offsetUnits));
        anyOffset = anyOffset || material.offsetFactor != 0.0 || material.offsetUnits != 0.0;
    }
    if (anyOffset && !mesh.faceMaterials.empty())
        for (size_t f = 0; f < faces; ++f)
            if (mesh.faceMaterials[f] >= mesh.materials.size())
                throw InputError("z-buffer: triangle " + std::to_string(f) + " has material " +
                                 std::to_string(mesh.faceMaterials[f]) + " of " +
                                 std::to_string(mesh.materials.size()));
    // Pass 0: every vertex snapped once (a vertex is shared by about six triangles), in fixed
    // chunks, so the result does not depend on the thread count.
    std::vector<SnappedVertex>& snappedVertices = workspace.impl_->snapped;
    snappedVertices.resize(mesh.vertexCount());
    SnappedVertex* const snapped = snappedVertices.data();
    parallelFor(mesh.vertexCount(), threads, [&](size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i)
            snapped[i] = snapVertex(sc, positions[i]);
    });
    runBands(chunkCount, threads, [&](size_t ci) {
        Chunk& ch = chunks[ci];
        ch.begin = faces * ci / chunkCount;
        ch.end = faces * (ci + 1) / chunkCount;
        ch.counters = ZBufferCounters{};
        ch.bins.resize(tileCount);
        for (std::vector<uint32_t>& bin : ch.bins)
            bin.clear();
        ch.setups.clear();
        ch.setups.reserve(ch.end - ch.begin);
        Setup t;
        for (size_t f = ch.begin; f < ch.end; ++f) {
            const SnappedVertex* v[3] = {&snapped[indices[3 * f]], &snapped[indices[3 * f + 1]],
                                         &snapped[indices[3 * f + 2]]};
            if ((v[0]->flags | v[1]->flags | v[2]->flags) & kVertexBad) {
                const Vec4 p[3] = {positions[indices[3 * f]], positions[indices[3 * f + 1]],
                                   positions[indices[3 * f + 2]]};
                try {
                    throwBadVertex(sc, p);
                } catch (const InputError& e) {
                    throw InputError("z-buffer: triangle " + std::to_string(f) + ": " + e.what());
                }
            }
            const Fate fate = prepare(sc, v, uint32_t(f), t);
            switch (fate) {
            case Fate::Degenerate: ++ch.counters.degenerate; continue;
            case Fate::Culled: ++ch.counters.culled; continue;
            case Fate::Offscreen: ++ch.counters.offscreen; continue;
            case Fate::RasterEmpty: ++ch.counters.rasterized; continue;
            case Fate::Raster: break;
            }
            ++ch.counters.rasterized;
            if (anyOffset) {
                const Material& material = mesh.materialOf(f);
                if (material.offsetFactor != 0.0 || material.offsetUnits != 0.0) {
                    // Reversed depth: farther is smaller, and the coarsest stored values are
                    // at the largest depth, as in the standard order.
                    t.offset = polygonOffset(
                        settings.format, material.offsetFactor, material.offsetUnits,
                        depthSlope(t.x, t.y, t.z, s), std::min({t.z[0], t.z[1], t.z[2]}),
                        std::max({t.z[0], t.z[1], t.z[2]}), settings.decimalDigits);
                    if (reversedRange)
                        t.offset = -t.offset;
                }
            }
            const uint32_t k = uint32_t(ch.setups.size());
            ch.setups.push_back(t);
            const int bx0 = (t.bounds.x0 - rect.x0) / kTile,
                      bx1 = (t.bounds.x1 - 1 - rect.x0) / kTile;
            const int by0 = (t.bounds.y0 - rect.y0) / kTile,
                      by1 = (t.bounds.y1 - 1 - rect.y0) / kTile;
            for (int by = by0; by <= by1; ++by)
                for (int bx = bx0; bx <= bx1; ++bx)
                    ch.bins[size_t(by) * size_t(tilesX) + size_t(bx)].push_back(k);
        }
    });
    ZBufferCounters total;
    total.trianglesIn = faces;
    for (size_t ci = 0; ci < chunkCount; ++ci)
        total += chunks[ci].counters;

    if (total.rasterized > 0) {
        const int lanes = !settings.vectorScan || !lanesAvailable()  ? 0
                          : settings.lanes >= 8 && lanes8Available() ? 8
                                                                     : 4;
        ScanFns scan;
        // Reversed depth stores larger values nearer: the test in depth terms is the mirrored
        // one on stored values (less → greater), and the buffer starts at 0.
        scanFunctions(settings.format,
                      reversedRange ? mirrored(settings.compare) : settings.compare, lanes, scan);
        FrameContext fc{&mesh,
                        &fb,
                        &shading,
                        settings.format,
                        reversedRange,
                        s,
                        settings.raster.perspectiveCorrect,
                        settings.depthWrite,
                        decimalScale,
                        clear,
                        settings.clearTo.value_or(Vec3f(0.0f)),
                        settings.gbuffer,
                        planes,
                        ++resolveFrames,
                        recording ? known.clean.data() : nullptr,
                        size_t(tilesX)};
        ResolveFn resolve = nullptr;
        switch (shading.kind) {
        case SurfaceShading::Kind::White:
            resolve = pickResolve<SurfaceShading::Kind::White>(lanes);
            break;
        case SurfaceShading::Kind::FaceColors:
            resolve = pickResolve<SurfaceShading::Kind::FaceColors>(lanes);
            break;
        case SurfaceShading::Kind::VertexColors:
            resolve = pickResolve<SurfaceShading::Kind::VertexColors>(lanes);
            break;
        case SurfaceShading::Kind::Custom:
            resolve = pickResolve<SurfaceShading::Kind::Custom>(lanes);
            break;
        }
        const DepthFormat format = settings.format;
        std::vector<ZBufferCounters> tileCounters(tileCount);
        const int digits = settings.decimalDigits;
        const uint32_t far = encodeDepth(format, reversedRange ? 0.0 : 1.0, digits);
        // Depth testing of tile ti's triangles in mesh order, from the stored depth the
        // framebuffer starts with.
        const auto drawTile = [&](TileState& st, size_t ti) {
            // Pixels outside the rect (partial tiles, padding) hold the nearest value, which is
            // never a block's farthest.
            const bool reversed = format == DepthFormat::Float32Reversed;
            const uint32_t nearest = reversed ? ~0u : 0u;
            if (st.rect.width() == kTile && st.rect.height() == kTile)
                std::fill(st.stored + kTile * kTile, std::end(st.stored), nearest); // padding
            else
                std::fill(std::begin(st.stored), std::end(st.stored), nearest);
            for (int py = st.rect.y0; py < st.rect.y1; ++py) {
                const int row = (py - st.rect.y0) * kTile - st.rect.x0;
                std::fill(st.winner + row + st.rect.x0, st.winner + row + st.rect.x1, nullptr);
                if (startFar) {
                    std::fill(st.stored + row + st.rect.x0, st.stored + row + st.rect.x1, far);
                    continue;
                }
                const double* depth = &fb.depth[fb.index(0, py)];
                for (int px = st.rect.x0; px < st.rect.x1; ++px)
                    st.stored[row + px] = depth[px] == 1.0 ? far
                                          : reversedRange
                                              ? encodeDepth(format, 1.0 - depth[px], digits)
                                              : encodeDepth(format, depth[px], digits);
            }
            // A frame that starts at the far plane has far as every block's farthest value
            // (and, for a partial tile, the nearest value outside the rect, never the
            // farthest: far when any of the block's pixels is inside).
            const int blocksX = (st.rect.width() + 7) / 8, blocksY = (st.rect.height() + 7) / 8;
            for (int b = 0; b < (kTile / 8) * (kTile / 8); ++b)
                st.bound[b] = startFar && b % (kTile / 8) < blocksX && b / (kTile / 8) < blocksY
                                  ? far
                                  : blockFarthest(blockOrigin(st, b), reversed);
            // At the far plane only the pixels outside the rect (nearest) are set.
            if (!startFar)
                std::fill(std::begin(st.written), std::end(st.written), ~uint64_t(0));
            else if (st.rect.width() == kTile && st.rect.height() == kTile)
                std::fill(std::begin(st.written), std::end(st.written), uint64_t(0));
            else
                for (int b = 0; b < (kTile / 8) * (kTile / 8); ++b) {
                    const int cols = std::clamp(st.rect.width() - 8 * (b % (kTile / 8)), 0, 8);
                    const int rows = std::clamp(st.rect.height() - 8 * (b / (kTile / 8)), 0, 8);
                    uint64_t inside = 0;
                    for (int y = 0; y < rows; ++y)
                        inside |= ((uint64_t(1) << cols) - 1) << (8 * y);
                    st.written[b] = ~inside;
                }
            TileCounters c;
            for (size_t ci = 0; ci < chunkCount; ++ci) {
                const Chunk& ch = chunks[ci];
                const Setup* setups = ch.setups.data();
                const std::vector<uint32_t>& bin = ch.bins[ti];
                for (size_t j = 0; j < bin.size(); ++j) {
                    // A tile's setups lie apart in the chunk's array, a cache miss each (a
                    // tenth of the soup's frame, waiting): fetched a few triangles ahead.
                    if (j + kSetupsAhead < bin.size())
                        prefetchSetup(&setups[bin[j + kSetupsAhead]]);
                    const Setup& t = setups[bin[j]];
                    const PixelRect r = t.bounds.intersect(st.rect);
                    // Offset triangles take the per-pixel loop (the span loop's block reject
                    // bounds the depth by the vertices').
                    (t.wide            ? scan.wide
                     : t.offset != 0.0 ? scan.pixels
                                       : scan.fast)(t, r, s, st, c);
                }
            }
            ZBufferCounters& tc = tileCounters[ti];
            tc.fragments = c.fragments;
            tc.depthClipped = c.depthClipped;
            tc.depthTests = c.depthTests;
            tc.depthPassed = c.depthPassed;
            tc.overdraw = c.overdraw;
        };
        // Pass 2: bands (a row of tiles) handed out as workers become free. A tile's pixels
        // belong to it alone, and it draws its triangles in mesh order, so the hand-out order
        // never shows. Each tile of a band is drawn and then resolved into the framebuffer at
        // once, in the one tile state the band reuses, whose depths and winners are still in
        // the cache (drawing a whole band first, a state per tile, and resolving it row by row
        // across: `sphere82k`'s visibility 12.7 ms against 11.4 at one thread). A band's rows
        // are one worker's, so no cache line of the framebuffer is written by two.
        runBands(size_t(tilesY), threads, [&](size_t ty) {
            const BandLease lease(workspace.impl_->bands);
            TileState& st = lease.band->tile;
            const int y0 = rect.y0 + int(ty) * kTile, y1 = std::min(rect.y1, y0 + kTile);
            size_t bandSetups = 0;
            for (int tx = 0; tx < tilesX; ++tx)
                for (size_t ci = 0; ci < chunkCount; ++ci)
                    bandSetups += chunks[ci].bins[ty * size_t(tilesX) + size_t(tx)].size();
            const bool prefetch = bandSetups * sizeof(Setup) > kBandPrefetchBytes;
            uint64_t shaded = 0;
            for (int tx = 0; tx < tilesX; ++tx) {
                const size_t ti = ty * size_t(tilesX) + size_t(tx);
                st.rect = {rect.x0 + tx * kTile, y0, std::min(rect.x1, rect.x0 + (tx + 1) * kTile),
                           y1};
                st.depthWrite = settings.depthWrite;
                st.decimalScale = decimalScale;
                st.fillRule = settings.raster.fillRule;
                bool any = false;
                for (size_t ci = 0; ci < chunkCount; ++ci)
                    any = any || !chunks[ci].bins[ti].empty();
                if (any) {
                    drawTile(st, ti);
                    for (int py = y0; py < y1; ++py)
                        shaded += resolve(fc, st, py, prefetch);
                } else if (clear) {
                    for (int py = y0; py < y1; ++py) {
                        uint8_t* const clean =
                            fc.clean ? &fc.clean[size_t(py) * fc.tilesX + size_t(tx)] : nullptr;
                        if (!clean || !*clean)
                            clearRow(fb, py, st.rect.x0, st.rect.x1, fc.background);
                        if (clean)
                            *clean = 1;
                    }
                }
            }
            tileCounters[ty * size_t(tilesX)].shaded = shaded;
        });
        for (const ZBufferCounters& c : tileCounters)
            total += c;
    } else if (clear) {
        clearPlanes(fb, *settings.clearTo, threads);
        if (recording)
            std::fill(known.clean.begin(), known.clean.end(), uint8_t(1));
    }
    counters = total;
    if (recording)
        *record = std::move(known);
}

} // namespace rf
