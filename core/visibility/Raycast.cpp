#include "core/visibility/Raycast.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/visibility/ScreenTriangles.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include <sys/mman.h>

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

// The pixels whose centres lie in the bounding box of v (the same for any vertex order).
PixelRect centreBounds(const Vec4 v[3]) {
    const double x0 = std::min({v[0].x, v[1].x, v[2].x}), x1 = std::max({v[0].x, v[1].x, v[2].x});
    const double y0 = std::min({v[0].y, v[1].y, v[2].y}), y1 = std::max({v[0].y, v[1].y, v[2].y});
    // Pixel p is a candidate when its centre p + ½ lies in [min, max]; clamp before int.
    const auto lo = [](double m) { return std::ceil(std::clamp(m - 0.5, -1e9, 1e9)); };
    const auto hi = [](double m) { return std::floor(std::clamp(m - 0.5, -1e9, 1e9)) + 1.0; };
    return {int(lo(x0)), int(lo(y0)), int(hi(x1)), int(hi(y1))};
}

// The doubled signed area of screen triangle v (y down: > 0 is clockwise on screen).
inline double doubledArea(const Vec4 v[3]) {
    return (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
}

// False when the doubled area is zero or not finite.
bool prepare(const Vec4 in[3], uint32_t face, RayTriangle& t, double& area2) {
    Vec4 v[3] = {in[0], in[1], in[2]};
    area2 = doubledArea(v);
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
    t.bounds = centreBounds(v);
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

RayHit hitOf(uint32_t face, bool swapped, const RaySample& s) {
    RayHit h;
    h.hit = true;
    h.face = face;
    h.depth = s.depth;
    h.invW = s.invW;
    const double sumQ = s.q[0] + s.q[1] + s.q[2];
    h.b[0] = s.q[0] / sumQ;
    h.b[1] = (swapped ? s.q[2] : s.q[1]) / sumQ;
    h.b[2] = (swapped ? s.q[1] : s.q[2]) / sumQ;
    return h;
}

// Nearer: larger 1/w, then smaller depth; equal: keep the earlier (lower face index).
inline bool nearer(const RayHit& a, const RayHit& b) {
    return a.invW > b.invW || (a.invW == b.invW && a.depth < b.depth);
}

// A bound on the 1/w of any hit on triangle v: the largest vertex 1/w (1/w is monotone, so it
// is 1/min w), padded: Σ λ_i ≤ 1 + 3u and three more roundings keep the interpolated 1/w within
// a relative 1e-15 of it (plus an absolute margin for subnormals). +∞ when it is so large that
// the sum may overflow.
double maxInvWOf(double minW) {
    const double m = 1.0 / minW;
    if (!(m <= 1e300))
        return std::numeric_limits<double>::infinity();
    return m * (1.0 + 1e-12) + 1e-300;
}

// A triangle in the BVH: its pixel box, the bound on its hits' 1/w, its face index and the
// middle of its 1/w range. The ray test is set up again from the mesh's shared arrays when a
// tile reaches the triangle, so the hierarchy adds 32 bytes per triangle, not a copy of the
// geometry.
struct BvhRef {
    PixelRect box;
    double maxInvW;
    uint32_t face;
    float midInvW;
};

// The centroid the build bins on axis a: the pixel box's centre (doubled) in x and y, the
// middle of the 1/w range in depth.
inline float centroidOf(const BvhRef& r, int a) {
    return a == 0 ? float(r.box.x0 + r.box.x1) : a == 1 ? float(r.box.y0 + r.box.y1) : r.midInvW;
}

// A flat BVH node: a box of pixels (those whose centres may hit a triangle under it) and the
// largest 1/w there, the near end of the box along every ray. Interior nodes (count = 0) have
// their children at first and first + 1; leaves hold refs [first, first + count).
struct BvhNode {
    PixelRect box;
    double maxInvW = kNoHit;
    uint32_t first = 0;
    uint32_t count = 0;
};

// An array of trivially copyable values left uninitialized (malloc), so that only the pages
// written are ever touched: a large BVH's node array is sized for the most nodes it could have.
struct FreeDeleter {
    void operator()(void* p) const { std::free(p); }
};
template <class T> using RawArray = std::unique_ptr<T[], FreeDeleter>;
template <class T> RawArray<T> rawArray(size_t n) {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
    const size_t bytes = std::max<size_t>(n, 1) * sizeof(T);
    constexpr size_t kHugePage = size_t(2) << 20;
    void* p = nullptr;
    if (bytes >= 2 * kHugePage) {
        // Large arrays in 2 MiB pages where the kernel offers them (transparent huge pages on
        // request): the first touch of each 4 KiB page of a large BVH costs a page fault, a
        // good part of the build on a virtual machine.
        const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
        p = std::aligned_alloc(kHugePage, rounded);
#ifdef MADV_HUGEPAGE
        if (p)
            madvise(p, rounded, MADV_HUGEPAGE); // a hint: failure leaves 4 KiB pages
#endif
    } else {
        p = std::malloc(bytes);
    }
    if (!p)
        throw std::bad_alloc();
    return RawArray<T>(static_cast<T*>(p));
}

struct Bvh {
    RawArray<BvhNode> nodes; // root at 0; unused slots between subtrees are never read
    RawArray<BvhRef> refs;   // in leaf order
    uint64_t nodeCount = 0;
    uint64_t leaves = 0;
    uint64_t depth = 0;
};

// The box of no pixels, which grow() turns into the box of what is added.
constexpr PixelRect kNoPixels = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                                 std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};

// Written as one store of four selected values so that it compiles to conditional moves, not
// branches (the build's hottest loop).
inline void grow(PixelRect& a, const PixelRect& b) {
    const int x0 = b.x0 < a.x0 ? b.x0 : a.x0, y0 = b.y0 < a.y0 ? b.y0 : a.y0;
    const int x1 = b.x1 > a.x1 ? b.x1 : a.x1, y1 = b.y1 > a.y1 ? b.y1 : a.y1;
    a = {x0, y0, x1, y1};
}

// Rays that enter a box, the SAH's area: rays run along the depth axis, one per pixel centre.
inline double raysInto(const PixelRect& r) {
    return r.empty() ? 0.0 : double(r.x1 - r.x0) * double(r.y1 - r.y0);
}

BvhRef refOf(const Vec4 v[3], uint32_t face, const PixelRect& box) {
    const double minW = std::min({v[0].w, v[1].w, v[2].w});
    const double maxW = std::max({v[0].w, v[1].w, v[2].w});
    return {box, maxInvWOf(minW), face, float(std::min(0.5 / maxW + 0.5 / minW, 1e30))};
}

// What a range of refs spans: the node's box and 1/w bound, and the centroids' bounds.
struct RangeBounds {
    PixelRect box = kNoPixels;
    double maxInvW = kNoHit;
    float cmin[3] = {INFINITY, INFINITY, INFINITY};
    float cmax[3] = {-INFINITY, -INFINITY, -INFINITY};

    void add(const BvhRef& r) {
        grow(box, r.box);
        maxInvW = std::max(maxInvW, r.maxInvW);
        for (int a = 0; a < 3; ++a) {
            cmin[a] = std::min(cmin[a], centroidOf(r, a));
            cmax[a] = std::max(cmax[a], centroidOf(r, a));
        }
    }
};

RangeBounds boundsOf(const BvhRef* first, const BvhRef* last) {
    RangeBounds b;
    for (const BvhRef* r = first; r != last; ++r)
        b.add(*r);
    return b;
}

constexpr int kBins = 16;

inline int binOf(float c, float lo, float scale, int bins) {
    return std::min(bins - 1, int((c - lo) * scale));
}

// Splits [first, last) (more than one ref) in place by binned SAH: for each axis, up to 16
// bins over the centroids' extent; the plane minimizing N_left·rays(left) +
// N_right·rays(right) wins.
// A range whose centroids cannot be told apart is halved in its order. Returns the first ref of
// the right half and both halves' bounds. Two passes: binning, and a partition that gathers
// the halves' bounds.
BvhRef* splitRange(BvhRef* first, BvhRef* last, const RangeBounds& rb, RangeBounds& left,
                   RangeBounds& right) {
    struct Bin {
        PixelRect box = kNoPixels;
        uint32_t count = 0;
    };
    // As many bins as refs, up to 16: a small range has few planes worth trying.
    const int nb = int(std::clamp<ptrdiff_t>(last - first, 2, kBins));
    float scale[3];
    bool usable[3];
    for (int a = 0; a < 3; ++a) {
        const float extent = rb.cmax[a] - rb.cmin[a];
        usable[a] = extent > 0.0f && std::isfinite(extent);
        scale[a] = usable[a] ? float(nb) / extent : 0.0f;
    }
    // Depth is binned only where x and y separate the refs poorly: when the (doubled) centroids
    // spread over less than the box in both, the boxes overlap a lot and a split in depth
    // lets the near half hide the far one; elsewhere a split in x or y does as well.
    usable[2] = usable[2] && rb.cmax[0] - rb.cmin[0] < float(rb.box.x1 - rb.box.x0) &&
                rb.cmax[1] - rb.cmin[1] < float(rb.box.y1 - rb.box.y0);
    // A large range is binned from every stride-th ref: the plane is chosen from about 4k
    // of them (a plane with both sides non-empty there splits the whole range too).
    const size_t stride = std::max<size_t>(1, size_t(last - first) / 4096);
    Bin bins[3][kBins];
    uint32_t count = 0;
    const int axes = usable[2] ? 3 : 2;
    for (const BvhRef* r = first; r < last; r += stride, ++count)
        for (int a = 0; a < axes; ++a) {
            Bin& bin = bins[a][binOf(centroidOf(*r, a), rb.cmin[a], scale[a], nb)];
            grow(bin.box, r->box);
            ++bin.count;
        }
    int bestAxis = -1, bestBin = 0;
    double bestCost = INFINITY;
    for (int a = 0; a < 3; ++a) {
        if (!usable[a])
            continue;
        // Right-hand sums, then a left-to-right sweep over the nb − 1 split planes.
        double rightCost[kBins];
        PixelRect box = kNoPixels;
        uint32_t n = 0;
        for (int b = nb - 1; b > 0; --b) {
            n += bins[a][b].count;
            grow(box, bins[a][b].box);
            rightCost[b] = raysInto(box) * double(n);
        }
        box = kNoPixels;
        n = 0;
        for (int b = 0; b < nb - 1; ++b) {
            n += bins[a][b].count;
            grow(box, bins[a][b].box);
            if (n == 0 || n == count)
                continue;
            const double cost = raysInto(box) * double(n) + rightCost[b + 1];
            if (cost < bestCost) {
                bestCost = cost;
                bestAxis = a;
                bestBin = b;
            }
        }
    }
    left = {};
    right = {};
    if (bestAxis < 0) {
        BvhRef* mid = first + (last - first) / 2;
        left = boundsOf(first, mid);
        right = boundsOf(mid, last);
        return mid;
    }
    const int a = bestAxis;
    const auto goesLeft = [&](const BvhRef& r) {
        return binOf(centroidOf(r, a), rb.cmin[a], scale[a], nb) <= bestBin;
    };
    BvhRef* i = first;
    BvhRef* j = last;
    for (;;) {
        while (i < j && goesLeft(*i))
            left.add(*i++);
        while (i < j && !goesLeft(*(j - 1)))
            right.add(*--j);
        if (i >= j)
            break;
        std::swap(*i, *(j - 1));
        left.add(*i++);
        right.add(*--j);
    }
    return i;
}

struct SubtreeStats {
    uint64_t nodes = 0, leaves = 0, depth = 0;
};

// Builds the subtree of refs [begin, end) whose root is nodes[root], children of a node side by
// side from nodes[next] on (at most 2·(end − begin) − 2 of them), leaves of at most leafSize
// refs.
SubtreeStats buildSubtree(BvhRef* refs, uint32_t begin, uint32_t end, const RangeBounds& bounds,
                          int leafSize, BvhNode* nodes, uint32_t root, uint32_t next) {
    struct Task {
        uint32_t begin, end, node, depth;
        RangeBounds bounds;
    };
    SubtreeStats st;
    st.nodes = 1;
    std::vector<Task> tasks{{begin, end, root, 1, bounds}};
    while (!tasks.empty()) {
        const Task task = tasks.back();
        tasks.pop_back();
        st.depth = std::max<uint64_t>(st.depth, task.depth);
        BvhNode node;
        node.box = task.bounds.box;
        node.maxInvW = task.bounds.maxInvW;
        if (task.end - task.begin <= uint32_t(leafSize)) {
            node.first = task.begin;
            node.count = task.end - task.begin;
            nodes[task.node] = node;
            ++st.leaves;
            continue;
        }
        RangeBounds left, right;
        const uint32_t mid = uint32_t(
            splitRange(refs + task.begin, refs + task.end, task.bounds, left, right) - refs);
        node.first = next;
        node.count = 0;
        nodes[task.node] = node;
        next += 2;
        st.nodes += 2;
        tasks.push_back({mid, task.end, node.first + 1, task.depth + 1, right});
        tasks.push_back({task.begin, mid, node.first, task.depth + 1, left});
    }
    return st;
}

// The BVH over `refs`. The top levels are split on the calling thread until every range holds
// at most 1/16 of the refs (or is a leaf); those subtrees are built on `threads` workers, each
// into its own stretch of the node array, so the tree is the same for every thread count.
Bvh buildBvh(RawArray<BvhRef> refs, uint32_t n, int leafSize, int threads) {
    Bvh bvh;
    const uint32_t subtreeSize = std::max<uint32_t>(n / 16, 4096);
    struct Pending {
        uint32_t begin, end, node, depth;
        RangeBounds bounds;
    };
    std::vector<Pending> subtrees;
    std::vector<Pending> top{{0, n, 0, 1, boundsOf(refs.get(), refs.get() + n)}};
    std::vector<BvhNode> topNodes(1);
    while (!top.empty()) {
        const Pending p = top.back();
        top.pop_back();
        if (p.end - p.begin <= subtreeSize) {
            subtrees.push_back(p);
            continue;
        }
        RangeBounds left, right;
        const uint32_t mid =
            uint32_t(splitRange(refs.get() + p.begin, refs.get() + p.end, p.bounds, left, right) -
                     refs.get());
        BvhNode node;
        node.box = p.bounds.box;
        node.maxInvW = p.bounds.maxInvW;
        node.first = uint32_t(topNodes.size());
        topNodes[p.node] = node;
        topNodes.resize(topNodes.size() + 2);
        bvh.depth = std::max<uint64_t>(bvh.depth, p.depth);
        top.push_back({mid, p.end, node.first + 1, p.depth + 1, right});
        top.push_back({p.begin, mid, node.first, p.depth + 1, left});
    }
    // Subtree i's root is its placeholder among the top nodes; its other nodes go to a stretch
    // of 2·count − 2 slots after the top nodes and the earlier subtrees' stretches.
    std::vector<uint32_t> base(subtrees.size());
    size_t slots = topNodes.size();
    for (size_t i = 0; i < subtrees.size(); ++i) {
        base[i] = uint32_t(slots);
        slots += 2 * size_t(subtrees[i].end - subtrees[i].begin) - 2;
    }
    bvh.nodes = rawArray<BvhNode>(slots);
    std::copy(topNodes.begin(), topNodes.end(), bvh.nodes.get());
    std::vector<SubtreeStats> stats(subtrees.size());
    parallelFor(
        subtrees.size(), threads,
        [&](size_t b, size_t e) {
            for (size_t i = b; i < e; ++i) {
                const Pending& p = subtrees[i];
                stats[i] = buildSubtree(refs.get(), p.begin, p.end, p.bounds, leafSize,
                                        bvh.nodes.get(), p.node, base[i]);
            }
        },
        1);
    bvh.nodeCount = topNodes.size();
    for (size_t i = 0; i < subtrees.size(); ++i) {
        bvh.nodeCount += stats[i].nodes - 1; // the root is a top node
        bvh.leaves += stats[i].leaves;
        bvh.depth = std::max<uint64_t>(bvh.depth, subtrees[i].depth - 1 + stats[i].depth);
    }
    bvh.refs = std::move(refs);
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
    bool hit = false;
    bool swapped = false;
    RaySample sample;
};

struct TraceCounters {
    uint64_t nodeVisits = 0, tests = 0, hits = 0, depthClipped = 0;
};

// Casts the rays of tile `tile` (inside the framebuffer) through the BVH and writes the hits.
void traceTile(const Bvh& bvh, const PixelRect& tile, const Mesh& mesh, Framebuffer& fb,
               const FragmentShader& shade, std::vector<uint32_t>& stack, TraceCounters& c) {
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
            const BvhRef& ref = bvh.refs[k];
            const PixelRect tr = ref.box.intersect(tile);
            if (tr.empty() || ref.maxInvW < tileFarthest)
                continue;
            Vec4 v[3];
            gatherTriangle(mesh, ref.face, v);
            RayTriangle t;
            double area2;
            prepare(v, ref.face, t, area2); // true: the ref passed the same area test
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
                        ray.swapped = t.swapped;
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
            const RayHit h = hitOf(ray.face, ray.swapped, ray.sample);
            const size_t i = fb.index(x, y);
            bool overflow = false;
            fb.color[i] = shade(h.face, h.b[0], h.b[1], h.b[2], &overflow);
            fb.depth[i] = h.depth;
            fb.primId[i] = primIdOf(mesh, h.face);
            fb.overflow[i] = overflow ? 1 : 0;
            fb.hitInvW[i] = h.invW;
        }
}

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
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
    return hitOf(t.face, t.swapped, s);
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
    // 1/w of each hit beside its depth (0: none), for a sort-last composite of pieces.
    if (fb.hitInvW.size() != fb.depth.size())
        fb.hitInvW.assign(fb.depth.size(), 0.0);
    RaycastCounters c;
    const size_t faces = mesh.triangleCount();
    c.trianglesIn = faces;
    // Set-up in fixed chunks of faces on the workers: each chunk writes its kept refs to the
    // front of its own slots, then the chunks are closed up in order.
    RawArray<BvhRef> refs = rawArray<BvhRef>(faces);
    struct ChunkCounts {
        uint64_t kept = 0, degenerate = 0, culled = 0, offscreen = 0;
    };
    std::vector<ChunkCounts> chunks((faces + kParallelGrain - 1) / kParallelGrain);
    parallelFor(faces, threads, [&](size_t begin, size_t end) {
        ChunkCounts& cc = chunks[begin / kParallelGrain];
        for (size_t f = begin; f < end; ++f) {
            Vec4 v[3];
            gatherTriangle(mesh, f, v);
            // What prepare decides, without setting up the ray test (done per tile later).
            const double area2 = doubledArea(v);
            if (!(area2 != 0.0) || !std::isfinite(area2)) {
                ++cc.degenerate;
                continue;
            }
            const Winding w = area2 > 0.0 ? Winding::Clockwise : Winding::CounterClockwise;
            if (settings.cullBackFaces && w != settings.frontFace) {
                ++cc.culled;
                continue;
            }
            const PixelRect box = centreBounds(v).intersect(rect);
            if (box.empty()) {
                ++cc.offscreen;
                continue;
            }
            refs[begin + cc.kept++] = refOf(v, uint32_t(f), box);
        }
    });
    for (size_t k = 0; k < chunks.size(); ++k) {
        const ChunkCounts& cc = chunks[k];
        if (k * kParallelGrain != c.inBvh)
            std::copy_n(refs.get() + k * kParallelGrain, cc.kept, refs.get() + c.inBvh);
        c.inBvh += cc.kept;
        c.degenerate += cc.degenerate;
        c.culled += cc.culled;
        c.offscreen += cc.offscreen;
    }
    if (rect.empty() || c.inBvh == 0) {
        counters = c;
        if (times)
            *times = {msSince(t0), 0.0};
        return;
    }
    const Bvh bvh = buildBvh(std::move(refs), uint32_t(c.inBvh), settings.leafSize, threads);
    c.nodes = bvh.nodeCount;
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
