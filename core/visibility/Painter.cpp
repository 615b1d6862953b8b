#include "core/visibility/Painter.h"

#include "core/Error.h"
#include "core/visibility/OrderedDraw.h"
#include "core/visibility/Overlap2D.h"
#include "core/visibility/ScreenTriangles.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace rf {

const char* painterKeyName(PainterKey key) {
    switch (key) {
    case PainterKey::Max: return "max";
    case PainterKey::Min: return "min";
    case PainterKey::Centroid: return "centroid";
    }
    return "?";
}

std::optional<PainterKey> parsePainterKey(std::string_view name) {
    if (name == "max")
        return PainterKey::Max;
    if (name == "min")
        return PainterKey::Min;
    if (name == "centroid")
        return PainterKey::Centroid;
    return std::nullopt;
}

const char* pairOrderName(PairOrder order) {
    switch (order) {
    case PairOrder::Disjoint: return "disjoint";
    case PairOrder::FirstBehind: return "first_behind";
    case PairOrder::SecondBehind: return "second_behind";
    case PairOrder::Coplanar: return "coplanar";
    case PairOrder::Intersecting: return "intersecting";
    }
    return "?";
}

namespace {

// The order over an overlap polygon: the sign of depth_p − depth_q at its vertices (an affine
// function of x, y, so its extremes over the convex polygon are at vertices).
PairOrder orderOver(const Polygon2D& poly, const DepthPlane& pp, const DepthPlane& pq) {
    bool farther = false, nearer = false;
    for (int i = 0; i < poly.count; ++i) {
        const double zp = pp.at(poly.v[i].x, poly.v[i].y);
        const double zq = pq.at(poly.v[i].x, poly.v[i].y);
        const double tol = 1e-10 * (std::abs(zp) + std::abs(zq)) + 1e-14;
        if (zp - zq > tol)
            farther = true;
        else if (zq - zp > tol)
            nearer = true;
    }
    if (farther && nearer)
        return PairOrder::Intersecting;
    if (farther)
        return PairOrder::FirstBehind;
    if (nearer)
        return PairOrder::SecondBehind;
    return PairOrder::Coplanar;
}

// Newell 3: every vertex of p on the far side of q's plane (or on it).
bool allBehind(const Vec4 p[3], const DepthPlane& q) {
    for (int i = 0; i < 3; ++i)
        if (q.behind(p[i]) < -q.tolerance(p[i]))
            return false;
    return true;
}

// Newell 4: every vertex of q on the near side of p's plane (or on it).
bool allInFront(const Vec4 q[3], const DepthPlane& p) {
    for (int i = 0; i < 3; ++i)
        if (p.behind(q[i]) > p.tolerance(q[i]))
            return false;
    return true;
}

bool planeTestsAllowFirst(const Vec4 p[3], const Vec4 q[3], const DepthPlane* pp,
                          const DepthPlane* pq) {
    return (pq && allBehind(p, *pq)) || (pp && allInFront(q, *pp));
}

struct Extent {
    double x0, y0, x1, y1, z0, z1;
};

Extent extentOf(const Vec4 t[3]) {
    Extent e{t[0].x, t[0].y, t[0].x, t[0].y, t[0].z, t[0].z};
    for (int i = 1; i < 3; ++i) {
        e.x0 = std::min(e.x0, t[i].x);
        e.x1 = std::max(e.x1, t[i].x);
        e.y0 = std::min(e.y0, t[i].y);
        e.y1 = std::max(e.y1, t[i].y);
        e.z0 = std::min(e.z0, t[i].z);
        e.z1 = std::max(e.z1, t[i].z);
    }
    return e;
}

bool extentsOverlap2D(const Extent& a, const Extent& b) {
    return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}

} // namespace

PairOrder exactPairOrder(const Vec4 p[3], const Vec4 q[3]) {
    DepthPlane pp, pq;
    if (!depthPlaneOf(p, pp) || !depthPlaneOf(q, pq))
        return PairOrder::Disjoint;
    const Polygon2D poly = overlap2D(p, q);
    if (!projectionsOverlap(poly, p, q))
        return PairOrder::Disjoint;
    return orderOver(poly, pp, pq);
}

bool newellAllowsFirst(const Vec4 p[3], const Vec4 q[3]) {
    if (!extentsOverlap2D(extentOf(p), extentOf(q)))
        return true; // tests 1 and 2
    DepthPlane pp, pq;
    const bool hp = depthPlaneOf(p, pp), hq = depthPlaneOf(q, pq);
    if (planeTestsAllowFirst(p, q, hp ? &pp : nullptr, hq ? &pq : nullptr))
        return true;                                   // tests 3 and 4
    return !projectionsOverlap(overlap2D(p, q), p, q); // test 5
}

