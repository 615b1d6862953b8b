// mesh@S → mesh@S: face normals by cross product, vertex normals by averaging, orientation.
#include "core/geometry/Normals.h"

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

void computeFaceNormals(Mesh& mesh) {
    const size_t faces = mesh.triangleCount();
    mesh.faceNormals.resize(faces);
    for (size_t f = 0; f < faces; ++f) {
        const uint32_t* t = &mesh.indices[3 * f];
        mesh.faceNormals[f] = faceNormal(xyz(mesh.positions[t[0]]), xyz(mesh.positions[t[1]]),
                                         xyz(mesh.positions[t[2]]));
    }
}

void computeVertexNormals(Mesh& mesh, bool areaWeighted) {
    std::vector<Vec3> sum(mesh.vertexCount(), Vec3(0.0));
    for (size_t f = 0; f < mesh.triangleCount(); ++f) {
        const uint32_t* t = &mesh.indices[3 * f];
        const Vec3 p1 = xyz(mesh.positions[t[0]]), p2 = xyz(mesh.positions[t[1]]),
                   p3 = xyz(mesh.positions[t[2]]);
        Vec3 contribution;
        if (areaWeighted) {
            // |(p2 − p1) × (p3 − p1)| = 2·area: the plain cross product weights by area.
            contribution = glm::cross(p2 - p1, p3 - p1);
            if (!isFinite(contribution)) // overflow: fall back to the direction only
                contribution = faceNormal(p1, p2, p3);
        } else {
            contribution = faceNormal(p1, p2, p3);
        }
        for (int k = 0; k < 3; ++k)
            sum[t[k]] += contribution;
    }
    mesh.normals.resize(mesh.vertexCount());
    for (size_t v = 0; v < sum.size(); ++v)
        mesh.normals[v] = normalizeOrZero(sum[v]);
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
    const size_t faces = mesh.triangleCount();
    if (faces == 0)
        return 0;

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
    std::vector<uint32_t> canonical(mesh.vertexCount());
    for (size_t v = 0; v < mesh.vertexCount(); ++v) {
        Vec3 p = xyz(mesh.positions[v]);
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
            uint32_t a = canonical[mesh.indices[3 * f + size_t(k)]];
            uint32_t b = canonical[mesh.indices[3 * f + size_t((k + 1) % 3)]];
            if (a == b)
                continue;
            uses.push_back({(uint64_t(std::min(a, b)) << 32) | std::max(a, b), uint32_t(f), a < b});
        }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
        return x.key != y.key ? x.key < y.key : x.face < y.face;
    });

    // Manifold edges (exactly two uses) link neighbours; `same` = both run the same way, so
    // one of the two must be flipped relative to the other.
    struct Link {
        uint32_t other;
        bool same;
    };
    std::vector<std::vector<Link>> links(faces);
    std::vector<uint8_t> touchesOpenEdge(faces, 0);
    for (size_t i = 0; i < uses.size();) {
        size_t j = i;
        while (j < uses.size() && uses[j].key == uses[i].key)
            ++j;
        if (j - i == 2) {
            const bool same = uses[i].forward == uses[i + 1].forward;
            links[uses[i].face].push_back({uses[i + 1].face, same});
            links[uses[i + 1].face].push_back({uses[i].face, same});
        } else {
            for (size_t k = i; k < j; ++k)
                touchesOpenEdge[uses[k].face] = 1;
        }
        i = j;
    }

    // 3. Walk each piece, making neighbours consistent with the first triangle of the piece.
    std::vector<uint8_t> flip(faces, 0);
    std::vector<int64_t> component(faces, -1);
    std::vector<uint32_t> stack;
    std::vector<std::vector<uint32_t>> pieces;
    for (size_t root = 0; root < faces; ++root) {
        if (component[root] >= 0)
            continue;
        const int64_t id = int64_t(pieces.size());
        pieces.emplace_back();
        component[root] = id;
        stack.push_back(uint32_t(root));
        while (!stack.empty()) {
            uint32_t f = stack.back();
            stack.pop_back();
            pieces.back().push_back(f);
            for (const Link& l : links[f]) {
                if (component[l.other] >= 0)
                    continue; // already placed (a non-orientable piece keeps its first choice)
                component[l.other] = id;
                flip[l.other] = uint8_t(flip[f] ^ uint8_t(l.same));
                stack.push_back(l.other);
            }
        }
    }

    // 4. Turn each piece outward.
    for (const auto& piece : pieces) {
        bool closed = true;
        Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
        Vec3 c(0.0);
        for (uint32_t f : piece) {
            closed = closed && !touchesOpenEdge[f];
            for (int k = 0; k < 3; ++k) {
                Vec3 p = xyz(mesh.positions[mesh.indices[3 * f + size_t(k)]]);
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
                c += p;
            }
        }
        c /= double(3 * piece.size());
        double sixV = 0.0, flippedArea = 0.0, keptArea = 0.0;
        for (uint32_t f : piece) {
            Vec3 a = xyz(mesh.positions[mesh.indices[3 * f]]) - c;
            Vec3 b = xyz(mesh.positions[mesh.indices[3 * f + 1]]) - c;
            Vec3 d = xyz(mesh.positions[mesh.indices[3 * f + 2]]) - c;
            const double v = glm::dot(a, glm::cross(b, d));
            sixV += flip[f] ? -v : v;
            (flip[f] ? flippedArea : keptArea) += glm::length(glm::cross(b - a, d - a));
        }
        const double diag = glm::length(hi - lo);
        const bool hasVolume = std::abs(sixV) > 1e-9 * diag * diag * diag;
        const bool invert = (closed && hasVolume) ? sixV < 0.0 : flippedArea > keptArea;
        if (invert)
            for (uint32_t f : piece)
                flip[f] ^= 1;
    }

    // 5. Apply: swapping the 2nd and 3rd index reverses a triangle's winding.
    size_t flipped = 0;
    for (size_t f = 0; f < faces; ++f) {
        if (!flip[f])
            continue;
        std::swap(mesh.indices[3 * f + 1], mesh.indices[3 * f + 2]);
        if (f < mesh.faceNormals.size())
            mesh.faceNormals[f] = -mesh.faceNormals[f];
        ++flipped;
    }
    if (flipped > 0 && !mesh.normals.empty())
        computeVertexNormals(mesh, true);
    return flipped;
}

} // namespace rf
