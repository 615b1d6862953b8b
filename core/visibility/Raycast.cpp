#include "core/visibility/Raycast.h"

#include "core/Error.h"
#include "core/raster/Tiles.h"
#include "core/visibility/ScreenTriangles.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rf {

namespace {

// A triangle ready for ray tests, vertices reordered to positive doubled area (y down) when
// `swapped`. Edge i runs from vertex i+1 to i+2 and is stored with its endpoints in canonical
// order: E_i(p) = s_i·(dx_i (p_y − ay_i) − dy_i (p_x − ax_i)).
struct RayTriangle {
    double ax[3], ay[3], dx[3], dy[3], s[3];
    double z[3], invW[3];
    PixelRect bounds; // pixels whose centres lie in the bounding box (unclamped in brute force)
    uint32_t face = 0;
    bool swapped = false;
    bool constZ = false; // the three depths are equal
    bool constW = false; // the three w are equal
};

bool lexLess(const Vec4& a, const Vec4& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

// False when the doubled area is zero or not finite.
bool prepare(const Vec4 in[3], uint32_t face, RayTriangle& t, double& area2) {
    Vec4 v[3] = {in[0], in[1], in[2]};
    area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
    if (!(area2 != 0.0) || !std::isfinite(area2))
        return false;
    t.face = face;
    t.swapped = area2 < 0.0;
    if (t.swapped)
        std::swap(v[1], v[2]);
    for (int i = 0; i < 3; ++i) {
        const Vec4& a = v[(i + 1) % 3];
        const Vec4& b = v[(i + 2) % 3];
        const bool flip = lexLess(b, a);
        const Vec4& c0 = flip ? b : a;
        const Vec4& c1 = flip ? a : b;
        t.ax[i] = c0.x;
        t.ay[i] = c0.y;
        t.dx[i] = c1.x - c0.x;
        t.dy[i] = c1.y - c0.y;
        t.s[i] = flip ? -1.0 : 1.0;
        t.z[i] = v[i].z;
        t.invW[i] = 1.0 / v[i].w;
    }
    t.constZ = t.z[0] == t.z[1] && t.z[1] == t.z[2];
    t.constW = t.invW[0] == t.invW[1] && t.invW[1] == t.invW[2];
    const double x0 = std::min({v[0].x, v[1].x, v[2].x}), x1 = std::max({v[0].x, v[1].x, v[2].x});
    const double y0 = std::min({v[0].y, v[1].y, v[2].y}), y1 = std::max({v[0].y, v[1].y, v[2].y});
    // Pixel p is a candidate when its centre p + ½ lies in [min, max]; clamp before int.
    const auto lo = [](double m) { return std::ceil(std::clamp(m - 0.5, -1e9, 1e9)); };
    const auto hi = [](double m) { return std::floor(std::clamp(m - 0.5, -1e9, 1e9)) + 1.0; };
    t.bounds = {int(lo(x0)), int(lo(y0)), int(hi(x1)), int(hi(y1))};
    return true;
}

// Screen-linear weights λ (of the oriented vertices) when the centre is in the closed
// triangle: a point on an edge or a vertex is inside (watertight: the same edge is evaluated
// to exactly opposite values from both sides, so no point between two triangles is missed,
// and a point on the mesh's outer boundary is hit).
inline bool inside(const RayTriangle& t, double px, double py, double e[3]) {
    for (int i = 0; i < 3; ++i) {
        e[i] = t.s[i] * (t.dx[i] * (py - t.ay[i]) - t.dy[i] * (px - t.ax[i]));
        if (!(e[i] >= 0.0))
            return false;
    }
    return true;
}

// The hit of ray (px, py) with t, if it is inside and its depth is in [0,1].
// Returns 0 miss, 1 hit, 2 covered but depth outside [0,1].
inline int hitOf(const RayTriangle& t, double px, double py, RayHit& h) {
    double e[3];
    if (!inside(t, px, py, e))
        return 0;
    const double sum = e[0] + e[1] + e[2];
    if (!(sum > 0.0) || !std::isfinite(sum))
        return 0;
    const double l0 = e[0] / sum, l1 = e[1] / sum, l2 = e[2] / sum;
    // A value equal at the three vertices is taken as is, so a constant depth or w (an
    // orthographic camera) compares exactly rather than through the rounding of Σ λ_i = 1.
    const double depth = t.constZ ? t.z[0] : l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2];
    if (!(depth >= 0.0 && depth <= 1.0))
        return 2;
    // 1/w is affine in screen space; perspective-correct b_i = (λ_i / w_i) / Σ λ_j / w_j.
    const double q0 = l0 * t.invW[0], q1 = l1 * t.invW[1], q2 = l2 * t.invW[2];
    const double invW = t.constW ? t.invW[0] : q0 + q1 + q2;
    h.hit = true;
    h.face = t.face;
    h.depth = depth;
    h.invW = invW;
    const double sumQ = q0 + q1 + q2;
    h.b[0] = q0 / sumQ;
    h.b[1] = (t.swapped ? q2 : q1) / sumQ;
    h.b[2] = (t.swapped ? q1 : q2) / sumQ;
    return 1;
}

// Nearer: larger 1/w, then smaller depth; equal: keep the earlier (lower face index).
inline bool nearer(const RayHit& a, const RayHit& b) {
    return a.invW > b.invW || (a.invW == b.invW && a.depth < b.depth);
}

} // namespace