namespace {

struct Drawable {
    uint32_t face;
    PixelRect bounds;
    double key;
};

// The overlap analysis over the drawables; `pos[face]` is the draw position.
void analyze(const Mesh& mesh, const std::vector<Drawable>& items, const PixelRect& rect,
             const std::vector<uint32_t>& pos, const PainterSettings& settings,
             PainterCounters& c) {
    if (items.size() < 2)
        return;
    // Cell size: about the mean bounding-box side, so a triangle touches few cells.
    double side = 0.0;
    for (const Drawable& d : items)
        side += std::max(d.bounds.width(), d.bounds.height());
    const int cell = std::clamp(int(std::ceil(side / double(items.size()))), 4, 512);
    const int gx = (rect.width() + cell - 1) / cell, gy = (rect.height() + cell - 1) / cell;
    const auto cellRange = [&](const PixelRect& b, int& cx0, int& cy0, int& cx1, int& cy1) {
        cx0 = (b.x0 - rect.x0) / cell;
        cy0 = (b.y0 - rect.y0) / cell;
        cx1 = (b.x1 - 1 - rect.x0) / cell;
        cy1 = (b.y1 - 1 - rect.y0) / cell;
    };
    std::vector<uint64_t> start(size_t(gx) * size_t(gy) + 1, 0);
    uint64_t refs = 0;
    for (const Drawable& d : items) {
        int cx0, cy0, cx1, cy1;
        cellRange(d.bounds, cx0, cy0, cx1, cy1);
        for (int cy = cy0; cy <= cy1; ++cy)
            for (int cx = cx0; cx <= cx1; ++cx)
                ++start[size_t(cy) * size_t(gx) + size_t(cx) + 1];
        refs += uint64_t(cx1 - cx0 + 1) * uint64_t(cy1 - cy0 + 1);
    }
    for (size_t ci = 1; ci < start.size(); ++ci)
        if (start[ci] > 1)
            c.candidatePairs += start[ci] * (start[ci] - 1) / 2;
    // About a quarter of the candidates have overlapping boxes and are tested (0.18 to 0.30 on
    // spheres and soups of 20k to 1.3M triangles, bench/ScaleBench.cpp), at up to 0.5 µs each.
    const double expectedTests = 0.25 * double(c.candidatePairs);
    if (settings.warn && expectedTests > double(settings.maxPairTests)) {
        char text[400];
        std::snprintf(text, sizeof text,
                      "the overlap analysis of %zu triangles would test about %.2g pairs (a "
                      "quarter of its %.2g candidates, pixel boxes sharing a grid cell), more than "
                      "max_pair_tests = %llu: it will stop there, after about %.0f s, with partial "
                      "counts; set analyze to false to skip it, or raise max_pair_tests for full "
                      "counts",
                      items.size(), expectedTests, double(c.candidatePairs),
                      static_cast<unsigned long long>(settings.maxPairTests),
                      0.5e-6 * double(settings.maxPairTests));
        settings.warn(text);
    }
    if (refs > 4 * settings.maxPairTests + 1000000) {
        c.capped = true;
        return;
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<uint32_t> cellItems(refs);
    {
        std::vector<uint64_t> fill(start.begin(), start.end() - 1);
        for (uint32_t k = 0; k < items.size(); ++k) {
            int cx0, cy0, cx1, cy1;
            cellRange(items[k].bounds, cx0, cy0, cx1, cy1);
            for (int cy = cy0; cy <= cy1; ++cy)
                for (int cx = cx0; cx <= cx1; ++cx)
                    cellItems[fill[size_t(cy) * size_t(gx) + size_t(cx)]++] = k;
        }
    }

    std::vector<std::pair<uint32_t, uint32_t>> before; // (u, v): face u must be drawn before v
    for (int cy = 0; cy < gy && !c.capped; ++cy) {
        for (int cx = 0; cx < gx && !c.capped; ++cx) {
            const size_t ci = size_t(cy) * size_t(gx) + size_t(cx);
            for (uint64_t a = start[ci]; a < start[ci + 1] && !c.capped; ++a) {
                for (uint64_t b = a + 1; b < start[ci + 1]; ++b) {
                    const Drawable& di = items[cellItems[a]];
                    const Drawable& dj = items[cellItems[b]];
                    const PixelRect both = di.bounds.intersect(dj.bounds);
                    if (both.empty())
                        continue;
                    // Examine the pair only in the cell holding the intersection's corner.
                    if ((both.x0 - rect.x0) / cell != cx || (both.y0 - rect.y0) / cell != cy)
                        continue;
                    if (++c.pairTests > settings.maxPairTests) {
                        c.capped = true;
                        --c.pairTests;
                        break;
                    }
                    Vec4 p[3], q[3];
                    gatherTriangle(mesh, di.face, p);
                    gatherTriangle(mesh, dj.face, q);
                    const Extent ep = extentOf(p), eq = extentOf(q);
                    if (!extentsOverlap2D(ep, eq))
                        continue;
                    DepthPlane pp, pq;
                    if (!depthPlaneOf(p, pp) || !depthPlaneOf(q, pq))
                        continue;
                    const Polygon2D poly = overlap2D(p, q);
                    if (!projectionsOverlap(poly, p, q))
                        continue;
                    ++c.overlappingPairs;
                    const PairOrder order = orderOver(poly, pp, pq);
                    if (order == PairOrder::Intersecting)
                        ++c.cyclicPairs;
                    else if (order == PairOrder::FirstBehind)
                        before.emplace_back(di.face, dj.face);
                    else if (order == PairOrder::SecondBehind)
                        before.emplace_back(dj.face, di.face);
                    if (ep.z0 < eq.z1 && eq.z0 < ep.z1) {
                        ++c.depthOverlapPairs;
                        // Newell 1, 2 and 5 fail (the projections overlap); try 3 and 4 in
                        // both orders.
                        if (!planeTestsAllowFirst(p, q, &pp, &pq) &&
                            !planeTestsAllowFirst(q, p, &pq, &pp))
                            ++c.ambiguousPairs;
                    }
                }
            }
        }
    }
    for (const auto& [u, v] : before)
        if (pos[u] > pos[v])
            ++c.misorderedPairs;

    // Directed 3-cycles u → v → w → u, each found once from its smallest face u.
    const size_t faces = mesh.triangleCount();
    std::vector<uint64_t> outStart(faces + 1, 0);
    for (const auto& e : before)
        ++outStart[e.first + 1];
    std::partial_sum(outStart.begin(), outStart.end(), outStart.begin());
    std::vector<uint32_t> out(before.size());
    {
        std::vector<uint64_t> fill(outStart.begin(), outStart.end() - 1);
        for (const auto& e : before)
            out[fill[e.first]++] = e.second;
    }
    for (size_t u = 0; u < faces; ++u)
        std::sort(out.begin() + long(outStart[u]), out.begin() + long(outStart[u + 1]));
    uint64_t steps = 0;
    for (uint32_t u = 0; u < faces && !c.capped; ++u) {
        for (uint64_t a = outStart[u]; a < outStart[u + 1] && !c.capped; ++a) {
            const uint32_t v = out[a];
            if (v < u)
                continue;
            for (uint64_t b = outStart[v]; b < outStart[v + 1]; ++b) {
                const uint32_t w = out[b];
                if (++steps > settings.maxCycleSteps) {
                    c.capped = true;
                    break;
                }
                if (w < u)
                    continue;
                if (std::binary_search(out.begin() + long(outStart[w]),
                                       out.begin() + long(outStart[w + 1]), u))
                    ++c.cyclicTriples;
            }
        }
    }
}

} // namespace

void renderPainter(const Mesh& mesh, Framebuffer& fb, const PainterSettings& settings,
                   const FragmentShader& shade, PainterCounters& counters, PainterTimes* times) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const PixelRect rect = beginScreenDraw("painter", mesh, fb, shade, settings.raster.scissor);
    const int threads = resolveThreads("painter", settings.threads);

