#include "core/visibility/Bsp.h"

#include "core/Error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace rf {

namespace {

struct PolyVertex {
    Vec4 p;
    Vec3 bary;
};

// The split vertex where edge a→b (behind-distances da, db of opposite signs) meets the plane.
PolyVertex splitPoint(const PolyVertex& a, const PolyVertex& b, double da, double db) {
    // t = da / (da − db): the behind-distance is affine in screen space along the edge.
    const double t = da / (da - db);
    PolyVertex r;
    r.p.x = a.p.x + t * (b.p.x - a.p.x);
    r.p.y = a.p.y + t * (b.p.y - a.p.y);
    r.p.z = a.p.z + t * (b.p.z - a.p.z);
    // 1/w is affine in screen space; the camera-space parameter is t' = (t/w1) / (1/w).
    const double ia = 1.0 / a.p.w, ib = 1.0 / b.p.w;
    const double invW = (1.0 - t) * ia + t * ib;
    r.p.w = 1.0 / invW;
    const double tc = (t * ib) / invW;
    r.bary = a.bary + tc * (b.bary - a.bary);
    return r;
}

// The line where the split plane meets the source face's plane, as a half-plane keeping the
// far side (L ≥ 0) or the near side (L < 0): L(x, y) = faceDepth(x, y) − splitDepth(x, y).
HalfPlane splitLine(const DepthPlane& face, const DepthPlane& split, bool keepBack) {
    HalfPlane h;
    h.x0 = split.x0;
    h.y0 = split.y0;
    h.a = face.a - split.a;
    h.b = face.b - split.b;
    h.c = face.at(split.x0, split.y0) - split.z0;
    h.keepNonNegative = keepBack;
    return h;
}

// The pixels a cut piece is drawn over: its own box, one pixel wider than its centres
// (snapping moves edges).
PixelRect pieceBox(const BspPiece& p) {
    double x0 = p.v[0].x, x1 = x0, y0 = p.v[0].y, y1 = y0;
    for (int k = 1; k < 3; ++k) {
        x0 = std::min(x0, p.v[k].x);
        x1 = std::max(x1, p.v[k].x);
        y0 = std::min(y0, p.v[k].y);
        y1 = std::max(y1, p.v[k].y);
    }
    const auto px = [](double m) { return int(std::floor(std::clamp(m, -1e9, 1e9))); };
    return {px(x0) - 1, px(y0) - 1, px(x1) + 2, px(y1) + 2};
}

// Whether h keeps every pixel centre of `box`: L is affine, so its extremes over the box are at
// the corner centres; a margin of 1e-9 of the terms keeps rounding at interior centres from
// deciding otherwise.
bool keepsAll(const HalfPlane& h, const PixelRect& box) {
    const double xs[2] = {box.x0 + 0.5, box.x1 - 0.5}, ys[2] = {box.y0 + 0.5, box.y1 - 0.5};
    for (double x : xs)
        for (double y : ys) {
            const double l = h.value(x, y);
            const double margin =
                1e-9 * (std::abs(h.c) + std::abs(h.a * (x - h.x0)) + std::abs(h.b * (y - h.y0))) +
                1e-300;
            if (h.keepNonNegative ? !(l > margin) : !(l < -margin))
                return false;
        }
    return true;
}

// Whether plane d cuts piece p (vertices strictly on both sides).
bool cuts(const DepthPlane& d, const BspPiece& p) {
    bool front = false, back = false;
    for (int k = 0; k < 3; ++k) {
        const double b = d.behind(p.v[k]), tol = d.tolerance(p.v[k]);
        back = back || b > tol;
        front = front || b < -tol;
    }
    return front && back;
}

// The face whose plane splits `list` (BspSplitter says how it is picked).
uint32_t chooseSplitter(const std::vector<BspPiece>& pieces,
                        const std::vector<DepthPlane>& facePlane, const std::vector<uint32_t>& list,
                        BspSplitter splitter) {
    const size_t n = list.size();
    const size_t candidates = std::min(n, kBspCandidates), sample = std::min(n, kBspSample);
    uint32_t best = pieces[list[0]].face;
    if (splitter == BspSplitter::First)
        return best;
    size_t bestCuts = SIZE_MAX;
    for (size_t c = 0; c < candidates && bestCuts > 0; ++c) {
        const uint32_t face = pieces[list[c * n / candidates]].face;
        const DepthPlane& plane = facePlane[face];
        size_t cutCount = 0;
        for (size_t k = 0; k < sample && cutCount < bestCuts; ++k)
            cutCount += cuts(plane, pieces[list[k * n / sample]]);
        if (cutCount < bestCuts) {
            best = face;
            bestCuts = cutCount;
        }
    }
    return best;
}

} // namespace

