// mesh@S → mesh@S: face normals by cross product, vertex normals by averaging, orientation.
#include "core/geometry/Normals.h"

#include "core/Parallel.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <unordered_map>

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

Vec3 normalizeOrZero(const Vec3& v) {
    const double len = glm::length(v);
    if (!(len > 0.0) || !std::isfinite(len))
        return Vec3(0.0);
    return v / len;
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
    const Mesh& in = mesh;
    const size_t faces = in.triangleCount(), vertices = in.vertexCount();
    const Vec4* p = in.positions.data();
    const uint32_t* idx = in.indices.data();
    std::vector<Vec3> normals(vertices, Vec3(0.0)); // the sums, normalized in place at the end
    Vec3* sum = normals.data();
    // Part k owns vertices [k·V/parts, (k+1)·V/parts) and walks every triangle in order, adding
    // each contribution only to the vertices it owns: every vertex gets its additions in
    // triangle order, the order (and rounding) of one serial pass, for any number of parts.
    const size_t parts = std::max<size_t>(
        1, std::min<size_t>(vertices / 4096 + 1, size_t(parallelWorkers(threads))));
    parallelFor(
        parts, threads,
        [&](size_t firstPart, size_t endPart) {
            for (size_t part = firstPart; part < endPart; ++part) {
                const uint64_t lo = uint64_t(vertices) * part / parts;
                const uint64_t hi = uint64_t(vertices) * (part + 1) / parts;
                auto owned = [&](uint32_t v) { return v >= lo && v < hi; };
                for (size_t f = 0; f < faces; ++f) {
                    const uint32_t* t = idx + 3 * f;
                    if (!owned(t[0]) && !owned(t[1]) && !owned(t[2]))
                        continue;
                    const Vec3 p1 = xyz(p[t[0]]), p2 = xyz(p[t[1]]), p3 = xyz(p[t[2]]);
                    Vec3 contribution;
                    if (areaWeighted) {
                        // |(p2 − p1) × (p3 − p1)| = 2·area: the plain cross product weights by
                        // area.
                        contribution = glm::cross(p2 - p1, p3 - p1);
                        if (!isFinite(contribution)) // overflow: fall back to the direction only
                            contribution = faceNormal(p1, p2, p3);
                    } else {
                        contribution = faceNormal(p1, p2, p3);
                    }
                    for (int k = 0; k < 3; ++k)
                        if (owned(t[k]))
                            sum[t[k]] += contribution;
                }
                for (uint64_t v = lo; v < hi; ++v)
                    sum[v] = normalizeOrZero(sum[v]);
            }
        },
        1);
    mesh.normals = std::move(normals);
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
        if (!mesh.normals.empty())
            computeVertexNormals(mesh, true);
    }
    mesh.markOrientedOutward();
    return flipped;
}

} // namespace rf