bool pointInScreenTriangle(const Vec4 v[3], double px, double py, double lambda[3]) {
    RayTriangle t;
    double area2;
    if (!prepare(v, 0, t, area2))
        return false;
    double e[3];
    if (!inside(t, px, py, e))
        return false;
    const double sum = e[0] + e[1] + e[2];
    if (!(sum > 0.0))
        return false;
    lambda[0] = e[0] / sum;
    lambda[1] = (t.swapped ? e[2] : e[1]) / sum;
    lambda[2] = (t.swapped ? e[1] : e[2]) / sum;
    return true;
}

RayHit castRayBruteForce(const Mesh& mesh, int x, int y) {
    RayHit best;
    const double px = x + 0.5, py = y + 0.5;
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        RayTriangle t;
        double area2;
        if (!prepare(v, uint32_t(f), t, area2))
            continue;
        RayHit h;
        if (hitOf(t, px, py, h) == 1 && (!best.hit || nearer(h, best)))
            best = h;
    }
    return best;
}

void renderRaycast(const Mesh& mesh, Framebuffer& fb, const RaycastSettings& settings,
                   const FragmentShader& shade, RaycastCounters& counters) {
    const PixelRect rect = beginScreenDraw("raycast", mesh, fb, shade);
    const int threads = resolveThreads("raycast", settings.threads);
    if (settings.cellSize < 0)
        throw InputError("raycast: cell size must be >= 0, got " +
                         std::to_string(settings.cellSize));
    RaycastCounters c;
    const size_t faces = mesh.triangleCount();
    c.trianglesIn = faces;
    std::vector<RayTriangle> tris;
    tris.reserve(faces);
    for (size_t f = 0; f < faces; ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        RayTriangle t;
        double area2;
        if (!prepare(v, uint32_t(f), t, area2)) {
            ++c.degenerate;
            continue;
        }
        const Winding w = area2 > 0.0 ? Winding::Clockwise : Winding::CounterClockwise;
        if (settings.cullBackFaces && w != settings.frontFace) {
            ++c.culled;
            continue;
        }
        t.bounds = t.bounds.intersect(rect);
        if (t.bounds.empty()) {
            ++c.offscreen;
            continue;
        }
        tris.push_back(t);
    }
    c.gridded = tris.size();
    if (rect.empty()) {
        counters = c;
        return;
    }

    // Uniform grid: cell side about the mean bounding-box side, at least 2 px.
    int cell = settings.cellSize;
    if (cell == 0) {
        double side = 0.0;
        for (const RayTriangle& t : tris)
            side += std::max(t.bounds.width(), t.bounds.height());
        cell = tris.empty() ? 64 : std::clamp(int(std::ceil(side / double(tris.size()))), 2, 256);
    }
    c.cellSize = uint64_t(cell);
    const int gx = (rect.width() + cell - 1) / cell, gy = (rect.height() + cell - 1) / cell;
    std::vector<uint64_t> start(size_t(gx) * size_t(gy) + 1, 0);
    for (const RayTriangle& t : tris)
        for (int cy = t.bounds.y0 / cell; cy <= (t.bounds.y1 - 1) / cell; ++cy)
            for (int cx = t.bounds.x0 / cell; cx <= (t.bounds.x1 - 1) / cell; ++cx)
                ++start[size_t(cy) * size_t(gx) + size_t(cx) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    c.gridRefs = start.back();
    std::vector<uint32_t> cellTris(c.gridRefs);
    {
        std::vector<uint64_t> fill(start.begin(), start.end() - 1);
        for (uint32_t k = 0; k < tris.size(); ++k) {
            const RayTriangle& t = tris[k];
            for (int cy = t.bounds.y0 / cell; cy <= (t.bounds.y1 - 1) / cell; ++cy)
                for (int cx = t.bounds.x0 / cell; cx <= (t.bounds.x1 - 1) / cell; ++cx)
                    cellTris[fill[size_t(cy) * size_t(gx) + size_t(cx)]++] = k;
        }
    }

    const int bandCount = threads == 1 ? 1 : std::min(rect.height(), threads * 8);
    const int rows = (rect.height() + bandCount - 1) / bandCount;
    const std::vector<PixelRect> bands = horizontalBands(rect, rows);
    std::vector<RaycastCounters> bandCounters(bands.size());
    runBands(bands.size(), threads, [&](size_t bi) {
        const PixelRect& band = bands[bi];
        RaycastCounters& bc = bandCounters[bi];
        for (int y = band.y0; y < band.y1; ++y) {
            const size_t rowCell = size_t(y / cell) * size_t(gx);
            for (int x = band.x0; x < band.x1; ++x) {
                ++bc.rays;
                const size_t ci = rowCell + size_t(x / cell);
                const double px = x + 0.5, py = y + 0.5;
                RayHit best;
                for (uint64_t k = start[ci]; k < start[ci + 1]; ++k) {
                    const RayTriangle& t = tris[cellTris[k]];
                    if (!t.bounds.contains(x, y))
                        continue;
                    ++bc.tests;
                    RayHit h;
                    const int r = hitOf(t, px, py, h);
                    if (r == 2)
                        ++bc.depthClipped;
                    else if (r == 1 && (!best.hit || nearer(h, best)))
                        best = h;
                }
                if (!best.hit)
                    continue;
                ++bc.hits;
                const size_t i = fb.index(x, y);
                bool overflow = false;
                fb.color[i] = shade(best.face, best.b[0], best.b[1], best.b[2], &overflow);
                fb.depth[i] = best.depth;
                fb.primId[i] = primIdOf(mesh, best.face);
                fb.overflow[i] = overflow ? 1 : 0;
            }
        }
    });
    for (const RaycastCounters& b : bandCounters) {
        c.rays += b.rays;
        c.tests += b.tests;
        c.hits += b.hits;
        c.depthClipped += b.depthClipped;
    }
    counters = c;
}

} // namespace rf