std::vector<uint32_t> BspTree::backToFront() const {
    std::vector<uint32_t> order;
    order.reserve(nodePieces.size());
    // In-order walk with an explicit stack: back subtree, the node's pieces, front subtree.
    std::vector<std::pair<int32_t, bool>> stack; // (node, back subtree already done)
    if (root >= 0)
        stack.push_back({root, false});
    while (!stack.empty()) {
        auto [n, backDone] = stack.back();
        stack.pop_back();
        const BspNode& node = nodes[size_t(n)];
        if (!backDone) {
            stack.push_back({n, true});
            if (node.back >= 0)
                stack.push_back({node.back, false});
            continue;
        }
        // Coplanar pieces in reverse list order: the earliest face is painted last and wins,
        // as with a `less` z-buffer.
        for (uint32_t k = node.pieceCount; k-- > 0;)
            order.push_back(nodePieces[node.firstPiece + k]);
        if (node.front >= 0)
            stack.push_back({node.front, false});
    }
    return order;
}

BspTree buildBsp(const Mesh& mesh, const std::vector<uint32_t>& faces, BspSplitter splitter) {
    BspTree tree;
    std::vector<DepthPlane> facePlane(mesh.triangleCount());
    std::vector<uint32_t> list;
    list.reserve(faces.size());
    for (uint32_t f : faces) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        if (!depthPlaneOf(v, facePlane[f]))
            throw InputError("bsp: triangle " + std::to_string(f) + " has zero screen area");
        BspPiece p;
        p.face = f;
        for (int k = 0; k < 3; ++k) {
            p.v[k] = v[k];
            p.bary[k] = Vec3(0.0);
            p.bary[k][k] = 1.0;
        }
        list.push_back(uint32_t(tree.pieces.size()));
        tree.pieces.push_back(p);
    }
    // While building, a piece holds only the half-planes its own split added (in `own`) and
    // the piece it was cut from (`parent`); the pieces that end in a node get their lineage's
    // planes at the end, so a piece cut k times costs O(k) once, not at every cut.
    std::vector<int32_t> parent(tree.pieces.size(), -1);
    std::vector<HalfPlane> own;

    struct Work {
        int32_t parent; // −1: the root
        bool front;
        uint64_t depth;
        std::vector<uint32_t> list;
    };
    std::vector<Work> stack;
    if (!list.empty())
        stack.push_back({-1, false, 1, std::move(list)});
    while (!stack.empty()) {
        Work w = std::move(stack.back());
        stack.pop_back();
        const int32_t id = int32_t(tree.nodes.size());
        if (w.parent < 0)
            tree.root = id;
        else if (w.front)
            tree.nodes[size_t(w.parent)].front = id;
        else
            tree.nodes[size_t(w.parent)].back = id;
        tree.maxDepth = std::max(tree.maxDepth, w.depth);
        tree.planeTests += w.list.size();
        const uint32_t splitterFace = chooseSplitter(tree.pieces, facePlane, w.list, splitter);
        const DepthPlane plane = facePlane[splitterFace];
        BspNode node;
        node.plane = plane;
        node.firstPiece = uint32_t(tree.nodePieces.size());
        std::vector<uint32_t> frontList, backList;
        for (uint32_t pi : w.list) {
            const BspPiece piece = tree.pieces[pi]; // copy: pieces may grow below
            if (piece.face == splitterFace) {
                tree.nodePieces.push_back(pi);
                continue;
            }
            double d[3];
            int side[3];
            bool anyFront = false, anyBack = false;
            for (int k = 0; k < 3; ++k) {
                d[k] = plane.behind(piece.v[k]);
                const double tol = plane.tolerance(piece.v[k]);
                side[k] = d[k] > tol ? 1 : (d[k] < -tol ? -1 : 0);
                anyBack = anyBack || side[k] > 0;
                anyFront = anyFront || side[k] < 0;
            }
            if (!anyFront && !anyBack) {
                tree.nodePieces.push_back(pi);
            } else if (!anyFront) {
                backList.push_back(pi);
            } else if (!anyBack) {
                frontList.push_back(pi);
            } else {
                // Sutherland–Hodgman against the plane: a polygon on each side (≤ 4 vertices).
                ++tree.splits;
                PolyVertex sides[2][4];
                int counts[2] = {0, 0}; // 0: back, 1: front
                for (int k = 0; k < 3; ++k) {
                    const int j = (k + 1) % 3;
                    const PolyVertex a{piece.v[k], piece.bary[k]};
                    const PolyVertex b{piece.v[j], piece.bary[j]};
                    if (side[k] >= 0)
                        sides[0][counts[0]++] = a;
                    if (side[k] <= 0)
                        sides[1][counts[1]++] = a;
                    if (side[k] * side[j] < 0) {
                        const PolyVertex s = splitPoint(a, b, d[k], d[j]);
                        sides[0][counts[0]++] = s;
                        sides[1][counts[1]++] = s;
                    }
                }
                const DepthPlane& fp = facePlane[piece.face];
                for (int s = 0; s < 2; ++s) {
                    const PolyVertex* poly = sides[s];
                    const int n = counts[s];
                    std::vector<uint32_t>& dest = s == 0 ? backList : frontList;
                    // Fan from vertex 0; a quad's diagonal 0–2 splits it by a half-plane
                    // L = (v2 − v0) × (p − v0), kept on v1's side by the first triangle.
                    HalfPlane diag;
                    if (n == 4) {
                        diag.x0 = poly[0].p.x;
                        diag.y0 = poly[0].p.y;
                        diag.a = -(poly[2].p.y - poly[0].p.y);
                        diag.b = poly[2].p.x - poly[0].p.x;
                        diag.c = 0.0;
                        diag.keepNonNegative = diag.value(poly[1].p.x, poly[1].p.y) >= 0.0;
                    }
                    for (int t = 0; t + 2 < n; ++t) {
                        BspPiece child;
                        child.face = piece.face;
                        const int idx[3] = {0, t + 1, t + 2};
                        for (int k = 0; k < 3; ++k) {
                            child.v[k] = poly[idx[k]].p;
                            child.bary[k] = poly[idx[k]].bary;
                        }
                        child.clipBegin = uint32_t(own.size());
                        own.push_back(splitLine(fp, plane, s == 0));
                        if (n == 4) {
                            HalfPlane hd = diag;
                            if (t == 1)
                                hd.keepNonNegative = !diag.keepNonNegative;
                            own.push_back(hd);
                        }
                        child.clipCount = uint32_t(own.size()) - child.clipBegin;
                        dest.push_back(uint32_t(tree.pieces.size()));
                        tree.pieces.push_back(child);
                        parent.push_back(int32_t(pi));
                    }
                }
            }
        }
        node.pieceCount = uint32_t(tree.nodePieces.size()) - node.firstPiece;
        tree.nodes.push_back(node);
        std::vector<uint32_t>().swap(w.list);
        if (!backList.empty())
            stack.push_back({id, false, w.depth + 1, std::move(backList)});
        if (!frontList.empty())
            stack.push_back({id, true, w.depth + 1, std::move(frontList)});
    }
    // Each piece of a node: the half-planes of its lineage, oldest cut first, leaving out those
    // of earlier cuts that keep every pixel centre of the box it is drawn over (they decide
    // nothing there); its own cut's are always kept, so a cut piece keeps its box.
    std::vector<uint32_t> lineage;
    for (uint32_t pi : tree.nodePieces) {
        lineage.clear();
        for (int32_t a = int32_t(pi); a >= 0; a = parent[size_t(a)])
            lineage.push_back(uint32_t(a));
        const PixelRect box = pieceBox(tree.pieces[pi]);
        const uint32_t begin = uint32_t(tree.halfPlanes.size());
        for (auto a = lineage.rbegin(); a != lineage.rend(); ++a) {
            const BspPiece& piece = tree.pieces[*a];
            for (uint32_t h = piece.clipBegin; h < piece.clipBegin + piece.clipCount; ++h)
                if (*a == pi || !keepsAll(own[h], box))
                    tree.halfPlanes.push_back(own[h]);
        }
        tree.pieces[pi].clipBegin = begin;
        tree.pieces[pi].clipCount = uint32_t(tree.halfPlanes.size()) - begin;
    }
    for (int32_t a : parent)
        if (a >= 0)
            tree.pieces[size_t(a)].clipBegin = tree.pieces[size_t(a)].clipCount = 0;
    return tree;
}