    PainterCounters c;
    const size_t faces = mesh.triangleCount();
    c.trianglesIn = faces;
    std::vector<Drawable> items;
    items.reserve(faces);
    for (size_t f = 0; f < faces; ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        TriangleSetup t;
        try {
            t = setupTriangle(v, settings.raster);
        } catch (const InputError& e) {
            throw InputError("painter: triangle " + std::to_string(f) + ": " + e.what());
        }
        if (t.degenerate()) {
            ++c.degenerate;
            continue;
        }
        if (settings.cullBackFaces && t.winding != settings.frontFace) {
            ++c.culled;
            continue;
        }
        const PixelRect b = t.boundsIn(rect);
        if (b.empty()) {
            ++c.offscreen;
            continue;
        }
        double key = 0.0;
        switch (settings.key) {
        case PainterKey::Max: key = std::max({v[0].z, v[1].z, v[2].z}); break;
        case PainterKey::Min: key = std::min({v[0].z, v[1].z, v[2].z}); break;
        case PainterKey::Centroid: key = (v[0].z + v[1].z + v[2].z) / 3.0; break;
        }
        items.push_back({uint32_t(f), b, key});
    }
    c.drawn = items.size();
    // Far to near; equal keys: higher mesh index first (the lowest index is painted last).
    std::sort(items.begin(), items.end(), [](const Drawable& a, const Drawable& b) {
        return a.key != b.key ? a.key > b.key : a.face > b.face;
    });
    std::vector<DrawItem> draws(items.size());
    std::vector<uint32_t> pos(faces, 0);
    for (size_t k = 0; k < items.size(); ++k) {
        draws[k].face = items[k].face;
        draws[k].bounds = items[k].bounds;
        pos[items[k].face] = uint32_t(k);
    }
    const auto sorted = Clock::now();
    if (settings.analyze)
        analyze(mesh, items, rect, pos, settings, c);
    const auto analyzed = Clock::now();

    OrderedDrawCounters dc;
    drawInOrder(mesh, fb, draws, {}, settings.raster, threads, shade, dc);
    c.fragments = dc.fragments;
    c.depthClipped = dc.depthClipped;
    c.overdraw = dc.overdraw;
    counters = c;
    if (times) {
        const auto ms = [](Clock::duration d) {
            return std::chrono::duration<double, std::milli>(d).count();
        };
        times->sortMs = ms(sorted - start);
        times->analysisMs = ms(analyzed - sorted);
        times->drawMs = ms(Clock::now() - analyzed);
    }
}

} // namespace rf
