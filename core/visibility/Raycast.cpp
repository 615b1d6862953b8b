#include "core/visibility/Raycast.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/visibility/ScreenTriangles.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace rf {

namespace {

constexpr double kNoHit = -std::numeric_limits<double>::infinity();
constexpr int kTile = 8; // rays of a tile share one traversal

// A triangle ready for ray tests, vertices reordered to positive doubled area (y down) when
// `swapped`. Edge i runs from vertex i+1 to i+2 and is evaluated from its lexicographically
// smaller endpoint (bit i of `flipped`: vertex i+2 is that one):
// E_i(p) = s_i·(dx_i (p_y − ay_i) − dy_i (p_x − ax_i)), s_i = −1 when flipped.
struct RayTriangle {
    double x[3], y[3], z[3], invW[3];
    PixelRect bounds; // pixels whose centres lie in the bounding box (unclamped in brute force)
    uint32_t face = 0;
    uint8_t flipped = 0;
    bool swapped = false;
    bool constZ = false; // the three depths are equal
    bool constW = false; // the three w are equal
};

// A triangle's edges in the form the test evaluates, set up once per tile.
struct RayEdges {
    double ax[3], ay[3], dx[3], dy[3], s[3];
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
    t.flipped = 0;
    for (int i = 0; i < 3; ++i) {
        if (lexLess(v[(i + 2) % 3], v[(i + 1) % 3]))
            t.flipped = uint8_t(t.flipped | (1u << i));
        t.x[i] = v[i].x;
        t.y[i] = v[i].y;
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

RayEdges edgesOf(const RayTriangle& t) {
    RayEdges g;
    for (int i = 0; i < 3; ++i) {
        const bool flip = (t.flipped >> i) & 1u;
        const int c0 = flip ? (i + 2) % 3 : (i + 1) % 3;
        const int c1 = flip ? (i + 1) % 3 : (i + 2) % 3;
        g.ax[i] = t.x[c0];
        g.ay[i] = t.y[c0];
        g.dx[i] = t.x[c1] - t.x[c0];
        g.dy[i] = t.y[c1] - t.y[c0];
        g.s[i] = flip ? -1.0 : 1.0;
    }
    return g;
}

// Edge values at (px, py) when the centre is in the closed triangle: a point on an edge or a
// vertex is inside (watertight: the same edge is evaluated to exactly opposite values from
// both sides, so no point between two triangles is missed, and a point on the mesh's outer
// boundary is hit).
inline bool inside(const RayEdges& g, double px, double py, double e[3]) {
    for (int i = 0; i < 3; ++i) {
        e[i] = g.s[i] * (g.dx[i] * (py - g.ay[i]) - g.dy[i] * (px - g.ax[i]));
        if (!(e[i] >= 0.0))
            return false;
    }
    return true;
}

// What a ray learns from one triangle: depth, 1/w and the perspective weights' numerators
// q_i = λ_i / w_i of the oriented vertices.
struct RaySample {
    double depth, invW, q[3];
};

enum class RayResult { Miss, Hit, DepthClipped };

// The sample of ray (px, py) on t, if the centre is inside and the depth is in [0,1].
inline RayResult sampleOf(const RayTriangle& t, const RayEdges& g, double px, double py,
                          RaySample& s) {
    double e[3];
    if (!inside(g, px, py, e))
        return RayResult::Miss;
    const double sum = e[0] + e[1] + e[2];
    if (!(sum > 0.0) || !std::isfinite(sum))
        return RayResult::Miss;
    const double l0 = e[0] / sum, l1 = e[1] / sum, l2 = e[2] / sum;
    // A value equal at the three vertices is taken as is, so a constant depth or w (an
    // orthographic camera) compares exactly rather than through the rounding of Σ λ_i = 1.
    s.depth = t.constZ ? t.z[0] : l0 * t.z[0] + l1 * t.z[1] + l2 * t.z[2];
    if (!(s.depth >= 0.0 && s.depth <= 1.0))
        return RayResult::DepthClipped;
    // 1/w is affine in screen space; perspective-correct b_i = (λ_i / w_i) / Σ λ_j / w_j.
    s.q[0] = l0 * t.invW[0];
    s.q[1] = l1 * t.invW[1];
    s.q[2] = l2 * t.invW[2];
    s.invW = t.constW ? t.invW[0] : s.q[0] + s.q[1] + s.q[2];
    return RayResult::Hit;
}

RayHit hitOf(const RayTriangle& t, const RaySample& s) {
    RayHit h;
    h.hit = true;
    h.face = t.face;
    h.depth = s.depth;
    h.invW = s.invW;
    const double sumQ = s.q[0] + s.q[1] + s.q[2];
    h.b[0] = s.q[0] / sumQ;
    h.b[1] = (t.swapped ? s.q[2] : s.q[1]) / sumQ;
    h.b[2] = (t.swapped ? s.q[1] : s.q[2]) / sumQ;
    return h;
}

// Nearer: larger 1/w, then smaller depth; equal: keep the earlier (lower face index).
inline bool nearer(const RayHit& a, const RayHit& b) {
    return a.invW > b.invW || (a.invW == b.invW && a.depth < b.depth);
}

// A bound on the 1/w of any hit on t: Σ λ_i ≤ 1 + 3u and three more roundings keep the
// interpolated 1/w within a relative 1e-15 of the largest vertex 1/w (plus an absolute margin
// for subnormals). +∞ when a vertex 1/w is so large that the sum may overflow.
double maxInvWOf(const RayTriangle& t) {
    const double m = std::max({t.invW[0], t.invW[1], t.invW[2]});
    if (!(m <= 1e300))
        return std::numeric_limits<double>::infinity();
    return t.constW ? m : m * (1.0 + 1e-12) + 1e-300;
}

// A flat BVH node: a box of pixels (those whose centres may hit a triangle under it) and the
// largest 1/w there, the near end of the box along every ray. Interior nodes (count = 0) have
// their children at first and first + 1; leaves hold triangles [first, first + count).
struct BvhNode {
    PixelRect box;
    double maxInvW = kNoHit;
    uint32_t first = 0;
    uint32_t count = 0;
};

struct Bvh {
    std::vector<BvhNode> nodes;
    std::vector<RayTriangle> tris; // in leaf order
    uint64_t leaves = 0;
    uint64_t depth = 0;
};

PixelRect unite(const PixelRect& a, const PixelRect& b) {
    if (a.empty())
        return b;
    if (b.empty())
        return a;
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1),
            std::max(a.y1, b.y1)};
}

// Rays that enter a box, the SAH's area: rays run along the depth axis, one per pixel centre.
double raysInto(const PixelRect& r) { return double(r.width()) * double(r.height()); }

// Binned SAH over the centroids (pixel-box centre x, y and the middle of the 1/w range): for
// each axis, 16 bins; the split minimizing N_left·rays(left) + N_right·rays(right) wins.
// Ranges of at most leafSize triangles become leaves; a range whose centroids cannot be told
// apart is halved in its order.
Bvh buildBvh(std::vector<RayTriangle> tris, int leafSize) {
    constexpr int kBins = 16;
    Bvh bvh;
    const size_t n = tris.size();
    std::vector<std::array<double, 3>> centroid(n);
    std::vector<double> maxInvW(n);
    for (size_t k = 0; k < n; ++k) {
        const RayTriangle& t = tris[k];
        const double lo = std::min({t.invW[0], t.invW[1], t.invW[2]});
        const double hi = std::max({t.invW[0], t.invW[1], t.invW[2]});
        centroid[k] = {0.5 * (double(t.bounds.x0) + double(t.bounds.x1)),
                       0.5 * (double(t.bounds.y0) + double(t.bounds.y1)),
                       std::min(0.5 * lo + 0.5 * hi, 1e300)};
        maxInvW[k] = maxInvWOf(t);
    }
    std::vector<uint32_t> order(n);
    for (size_t k = 0; k < n; ++k)
        order[k] = uint32_t(k);
    struct Task {
        uint32_t begin, end, node, depth;
    };
    bvh.nodes.reserve(n == 0 ? 1 : 2 * ((n + size_t(leafSize) - 1) / size_t(leafSize)));
    bvh.nodes.emplace_back();
    std::vector<Task> tasks{{0, uint32_t(n), 0, 1}};
    while (!tasks.empty()) {
        const Task task = tasks.back();
        tasks.pop_back();
        bvh.depth = std::max<uint64_t>(bvh.depth, task.depth);
        BvhNode node;
        double cmin[3] = {INFINITY, INFINITY, INFINITY}, cmax[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (uint32_t i = task.begin; i < task.end; ++i) {
            const uint32_t k = order[i];
            node.box = unite(node.box, tris[k].bounds);
            node.maxInvW = std::max(node.maxInvW, maxInvW[k]);
            for (int a = 0; a < 3; ++a) {
                cmin[a] = std::min(cmin[a], centroid[k][size_t(a)]);
                cmax[a] = std::max(cmax[a], centroid[k][size_t(a)]);
            }
        }
        const uint32_t count = task.end - task.begin;
        if (count <= uint32_t(leafSize)) {
            node.first = task.begin;
            node.count = count;
            bvh.nodes[task.node] = node;
            ++bvh.leaves;
            continue;
        }
        int bestAxis = -1, bestBin = 0;
        double bestCost = INFINITY;
        for (int a = 0; a < 3; ++a) {
            const double extent = cmax[a] - cmin[a];
            if (!(extent > 0.0) || !std::isfinite(extent))
                continue;
            const double scale = kBins / extent;
            uint32_t binCount[kBins] = {};
            PixelRect binBox[kBins];
            for (uint32_t i = task.begin; i < task.end; ++i) {
                const uint32_t k = order[i];
                const int b = std::min(kBins - 1, int((centroid[k][size_t(a)] - cmin[a]) * scale));
                ++binCount[b];
                binBox[b] = unite(binBox[b], tris[k].bounds);
            }
            // Right-hand sums, then a left-to-right sweep over the kBins − 1 split planes.
            double rightCost[kBins];
            PixelRect box;
            uint32_t right = 0;
            for (int b = kBins - 1; b > 0; --b) {
                right += binCount[b];
                box = unite(box, binBox[b]);
                rightCost[b] = raysInto(box) * double(right);
            }
            box = {};
            uint32_t left = 0;
            for (int b = 0; b < kBins - 1; ++b) {
                left += binCount[b];
                box = unite(box, binBox[b]);
                if (left == 0 || left == count)
                    continue;
                const double cost = raysInto(box) * double(left) + rightCost[b + 1];
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = a;
                    bestBin = b;
                }
            }
        }
        uint32_t mid = task.begin + count / 2;
        if (bestAxis >= 0) {
            const int a = bestAxis;
            const double scale = kBins / (cmax[a] - cmin[a]);
            const double lo = cmin[a];
            uint32_t* split = std::partition(
                order.data() + task.begin, order.data() + task.end, [&](uint32_t k) {
                    return std::min(kBins - 1, int((centroid[k][size_t(a)] - lo) * scale)) <=
                           bestBin;
                });
            mid = uint32_t(split - order.data());
        }
        node.first = uint32_t(bvh.nodes.size());
        node.count = 0;
        bvh.nodes[task.node] = node;
        bvh.nodes.emplace_back();
        bvh.nodes.emplace_back();
        tasks.push_back({mid, task.end, node.first + 1, task.depth + 1});
        tasks.push_back({task.begin, mid, node.first, task.depth + 1});
    }
    bvh.tris.reserve(n);
    for (uint32_t k : order)
        bvh.tris.push_back(tris[k]);
    return bvh;
}

// The nearest hit so far of one ray of a tile. Vertex 1/w are positive and finite (the input
// checks), so a hit's 1/w is never NaN (at most +∞ when Σ q_i overflows) and hits are totally
// ordered by (larger 1/w, smaller depth, lower face): the order of a scan over the faces in
// index order that keeps the first of equals.
struct TileRay {
    double invW = kNoHit;
    double depth = 0.0;
    uint32_t face = 0;
    uint32_t tri = 0;
    bool hit = false;
    RaySample sample;
};

struct TraceCounters {
    uint64_t nodeVisits = 0, tests = 0, hits = 0, depthClipped = 0;
};

// Casts the rays of tile `tile` (inside the framebuffer) through the BVH and writes the hits.
void traceTile(const Bvh& bvh, const PixelRect& tile, const Mesh& mesh,
               Framebuffer& fb, const FragmentShader& shade, std::vector<uint32_t>& stack,
               TraceCounters& c) {
    TileRay rays[kTile * kTile];
    const auto at = [&](int x, int y) -> TileRay& {
        return rays[(y - tile.y0) * kTile + (x - tile.x0)];
    };
    // The farthest nearest hit over the rays of r (kNoHit when one has none yet): a node whose
    // largest 1/w is below it cannot change any of them.
    const auto farthestIn = [&](const PixelRect& r) {
        double m = INFINITY;
        for (int y = r.y0; y < r.y1; ++y)
            for (int x = r.x0; x < r.x1; ++x)
                m = std::min(m, at(x, y).invW);
        return m;
    };
    double tileFarthest = kNoHit;
    stack.clear();
    stack.push_back(0);
    while (!stack.empty()) {
        const BvhNode& node = bvh.nodes[stack.back()];
        stack.pop_back();
        const PixelRect r = node.box.intersect(tile);
        if (r.empty())
            continue;
        // Early exit: the node starts beyond the nearest hit of every ray that enters it. Only
        // strictly beyond: a node at equal 1/w may hold an equal hit that wins on depth or face.
        if (node.maxInvW < tileFarthest || (r != tile && node.maxInvW < farthestIn(r)))
            continue;
        ++c.nodeVisits;
        if (node.count == 0) {
            // Front to back: the child that may be nearer is popped first.
            const uint32_t a = node.first, b = node.first + 1;
            const bool aFirst = bvh.nodes[a].maxInvW >= bvh.nodes[b].maxInvW;
            stack.push_back(aFirst ? b : a);
            stack.push_back(aFirst ? a : b);
            continue;
        }
        bool changed = false;
        for (uint32_t k = node.first; k < node.first + node.count; ++k) {
            const RayTriangle& t = bvh.tris[k];
            const PixelRect tr = t.bounds.intersect(tile);
            if (tr.empty())
                continue;
            const RayEdges g = edgesOf(t);
            for (int y = tr.y0; y < tr.y1; ++y)
                for (int x = tr.x0; x < tr.x1; ++x) {
                    ++c.tests;
                    RaySample s;
                    const RayResult res = sampleOf(t, g, x + 0.5, y + 0.5, s);
                    if (res == RayResult::DepthClipped)
                        ++c.depthClipped;
                    if (res != RayResult::Hit)
                        continue;
                    TileRay& ray = at(x, y);
                    if (!ray.hit || s.invW > ray.invW ||
                        (s.invW == ray.invW &&
                         (s.depth < ray.depth || (s.depth == ray.depth && t.face < ray.face)))) {
                        ray.hit = true;
                        ray.invW = s.invW;
                        ray.depth = s.depth;
                        ray.face = t.face;
                        ray.tri = k;
                        ray.sample = s;
                        changed = true;
                    }
                }
        }
        if (changed)
            tileFarthest = farthestIn(tile);
    }
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            const TileRay& ray = at(x, y);
            if (!ray.hit)
                continue;
            ++c.hits;
            const RayHit h = hitOf(bvh.tris[ray.tri], ray.sample);
            const size_t i = fb.index(x, y);
            bool overflow = false;
            fb.color[i] = shade(h.face, h.b[0], h.b[1], h.b[2], &overflow);
            fb.depth[i] = h.depth;
            fb.primId[i] = primIdOf(mesh, h.face);
            fb.overflow[i] = overflow ? 1 : 0;
        }
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
        .count();
}

} // namespace