Mesh bspSplitMesh(const Mesh& mesh, const BspTree& tree) {
    Mesh out;
    out.space = Space::Screen;
    out.materials = mesh.materials;
    out.shading = mesh.shading;
    out.pixelLighting = mesh.pixelLighting;
    const size_t nv = mesh.vertexCount();
    const bool hasN = mesh.normals.size() == nv && nv > 0;
    const bool hasC = mesh.colors.size() == nv && nv > 0;
    const bool hasT = mesh.texcoords.size() == nv && nv > 0;
    const bool hasSP = mesh.shadePositions.size() == nv && nv > 0;
    const bool hasSN = mesh.shadeNormals.size() == nv && nv > 0;
    const size_t nf = mesh.triangleCount();
    for (uint32_t pi : tree.backToFront()) {
        const BspPiece& p = tree.pieces[pi];
        const uint32_t* src = &mesh.indices[3 * size_t(p.face)];
        const auto mix = [&](const auto& a, const Vec3& w) {
            return w.x * a[src[0]] + w.y * a[src[1]] + w.z * a[src[2]];
        };
        for (int k = 0; k < 3; ++k) {
            out.indices.push_back(uint32_t(out.positions.size()));
            out.positions.push_back(p.v[k]);
            if (hasN)
                out.normals.push_back(mix(mesh.normals, p.bary[k]));
            if (hasC)
                out.colors.push_back(mix(mesh.colors, p.bary[k]));
            if (hasT)
                out.texcoords.push_back(mix(mesh.texcoords, p.bary[k]));
            if (hasSP)
                out.shadePositions.push_back(mix(mesh.shadePositions, p.bary[k]));
            if (hasSN)
                out.shadeNormals.push_back(mix(mesh.shadeNormals, p.bary[k]));
        }
        out.faceIds.push_back(uint32_t(primIdOf(mesh, p.face)));
        if (mesh.faceNormals.size() == nf)
            out.faceNormals.push_back(mesh.faceNormals[p.face]);
        if (mesh.faceColors.size() == nf)
            out.faceColors.push_back(mesh.faceColors[p.face]);
        if (mesh.faceMaterials.size() == nf)
            out.faceMaterials.push_back(mesh.faceMaterials[p.face]);
    }
    return out;
}

