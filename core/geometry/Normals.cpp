// mesh@S → mesh@S: face normals by cross product, vertex normals by averaging, orientation.
#include "core/geometry/Normals.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/geometry/UnitVectors.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <unordered_map>
#include <utility>

namespace rf {

namespace {

Vec3 xyz(const Vec4& p) { return Vec3(p.x, p.y, p.z); }

double maxAbs(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

/// (p2 − p1) × (p3 − p1) with each edge divided by its largest component: the direction is
/// that of the true cross product and no intermediate overflows or underflows.
Vec3 scaledCross(const Vec3& p1, const Vec3& p2, const Vec3& p3) {
    Vec3 e1 = p2 - p1, e2 = p3 - p1;
    const double s1 = maxAbs(e1), s2 = maxAbs(e2);
    if (!(s1 > 0.0) || !(s2 > 0.0) || !std::isfinite(s1) || !std::isfinite(s2))
        return Vec3(0.0);
    return glm::cross(e1 / s1, e2 / s2);
}

/// v / |v| after dividing v by its largest component: the same direction, exactly
/// normalize(±1, ±1, ±1) for a sum along an axis or a diagonal, and no overflow.
Vec3 normalizeScaled(const Vec3& v) {
    const double s = maxAbs(v);
    if (!(s > 0.0) || !std::isfinite(s))
        return Vec3(0.0);
    return normalizeOrZero(v / s);
}

/// The angle at p1 between p2 − p1 and p3 − p1, atan2(|e1 × e2|, e1 · e2), the edges scaled
/// by their largest component (exact for the right angles and halves of them of a cube).
double cornerAngle(const Vec3& p1, const Vec3& p2, const Vec3& p3) {
    Vec3 e1 = p2 - p1, e2 = p3 - p1;
    const double s1 = maxAbs(e1), s2 = maxAbs(e2);
    if (!(s1 > 0.0) || !(s2 > 0.0) || !std::isfinite(s1) || !std::isfinite(s2))
        return 0.0;
    e1 /= s1;
    e2 /= s2;
    return std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
}

/// What triangle (p[0], p[1], p[2]) adds to the normal of its corner k.
[[gnu::always_inline]] inline Vec3 contribution(NormalWeighting weighting, const Vec3 p[3], int k) {
    switch (weighting) {
    case NormalWeighting::Area: {
        // |(p2 − p1) × (p3 − p1)| = 2·area: the plain cross product weights by area.
        const Vec3 c = glm::cross(p[1] - p[0], p[2] - p[0]);
        return isFinite(c) ? c : faceNormal(p[0], p[1], p[2]); // overflow: the direction only
    }
    case NormalWeighting::Plain: return faceNormal(p[0], p[1], p[2]);
    case NormalWeighting::Angle: {
        const Vec3 n = faceNormal(p[0], p[1], p[2]);
        if (n == Vec3(0.0))
            return n;
        return n * cornerAngle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
    }
    }
    return Vec3(0.0);
}

Vec3 normalizeSum(NormalWeighting weighting, const Vec3& sum) {
    return weighting == NormalWeighting::Angle ? normalizeScaled(sum) : normalizeOrZero(sum);
}

/// cos(deg) for deg in [0, 180], exact where the cosine is a double: 0°, 60°, 90°, 120°, 180°.
double cosDegrees(double deg) {
    if (deg == 0.0)
        return 1.0;
    if (deg == 60.0)
        return 0.5;
    if (deg == 90.0)
        return 0.0;
    if (deg == 120.0)
        return -0.5;
    if (deg == 180.0)
        return -1.0;
    return std::cos(deg * (std::numbers::pi / 180.0));
}

} // namespace

Vec3 faceNormal(const Vec3& p1, const Vec3& p2, const Vec3& p3) {
    return normalizeOrZero(scaledCross(p1, p2, p3));
}

void computeFaceNormals(Mesh& mesh, int threads) {
    const Mesh& in = mesh;
    const size_t faces = in.triangleCount();
    std::vector<Vec3> normals(faces);
    const Vec4* p = in.positions.data();
    const uint32_t* idx = in.indices.data();
    Vec3* out = normals.data();
    parallelFor(faces, threads, [&](size_t begin, size_t end) {
        for (size_t f = begin; f < end; ++f) {
            const uint32_t* t = idx + 3 * f;
            out[f] = faceNormal(xyz(p[t[0]]), xyz(p[t[1]]), xyz(p[t[2]]));
        }
    });
    mesh.faceNormals = std::move(normals);
}

void computeVertexNormals(Mesh& mesh, bool areaWeighted, int threads) {
    computeVertexNormals(mesh, areaWeighted ? NormalWeighting::Area : NormalWeighting::Plain,
                         threads);
}

namespace {

/// What triangle f adds to its corners (the same at every corner unless the weighting is by
/// angle); corners whose vertex `adds` rejects are left out.
template <class Adds>
[[gnu::always_inline]] inline void addTriangle(NormalWeighting weighting, const Vec4* p,
                                               const uint32_t* t, Vec3* sum, Adds adds) {
    const Vec3 corners[3] = {xyz(p[t[0]]), xyz(p[t[1]]), xyz(p[t[2]])};
    if (weighting == NormalWeighting::Angle) {
        for (int k = 0; k < 3; ++k)
            if (adds(t[k]))
                sum[t[k]] += contribution(weighting, corners, k);
        return;
    }
    const Vec3 c = contribution(weighting, corners, 0); // the same at every corner
    for (int k = 0; k < 3; ++k)
        if (adds(t[k]))
            sum[t[k]] += c;
}

/// Throws unless every index names a vertex of the mesh.
void checkIndices(const Mesh& mesh) {
    const uint32_t* idx = mesh.indices.data();
    const size_t n = mesh.indices.size(), vertices = mesh.vertexCount();
    if (const size_t i = firstIndexAtLeast(idx, n, vertices); i < n)
        throw InputError("triangle " + std::to_string(i / 3) + " uses vertex " +
                         std::to_string(idx[i]) + " of " + std::to_string(vertices));
}

/// Fewest triangles per part of the cut by triangle ranges.
constexpr size_t kNormalFacesPerPart = 32768;

/// The sums by vertex ranges: part k owns vertices [k·V/parts, (k+1)·V/parts) and walks every
/// triangle in order, adding each contribution only to the vertices it owns.
void sumsByVertexRanges(const Mesh& mesh, NormalWeighting weighting, size_t parts, int threads,
                        Vec3* sum) {
    const size_t faces = mesh.triangleCount(), vertices = mesh.vertexCount();
    const Vec4* p = mesh.positions.data();
    const uint32_t* idx = mesh.indices.data();
    parallelFor(
        parts, threads,
        [&](size_t firstPart, size_t endPart) {
            for (size_t part = firstPart; part < endPart; ++part) {
                const uint64_t lo = uint64_t(vertices) * part / parts;
                const uint64_t hi = uint64_t(vertices) * (part + 1) / parts;
                auto owned = [&](uint32_t v) { return v >= lo && v < hi; };
                for (size_t f = 0; f < faces; ++f) {
                    const uint32_t* t = idx + 3 * f;
                    if (owned(t[0]) || owned(t[1]) || owned(t[2]))
                        addTriangle(weighting, p, t, sum, owned);
                }
            }
        },
        1);
}

} // namespace

namespace detail {

size_t vertexNormalSums(const Mesh& mesh, NormalWeighting weighting, size_t parts, int threads,
                        Vec3* sum) {
    const size_t faces = mesh.triangleCount(), vertices = mesh.vertexCount();
    const Vec4* p = mesh.positions.data();
    const uint32_t* idx = mesh.indices.data();
    parts = std::clamp<size_t>(parts, 1, std::max<size_t>(faces, 1));
    if (parts == 1) {
        for (size_t f = 0; f < faces; ++f)
            addTriangle(weighting, p, idx + 3 * f, sum, [](uint32_t) { return true; });
        return 0;
    }
    // Part k takes triangles [k·F/parts, (k+1)·F/parts). A vertex that only one part's
    // triangles use gets all its additions there, in triangle order. A vertex shared by two
    // parts (a seam) gets none there: its triangles are listed, and after the parts they add
    // to it one part after another, so in triangle order too. A mesh whose triangles come in
    // patches has few seams (an icosphere cut in two: its equator); where most vertices are
    // seams, the vertex ranges do better, and give the same sums.
    auto range = [&](size_t k) {
        return std::pair<size_t, size_t>(faces * k / parts, faces * (k + 1) / parts);
    };
    // used[k·V + v]: part k uses vertex v (plain stores, no read: marking has no chain of
    // dependent updates); seam[v]: more than one part does.
    std::vector<uint8_t> used(parts * vertices, 0), seam(vertices);
    parallelFor(
        parts, threads,
        [&](size_t k0, size_t k1) {
            for (size_t k = k0; k < k1; ++k) {
                uint8_t* mark = &used[k * vertices];
                const auto [f0, f1] = range(k);
                for (size_t c = 3 * f0; c < 3 * f1; ++c)
                    mark[idx[c]] = 1;
            }
        },
        1);
    std::vector<size_t> seamsIn((vertices + kParallelGrain - 1) / kParallelGrain, 0);
    parallelFor(vertices, threads, [&](size_t begin, size_t end) {
        size_t n = 0;
        for (size_t v = begin; v < end; ++v) {
            unsigned partsUsing = 0;
            for (size_t k = 0; k < parts; ++k)
                partsUsing += used[k * vertices + v];
            seam[v] = partsUsing > 1 ? 1 : 0;
            n += seam[v];
        }
        seamsIn[begin / kParallelGrain] = n;
    });
    size_t seams = 0;
    for (size_t n : seamsIn)
        seams += n;
    if (seams > vertices / 8) {
        sumsByVertexRanges(mesh, weighting, parts, threads, sum);
        return seams;
    }
    const uint8_t* seamOf = seam.data();
    auto isSeam = [seamOf](uint32_t v) { return seamOf[v] != 0; };
    std::vector<std::vector<uint32_t>> seamFaces(parts);
    parallelFor(
        parts, threads,
        [&](size_t k0, size_t k1) {
            for (size_t k = k0; k < k1; ++k) {
                const auto [f0, f1] = range(k);
                for (size_t f = f0; f < f1; ++f) {
                    const uint32_t* t = idx + 3 * f;
                    if (isSeam(t[0]) || isSeam(t[1]) || isSeam(t[2])) {
                        seamFaces[k].push_back(uint32_t(f));
                        addTriangle(weighting, p, t, sum, [&](uint32_t v) { return !isSeam(v); });
                    } else {
                        addTriangle(weighting, p, t, sum, [](uint32_t) { return true; });
                    }
                }
            }
        },
        1);
    for (size_t k = 0; k < parts; ++k)
        for (const uint32_t f : seamFaces[k])
            addTriangle(weighting, p, idx + 3 * size_t(f), sum, isSeam);
    return seams;
}

} // namespace detail

void computeVertexNormals(Mesh& mesh, NormalWeighting weighting, int threads) {
    const size_t faces = mesh.triangleCount(), vertices = mesh.vertexCount();
    checkIndices(mesh);
    std::vector<Vec3> normals(vertices, Vec3(0.0)); // the sums, normalized in place at the end
    Vec3* sum = normals.data();
    const size_t parts = std::max<size_t>(
        1, std::min<size_t>(faces / kNormalFacesPerPart, size_t(parallelWorkers(threads))));
    detail::vertexNormalSums(mesh, weighting, parts, threads, sum);
    parallelFor(vertices, threads, [&](size_t begin, size_t end) {
        if (weighting == NormalWeighting::Angle)
            for (size_t v = begin; v < end; ++v)
                sum[v] = normalizeSum(weighting, sum[v]);
        else // normalizeOrZero, four at a time
            normalizeAll(nullptr, sum + begin, sum + begin, end - begin);
    });
    mesh.normals = std::move(normals);
    mesh.normalsGiven = false;
}

size_t computeCreaseNormals(Mesh& mesh, double creaseAngleDeg, NormalWeighting weighting,
                            int threads) {
    if (!(creaseAngleDeg >= 0.0 && creaseAngleDeg <= 180.0))
        throw InputError("crease angle must be in [0, 180] degrees, got " +
                         std::to_string(creaseAngleDeg));
    const Mesh& in = mesh; // reads never detach the shared arrays
    const size_t faces = in.triangleCount(), vertices = in.vertexCount();
    const Vec4* p = in.positions.data();
    const uint32_t* idx = in.indices.data();
    if (creaseAngleDeg == 180.0) { // no two triangles bend by more: nothing is split
        computeVertexNormals(mesh, weighting, threads);
        return 0;
    }
    if (3 * uint64_t(faces) > std::numeric_limits<uint32_t>::max())
        throw InputError("crease splitting takes at most 2^32 triangle corners, the mesh has " +
                         std::to_string(3 * uint64_t(faces)));
    checkIndices(mesh);
    const double cosLimit = cosDegrees(creaseAngleDeg);

    std::vector<Vec3> faceN(faces);
    parallelFor(faces, threads, [&](size_t begin, size_t end) {
        for (size_t f = begin; f < end; ++f) {
            const uint32_t* t = idx + 3 * f;
            faceN[f] = faceNormal(xyz(p[t[0]]), xyz(p[t[1]]), xyz(p[t[2]]));
        }
    });

    // The corners c = 3f + k of vertex v, in triangle order: corners[first[v] .. first[v + 1]).
    std::vector<uint32_t> first(vertices + 1, 0);
    for (size_t c = 0; c < 3 * faces; ++c)
        ++first[idx[c] + 1];
    for (size_t v = 0; v < vertices; ++v)
        first[v + 1] += first[v];
    std::vector<uint32_t> corners(3 * faces);
    {
        std::vector<uint32_t> fill(first.begin(), first.end() - 1);
        for (size_t c = 0; c < 3 * faces; ++c)
            corners[fill[idx[c]]++] = uint32_t(c);
    }

    // 1. Per vertex, its smooth groups: label[c] is the group of corner c around its vertex,
    // groups numbered 0, 1, ... in the order of their first corner; groups[v] counts them.
    std::vector<uint32_t> label(3 * faces, 0);
    std::vector<uint32_t> groups(vertices, 0);
    parallelFor(
        vertices, threads,
        [&](size_t begin, size_t end) {
            std::vector<uint32_t> parent;
            std::vector<std::pair<uint32_t, uint32_t>> edges; // (other end w, local corner)
            std::vector<uint32_t> names;
            auto find = [&](uint32_t i) {
                while (parent[i] != i)
                    i = parent[i] = parent[parent[i]];
                return i;
            };
            for (size_t v = begin; v < end; ++v) {
                const uint32_t* around = corners.data() + first[v];
                const uint32_t m = first[v + 1] - first[v];
                if (m == 0)
                    continue;
                parent.resize(m);
                edges.clear();
                for (uint32_t i = 0; i < m; ++i) {
                    parent[i] = i;
                    const uint32_t c = around[i], f = c / 3;
                    if (faceN[f] == Vec3(0.0))
                        continue; // a zero-area triangle joins nothing
                    for (uint32_t k = 1; k <= 2; ++k) {
                        const uint32_t w = idx[3 * f + (c % 3 + k) % 3];
                        if (w != v)
                            edges.emplace_back(w, i);
                    }
                }
                // Triangles around v that share the edge (v, w) are joined when they bend by no
                // more than the crease angle: n1 · n2 ≥ cos(angle).
                std::sort(edges.begin(), edges.end());
                for (size_t a = 0; a < edges.size();) {
                    size_t b = a;
                    while (b < edges.size() && edges[b].first == edges[a].first)
                        ++b;
                    for (size_t i = a; i < b; ++i)
                        for (size_t j = i + 1; j < b; ++j) {
                            const uint32_t ci = around[edges[i].second];
                            const uint32_t cj = around[edges[j].second];
                            if (glm::dot(faceN[ci / 3], faceN[cj / 3]) >= cosLimit) {
                                const uint32_t ri = find(edges[i].second);
                                const uint32_t rj = find(edges[j].second);
                                if (ri != rj)
                                    parent[std::max(ri, rj)] = std::min(ri, rj);
                            }
                        }
                    a = b;
                }
                // Groups named in corner order; zero-area corners take group 0.
                names.assign(m, std::numeric_limits<uint32_t>::max());
                uint32_t count = 0;
                for (uint32_t i = 0; i < m; ++i) {
                    const uint32_t c = around[i];
                    if (faceN[c / 3] == Vec3(0.0))
                        continue;
                    uint32_t& name = names[find(i)];
                    if (name == std::numeric_limits<uint32_t>::max())
                        name = count++;
                    label[c] = name;
                }
                groups[v] = std::max<uint32_t>(count, 1);
            }
        },
        1024);

    // 2. Copies: group g ≥ 1 of vertex v becomes vertex vertices + copyStart[v] + g − 1.
    std::vector<uint64_t> copyStart(vertices + 1, 0);
    for (size_t v = 0; v < vertices; ++v)
        copyStart[v + 1] = copyStart[v] + (groups[v] > 1 ? groups[v] - 1 : 0);
    const uint64_t copies = copyStart[vertices];
    if (vertices + copies > uint64_t(std::numeric_limits<uint32_t>::max()))
        throw InputError("crease splitting would give more than 2^32 vertices");
    const size_t total = vertices + size_t(copies);
    auto vertexOf = [&](size_t v, uint32_t g) {
        return g == 0 ? uint32_t(v) : uint32_t(vertices + copyStart[v] + g - 1);
    };

    // 3. Each group's normal: its corners' contributions, added in triangle order.
    std::vector<Vec3> normals(total, Vec3(0.0));
    parallelFor(vertices, threads, [&](size_t begin, size_t end) {
        for (size_t v = begin; v < end; ++v)
            for (uint32_t i = first[v]; i < first[v + 1]; ++i) {
                const uint32_t c = corners[i], f = c / 3;
                const uint32_t* t = idx + 3 * f;
                const Vec3 pts[3] = {xyz(p[t[0]]), xyz(p[t[1]]), xyz(p[t[2]])};
                normals[vertexOf(v, label[c])] += contribution(weighting, pts, int(c % 3));
            }
        for (size_t v = begin; v < end; ++v)
            for (uint32_t g = 0; g < std::max(groups[v], 1u); ++g) {
                Vec3& n = normals[vertexOf(v, g)];
                n = normalizeSum(weighting, n);
            }
    });

    if (copies > 0) {
        const bool outward = in.orientedOutward();
        // Every per-vertex array gets v's entry again for each copy of v.
        auto extend = [&](auto& array) {
            if (array.empty())
                return;
            auto& a = array.mut();
            a.reserve(total);
            for (size_t v = 0; v < vertices; ++v)
                for (uint32_t g = 1; g < groups[v]; ++g)
                    a.push_back(a[v]);
        };
        extend(mesh.positions);
        extend(mesh.colors);
        extend(mesh.texcoords);
        extend(mesh.shadePositions);
        extend(mesh.shadeNormals);
        uint32_t* outIndices = mesh.indices.mutableData();
        for (size_t c = 0; c < 3 * faces; ++c)
            if (label[c] != 0)
                outIndices[c] = vertexOf(outIndices[c], label[c]);
        if (outward) // the same triangles, wound the same way, at the same points
            mesh.markOrientedOutward();
    }
    mesh.normals = std::move(normals);
    mesh.normalsGiven = false;
    return size_t(copies);
}

double signedVolume(const Mesh& mesh) {
    if (mesh.positions.empty())
        return 0.0;
    Vec3 c(0.0);
    for (const auto& p : mesh.positions)
        c += xyz(p);
    c /= double(mesh.positions.size());
    double sixV = 0.0;
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        const uint32_t* t = &mesh.indices[3 * f];
        const Vec3 a = xyz(mesh.positions[t[0]]) - c, b = xyz(mesh.positions[t[1]]) - c,
                   d = xyz(mesh.positions[t[2]]) - c;
        sixV += glm::dot(a, glm::cross(b, d));
    }
    return sixV / 6.0;
}

size_t orientOutward(Mesh& mesh) {
    if (mesh.orientedOutward())
        return 0;          // outward by construction: the walk below would flip nothing
    const Mesh& in = mesh; // reads never detach the shared arrays
    const size_t faces = in.triangleCount();
    if (faces == 0)
        return 0;
    const Vec4* positions = in.positions.data();
    const uint32_t* indices = in.indices.data();
    auto point = [&](size_t f, int k) { return xyz(positions[indices[3 * f + size_t(k)]]); };

    // 1. Weld vertices by exact position (−0 and +0 are the same point).
    struct PositionHash {
        size_t operator()(const Vec3& p) const {
            uint64_t h = 1469598103934665603ULL;
            for (int k = 0; k < 3; ++k) {
                double c = p[k] == 0.0 ? 0.0 : p[k];
                uint64_t bits;
                std::memcpy(&bits, &c, sizeof bits);
                h = (h ^ bits) * 1099511628211ULL;
            }
            return size_t(h);
        }
    };
    std::unordered_map<Vec3, uint32_t, PositionHash> weld;
    weld.reserve(in.vertexCount());
    std::vector<uint32_t> canonical(in.vertexCount());
    for (size_t v = 0; v < in.vertexCount(); ++v) {
        Vec3 p = xyz(positions[v]);
        for (int k = 0; k < 3; ++k)
            if (p[k] == 0.0)
                p[k] = 0.0;
        canonical[v] = weld.try_emplace(p, uint32_t(weld.size())).first->second;
    }

    // 2. Directed edges keyed by their undirected (min, max) pair, sorted to group them.
    struct EdgeUse {
        uint64_t key;
        uint32_t face;
        bool forward; ///< runs min → max
    };
    std::vector<EdgeUse> uses;
    uses.reserve(3 * faces);
    for (size_t f = 0; f < faces; ++f)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = canonical[indices[3 * f + size_t(k)]];
            uint32_t b = canonical[indices[3 * f + size_t((k + 1) % 3)]];
            if (a == b)
                continue;
            uses.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), uint32_t(f), a < b});
        }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
        return x.key != y.key ? x.key < y.key : x.face < y.face;
    });

    // Manifold edges (exactly two uses) link neighbours; `same` = both run the same way, so
    // one of the two must be flipped relative to the other. A face has at most three edge
    // uses, each giving it at most one link: links of face f are links[3f .. 3f + linkCount[f]).
    struct Link {
        uint32_t other;
        bool same;
    };
    std::vector<Link> links(3 * faces);
    std::vector<uint8_t> linkCount(faces, 0);
    auto addLink = [&](uint32_t f, Link l) { links[3 * size_t(f) + linkCount[f]++] = l; };
    std::vector<uint8_t> touchesOpenEdge(faces, 0);
    for (size_t i = 0; i < uses.size();) {
        size_t j = i;
        while (j < uses.size() && uses[j].key == uses[i].key)
            ++j;
        if (j - i == 2) {
            const bool same = uses[i].forward == uses[i + 1].forward;
            addLink(uses[i].face, {uses[i + 1].face, same});
            addLink(uses[i + 1].face, {uses[i].face, same});
        } else {
            for (size_t k = i; k < j; ++k)
                touchesOpenEdge[uses[k].face] = 1;
        }
        i = j;
    }

    // 3. Walk each piece, making neighbours consistent with the first triangle of the piece.
    // The faces of piece p, in walk order, are order[pieceStart[p] .. pieceStart[p + 1]).
    std::vector<uint8_t> flip(faces, 0);
    std::vector<uint8_t> placed(faces, 0);
    std::vector<uint32_t> stack;
    std::vector<uint32_t> order;
    order.reserve(faces);
    std::vector<size_t> pieceStart;
    for (size_t root = 0; root < faces; ++root) {
        if (placed[root])
            continue;
        pieceStart.push_back(order.size());
        placed[root] = 1;
        stack.push_back(uint32_t(root));
        while (!stack.empty()) {
            uint32_t f = stack.back();
            stack.pop_back();
            order.push_back(f);
            for (size_t k = 0; k < linkCount[f]; ++k) {
                const Link& l = links[3 * size_t(f) + k];
                if (placed[l.other])
                    continue; // already placed (a non-orientable piece keeps its first choice)
                placed[l.other] = 1;
                flip[l.other] = uint8_t(flip[f] ^ uint8_t(l.same));
                stack.push_back(l.other);
            }
        }
    }
    pieceStart.push_back(order.size());

    // 4. Turn each piece outward.
    for (size_t piece = 0; piece + 1 < pieceStart.size(); ++piece) {
        const uint32_t* first = order.data() + pieceStart[piece];
        const uint32_t* last = order.data() + pieceStart[piece + 1];
        bool closed = true;
        Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
        Vec3 c(0.0);
        for (const uint32_t* it = first; it != last; ++it) {
            closed = closed && !touchesOpenEdge[*it];
            for (int k = 0; k < 3; ++k) {
                Vec3 p = point(*it, k);
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
                c += p;
            }
        }
        c /= double(3 * size_t(last - first));
        double sixV = 0.0, flippedArea = 0.0, keptArea = 0.0;
        for (const uint32_t* it = first; it != last; ++it) {
            const uint32_t f = *it;
            Vec3 a = point(f, 0) - c;
            Vec3 b = point(f, 1) - c;
            Vec3 d = point(f, 2) - c;
            const double v = glm::dot(a, glm::cross(b, d));
            sixV += flip[f] ? -v : v;
            (flip[f] ? flippedArea : keptArea) += glm::length(glm::cross(b - a, d - a));
        }
        const double diag = glm::length(hi - lo);
        const bool hasVolume = std::abs(sixV) > 1e-9 * diag * diag * diag;
        const bool invert = (closed && hasVolume) ? sixV < 0.0 : flippedArea > keptArea;
        if (invert)
            for (const uint32_t* it = first; it != last; ++it)
                flip[*it] ^= 1;
    }

    // 5. Apply: swapping the 2nd and 3rd index reverses a triangle's winding. Only arrays that
    // change are detached from the input's.
    size_t flipped = 0;
    for (size_t f = 0; f < faces; ++f)
        flipped += flip[f];
    if (flipped > 0) {
        uint32_t* outIndices = mesh.indices.mutableData();
        Vec3* outFaceNormals = mesh.faceNormals.empty() ? nullptr : mesh.faceNormals.mutableData();
        const size_t faceNormalCount = mesh.faceNormals.size();
        for (size_t f = 0; f < faces; ++f) {
            if (!flip[f])
                continue;
            std::swap(outIndices[3 * f + 1], outIndices[3 * f + 2]);
            if (f < faceNormalCount)
                outFaceNormals[f] = -outFaceNormals[f];
        }
        if (!mesh.normals.empty() && !mesh.normalsGiven)
            computeVertexNormals(mesh, true);
    }
    mesh.markOrientedOutward();
    return flipped;
}

} // namespace rf