bool pointInScreenTriangle(const Vec4 v[3], double px, double py, double lambda[3]) {
    RayTriangle t;
    double area2;
    if (!prepare(v, 0, t, area2))
        return false;
    double e[3];
    if (!inside(edgesOf(t), px, py, e))
        return false;
    const double sum = e[0] + e[1] + e[2];
    if (!(sum > 0.0))
        return false;
    lambda[0] = e[0] / sum;
    lambda[1] = (t.swapped ? e[2] : e[1]) / sum;
    lambda[2] = (t.swapped ? e[1] : e[2]) / sum;
    return true;
}

RayHit castRayAtTriangle(const Vec4 v[3], uint32_t face, int x, int y) {
    RayTriangle t;
    double area2;
    if (!prepare(v, face, t, area2))
        return {};
    RaySample s;
    if (sampleOf(t, edgesOf(t), x + 0.5, y + 0.5, s) != RayResult::Hit)
        return {};
    return hitOf(t, s);
}

RayHit castRayBruteForce(const Mesh& mesh, int x, int y) {
    RayHit best;
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        const RayHit h = castRayAtTriangle(v, uint32_t(f), x, y);
        if (h.hit && (!best.hit || nearer(h, best)))
            best = h;
    }
    return best;
}

void renderRaycast(const Mesh& mesh, Framebuffer& fb, const RaycastSettings& settings,
                   const FragmentShader& shade, RaycastCounters& counters, RaycastTimes* times) {
    const auto t0 = std::chrono::steady_clock::now();
    const PixelRect rect = beginScreenDraw("raycast", mesh, fb, shade);
    const int threads = resolveThreads("raycast", settings.threads);
    if (settings.leafSize < 1 || settings.leafSize > kMaxRaycastLeafSize)
        throw InputError("raycast: leaf size must be in [1, " +
                         std::to_string(kMaxRaycastLeafSize) + "], got " +
                         std::to_string(settings.leafSize));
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
    c.inBvh = tris.size();
    if (rect.empty() || tris.empty()) {
        counters = c;
        if (times)
            *times = {msSince(t0), 0.0};
        return;
    }
    const Bvh bvh = buildBvh(std::move(tris), settings.leafSize);
    c.nodes = bvh.nodes.size();
    c.leaves = bvh.leaves;
    c.bvhDepth = bvh.depth;
    const double buildMs = msSince(t0);

    const auto t1 = std::chrono::steady_clock::now();
    const int tileRows = (rect.height() + kTile - 1) / kTile;
    std::vector<TraceCounters> rowCounters(static_cast<size_t>(tileRows));
    parallelFor(
        size_t(tileRows), threads,
        [&](size_t begin, size_t end) {
            std::vector<uint32_t> stack;
            stack.reserve(size_t(bvh.depth) + 2);
            for (size_t row = begin; row < end; ++row) {
                const int y0 = rect.y0 + int(row) * kTile;
                for (int x0 = rect.x0; x0 < rect.x1; x0 += kTile) {
                    const PixelRect tile =
                        PixelRect{x0, y0, x0 + kTile, y0 + kTile}.intersect(rect);
                    traceTile(bvh, tile, mesh, fb, shade, stack, rowCounters[row]);
                }
            }
        },
        1);
    c.rays = uint64_t(rect.width()) * uint64_t(rect.height());
    for (const TraceCounters& r : rowCounters) {
        c.nodeVisits += r.nodeVisits;
        c.tests += r.tests;
        c.hits += r.hits;
        c.depthClipped += r.depthClipped;
    }
    counters = c;
    if (times)
        *times = {buildMs, msSince(t1)};
}

} // namespace rf