BspEstimate estimateBsp(const Mesh& mesh, const std::vector<uint32_t>& faces,
                        BspSplitter splitter) {
    BspEstimate e;
    const size_t n = faces.size(), m = 512;
    if (n < kBspEstimateFrom)
        return e;
    // Every (n / k)-th face: a subset spread over the whole mesh, the same on every run, as a
    // mesh of its own (so the build's per-face arrays are k long, not the mesh's length).
    const auto sample = [&](size_t k) {
        Mesh subset;
        subset.space = mesh.space;
        std::vector<uint32_t> subsetFaces(k);
        for (size_t i = 0; i < k; ++i) {
            Vec4 v[3];
            gatherTriangle(mesh, faces[i * n / k], v);
            for (int j = 0; j < 3; ++j) {
                subset.indices.push_back(uint32_t(subset.positions.size()));
                subset.positions.push_back(v[j]);
            }
            subsetFaces[i] = uint32_t(i);
        }
        return buildBsp(subset, subsetFaces, splitter);
    };
    const BspTree small = sample(m), large = sample(4 * m);
    const auto extrapolate = [&](double wSmall, double wLarge, double lowest, double& exponent) {
        // α = log₄(W(4m) / W(m)); W(n) = W(4m) · (n / 4m)^α.
        exponent =
            std::clamp(std::log(wLarge / std::max(wSmall, 1.0)) / std::log(4.0), lowest, 3.0);
        return wLarge * std::pow(double(n) / double(4 * m), exponent);
    };
    double nodeExponent = 0;
    e.sampled = true;
    // Every piece is tested at least once (α ≥ 1); coplanar faces share a node (α ≥ 0).
    e.planeTests = extrapolate(double(small.planeTests), double(large.planeTests), 1.0, e.exponent);
    e.nodes =
        extrapolate(double(small.nodes.size()), double(large.nodes.size()), 0.0, nodeExponent);
    e.seconds = kBspSecondsPerPlaneTest * e.planeTests + kBspSecondsPerNode * e.nodes;
    return e;
}

std::string bspEstimateText(size_t faces, const BspEstimate& e) {
    char text[320];
    std::snprintf(text, sizeof text,
                  "a BSP tree over %zu triangles would take about %.0f s (%.2g plane tests and "
                  "%.2g nodes at %.0f ns and %.0f µs each; plane tests grow as n^%.2f on this "
                  "mesh%s)",
                  faces, e.seconds, e.planeTests, e.nodes, kBspSecondsPerPlaneTest * 1e9,
                  kBspSecondsPerNode * 1e6, e.exponent,
                  e.exponent > 1.8 ? ", a chain as a convex mesh gives" : "");
    return text;
}

void renderBsp(const Mesh& mesh, Framebuffer& fb, const BspSettings& settings,
               const FragmentShader& shade, BspCounters& counters, BspTimes* times) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const PixelRect rect = beginScreenDraw("bsp", mesh, fb, shade, settings.raster.scissor);
    const int threads = resolveThreads("bsp", settings.threads);
    BspCounters c;
    const size_t nf = mesh.triangleCount();
    c.trianglesIn = nf;
    std::vector<uint32_t> faces;
    std::vector<PixelRect> faceBounds(nf);
    for (size_t f = 0; f < nf; ++f) {
        Vec4 v[3];
        gatherTriangle(mesh, f, v);
        TriangleSetup t;
        try {
            t = setupTriangle(v, settings.raster);
        } catch (const InputError& e) {
            throw InputError("bsp: triangle " + std::to_string(f) + ": " + e.what());
        }
        DepthPlane plane;
        if (t.degenerate() || !depthPlaneOf(v, plane)) {
            ++c.degenerate;
            continue;
        }
        if (settings.cullBackFaces && t.winding != settings.frontFace) {
            ++c.culled;
            continue;
        }
        faceBounds[f] = t.boundsIn(rect);
        if (faceBounds[f].empty()) {
            ++c.offscreen;
            continue;
        }
        faces.push_back(uint32_t(f));
    }
    c.inTree = faces.size();
    const bool warns = settings.warn && settings.warnSeconds > 0;
    if (settings.maxSeconds > 0 || warns) {
        const BspEstimate e = estimateBsp(mesh, faces, settings.splitter);
        c.estimatedPlaneTests = e.planeTests;
        c.estimatedNodes = e.nodes;
        c.estimatedSeconds = e.seconds;
        char limit[160];
        if (settings.maxSeconds > 0 && e.seconds > settings.maxSeconds) {
            std::snprintf(limit, sizeof limit,
                          ", more than max_estimated_seconds = %g; raise max_estimated_seconds "
                          "(0: no limit) or use visibility.zbuffer or visibility.raycast",
                          settings.maxSeconds);
            throw InputError(bspEstimateText(faces.size(), e) + limit);
        }
        if (warns && e.seconds > settings.warnSeconds)
            settings.warn(bspEstimateText(faces.size(), e) + "; building it");
    }
    const BspTree tree = buildBsp(mesh, faces, settings.splitter);
    const auto built = Clock::now();
    c.nodes = tree.nodes.size();
    c.splits = tree.splits;
    c.planeTests = tree.planeTests;
    c.pieces = tree.nodePieces.size();
    c.maxDepth = tree.maxDepth;

    std::vector<DrawItem> items;
    items.reserve(tree.nodePieces.size());
    for (uint32_t pi : tree.backToFront()) {
        const BspPiece& p = tree.pieces[pi];
        DrawItem item;
        item.face = p.face;
        item.clipBegin = p.clipBegin;
        item.clipCount = p.clipCount;
        item.bounds = faceBounds[p.face];
        if (p.clipCount > 0)
            item.bounds = item.bounds.intersect(pieceBox(p));
        if (item.bounds.empty())
            continue;
        items.push_back(item);
    }
    c.drawn = items.size();
    OrderedDrawCounters dc;
    drawInOrder(mesh, fb, items, tree.halfPlanes, settings.raster, threads, shade, dc);
    c.fragments = dc.fragments;
    c.depthClipped = dc.depthClipped;
    c.overdraw = dc.overdraw;
    counters = c;
    if (times) {
        const auto ms = [](Clock::duration d) {
            return std::chrono::duration<double, std::milli>(d).count();
        };
        times->buildMs = ms(built - start);
        times->drawMs = ms(Clock::now() - built);
    }
}

} // namespace rf
