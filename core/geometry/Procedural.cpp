// → mesh@object: procedural shapes, counter-clockwise seen from outside.
#include "core/geometry/Procedural.h"

#include "core/geometry/MeshSlice.h"

#include "core/Error.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace rf {

namespace {

void requirePositive(const char* shape, const char* param, double value) {
    if (!std::isfinite(value) || !(value > 0.0))
        throw InputError(std::string(shape) + ": " + param + " must be a finite number > 0, got " +
                         std::to_string(value));
}

void requireRange(const char* shape, const char* param, long long value, long long lo,
                  long long hi) {
    if (value < lo || value > hi)
        throw InputError(std::string(shape) + ": " + param + " must be in [" + std::to_string(lo) +
                         ", " + std::to_string(hi) + "], got " + std::to_string(value));
}

void numberFaces(Mesh& mesh) {
    std::vector<uint32_t> ids(mesh.triangleCount());
    for (size_t f = 0; f < ids.size(); ++f)
        ids[f] = uint32_t(f);
    mesh.faceIds = std::move(ids);
}

void addTriangle(Mesh& mesh, uint32_t a, uint32_t b, uint32_t c) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

} // namespace

void addSphereTexcoords(Mesh& mesh) {
    const size_t n = mesh.vertexCount();
    if (mesh.normals.size() != n)
        throw InputError("sphere texture coordinates: the mesh needs a normal per vertex");
    std::vector<Vec4> positions(mesh.positions.begin(), mesh.positions.end());
    std::vector<Vec3> normals(mesh.normals.begin(), mesh.normals.end());
    std::vector<uint32_t> indices(mesh.indices.begin(), mesh.indices.end());
    enum Kind : uint8_t { Regular, Seam, Pole };
    std::vector<Vec2> uv(n);
    std::vector<uint8_t> kind(n, Regular);
    const double twoPi = 2.0 * std::numbers::pi;
    for (size_t i = 0; i < n; ++i) {
        const Vec3 d = normals[i];
        uv[i] = Vec2(0.5 + std::atan2(d.x, d.z) / twoPi,
                     0.5 + std::asin(std::clamp(d.y, -1.0, 1.0)) / std::numbers::pi);
        if (d.x == 0.0 && d.z == 0.0)
            kind[i] = Pole;
        else if (d.x == 0.0 && d.z < 0.0)
            kind[i] = Seam;
    }
    // (vertex, u) → the vertex with that u: the original when its u is that, else a copy.
    std::map<std::pair<uint32_t, double>, uint32_t> copies;
    const auto withU = [&](uint32_t v, double u) {
        if (u == uv[v].x)
            return v;
        const auto [it, added] = copies.try_emplace({v, u}, uint32_t(positions.size()));
        if (added) {
            const Vec4 p = positions[v];
            const Vec3 normal = normals[v];
            const double height = uv[v].y;
            positions.push_back(p);
            normals.push_back(normal);
            uv.emplace_back(u, height);
        }
        return it->second;
    };
    for (size_t t = 0; t < indices.size(); t += 3) {
        // The vertices off the poles as longitudes in [0, 1) (the seam at 0), continued from
        // the one that makes the shortest arc through all of them: u runs continuously over
        // the triangle, past 1 where it crosses the seam.
        double u[3] = {0, 0, 0};
        bool pole[3];
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = indices[t + size_t(k)];
            pole[k] = kind[v] == Pole;
            u[k] = kind[v] == Seam ? 0.0 : uv[v].x;
        }
        const auto ahead = [](double from, double to) { // (to − from) mod 1, in [0, 1)
            const double d = to - from;
            return d < 0 ? d + 1.0 : d;
        };
        double start = 0, best = 2;
        for (int s = 0; s < 3; ++s) {
            if (pole[s])
                continue;
            double span = 0;
            for (int k = 0; k < 3; ++k)
                if (!pole[k])
                    span = std::max(span, ahead(u[s], u[k]));
            if (span < best) {
                best = span;
                start = u[s];
            }
        }
        double sum = 0;
        int off = 0;
        for (int k = 0; k < 3; ++k)
            if (!pole[k]) {
                u[k] = u[k] >= start ? u[k] : u[k] + 1.0; // start + ahead(start, u), exact
                sum += u[k];
                ++off;
            }
        // A pole has no longitude: the triangle's own.
        for (int k = 0; k < 3; ++k)
            if (pole[k])
                u[k] = off ? sum / off : 0.5;
        for (int k = 0; k < 3; ++k)
            indices[t + size_t(k)] = withU(indices[t + size_t(k)], u[k]);
    }
    mesh.positions = std::move(positions);
    mesh.normals = std::move(normals);
    mesh.indices = std::move(indices);
    mesh.texcoords = std::move(uv);
}

Mesh makeCube(double size, bool texcoords) {
    requirePositive("cube", "size", size);
    const double h = 0.5 * size;
    Mesh mesh;
    // Corner k has x = ±h by bit 0, y by bit 1, z by bit 2.
    for (int k = 0; k < 8; ++k)
        mesh.positions.emplace_back(k & 1 ? h : -h, k & 2 ? h : -h, k & 4 ? h : -h, 1.0);
    // Each face as a quad (a, b, c, d), counter-clockwise seen from outside.
    const uint32_t quads[6][4] = {
        {0, 2, 3, 1}, // z = −h
        {4, 5, 7, 6}, // z = +h
        {0, 1, 5, 4}, // y = −h
        {2, 6, 7, 3}, // y = +h
        {0, 4, 6, 2}, // x = −h
        {1, 3, 7, 5}, // x = +h
    };
    if (!texcoords) {
        for (const auto& q : quads) {
            addTriangle(mesh, q[0], q[1], q[2]);
            addTriangle(mesh, q[0], q[2], q[3]);
        }
    } else {
        // Four corners of its own per face, (0, 0), (1, 0), (1, 1), (0, 1) in quad order.
        std::vector<Vec4> corners(mesh.positions.begin(), mesh.positions.end());
        std::vector<Vec4> positions;
        std::vector<Vec2> uv;
        const Vec2 square[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (const auto& q : quads) {
            const auto base = uint32_t(positions.size());
            for (int k = 0; k < 4; ++k) {
                positions.push_back(corners[q[k]]);
                uv.push_back(square[k]);
            }
            addTriangle(mesh, base, base + 1, base + 2);
            addTriangle(mesh, base, base + 2, base + 3);
        }
        mesh.positions = std::move(positions);
        mesh.texcoords = std::move(uv);
    }
    numberFaces(mesh);
    mesh.markOrientedOutward();
    return mesh;
}

Mesh makeIcosphere(int level, double radius, bool texcoords) {
    requireRange("icosphere", "level", level, 0, kMaxIcosphereLevel);
    requirePositive("icosphere", "radius", radius);
    // Icosahedron: the cyclic permutations of (0, ±1, ±φ).
    const double phi = std::numbers::phi;
    std::vector<Vec3> dirs = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                              {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                              {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
    for (auto& d : dirs)
        d = glm::normalize(d);
    std::vector<uint32_t> tris = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                  1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                  3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                  4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
    for (int l = 0; l < level; ++l) {
        // Midpoint of each edge, shared by its two triangles, numbered in order of first use.
        // Edges are listed at their smaller end: vertex v's are (other end, midpoint) pairs in
        // slots[start[v] .. start[v] + used[v]), room made for every use of an edge.
        const size_t vertexCount = dirs.size();
        std::vector<uint32_t> start(vertexCount + 1, 0);
        for (size_t t = 0; t < tris.size(); t += 3)
            for (size_t k = 0; k < 3; ++k)
                ++start[std::min(tris[t + k], tris[t + (k + 1) % 3]) + 1];
        for (size_t v = 0; v < vertexCount; ++v)
            start[v + 1] += start[v];
        std::vector<std::pair<uint32_t, uint32_t>> slots(start[vertexCount]);
        std::vector<uint32_t> used(vertexCount, 0);
        dirs.reserve(vertexCount + tris.size() / 2);
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const uint32_t lo = std::min(a, b), hi = std::max(a, b);
            std::pair<uint32_t, uint32_t>* edges = slots.data() + start[lo];
            for (uint32_t k = 0; k < used[lo]; ++k)
                if (edges[k].first == hi)
                    return edges[k].second;
            const auto id = uint32_t(dirs.size());
            edges[used[lo]++] = {hi, id};
            dirs.push_back(glm::normalize(dirs[a] + dirs[b]));
            return id;
        };
        std::vector<uint32_t> next;
        next.reserve(tris.size() * 4);
        for (size_t t = 0; t < tris.size(); t += 3) {
            uint32_t a = tris[t], b = tris[t + 1], c = tris[t + 2];
            uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        tris.swap(next);
    }
    Mesh mesh;
    std::vector<Vec4> positions;
    positions.reserve(dirs.size());
    for (const auto& d : dirs)
        positions.emplace_back(radius * d, 1.0);
    mesh.positions = std::move(positions);
    mesh.normals = std::move(dirs);
    mesh.indices = std::move(tris);
    if (texcoords)
        addSphereTexcoords(mesh);
    numberFaces(mesh);
    mesh.markOrientedOutward();
    return mesh;
}

Mesh makeGrid(int n, double size, bool texcoords, int parts, int part) {
    requireRange("grid", "n", n, 1, kMaxGridCells);
    requirePositive("grid", "size", size);
    Mesh mesh;
    const uint32_t row = uint32_t(n) + 1;
    // Vertex (i, j) is number j·row + i; quad (i, j) is faces 2(j·n + i) and 2(j·n + i) + 1.
    auto position = [&](uint32_t i, uint32_t j) {
        return Vec4(size * (double(i) / n - 0.5), size * (double(j) / n - 0.5), 0.0, 1.0);
    };
    auto texcoord = [&](uint32_t i, uint32_t j) { return Vec2(double(i) / n, double(j) / n); };
    if (parts > 1) {
        auto corners = [&](uint64_t f, uint32_t* v) {
            const uint32_t q = uint32_t(f / 2), a = q / uint32_t(n) * row + q % uint32_t(n);
            v[0] = a; // (i, j); then (i+1, j), (i+1, j+1) or (i+1, j+1), (i, j+1)
            v[1] = f % 2 ? a + row + 1 : a + 1;
            v[2] = f % 2 ? a + row : a + row + 1;
        };
        // A face shares a vertex only with the faces of its quad's 3 × 3 neighbourhood, at most
        // 2(n + 1) + 1 ids away.
        const uint64_t faces = 2 * uint64_t(n) * uint64_t(n), reach = 2 * uint64_t(n) + 3;
        auto candidates = [&](uint64_t begin, uint64_t end) {
            return std::vector<std::pair<uint64_t, uint64_t>>{
                {begin - std::min(begin, reach), begin}, {end, std::min(faces, end + reach)}};
        };
        const ShareLayout layout = shareLayout(faces, parts, part, corners, candidates);
        auto& positions = mesh.positions.mut();
        positions.reserve(layout.vertices.size());
        for (uint32_t v : layout.vertices)
            positions.push_back(position(v % row, v / row));
        if (texcoords) {
            auto& uv = mesh.texcoords.mut();
            uv.reserve(layout.vertices.size());
            for (uint32_t v : layout.vertices)
                uv.push_back(texcoord(v % row, v / row));
        }
        mesh.normals.assign(positions.size(), Vec3(0, 0, 1));
        mesh.indices = layout.indices;
        mesh.faceIds = layout.faces;
        mesh.share = {faces, layout.begin, layout.end, layout.haloBefore, layout.haloAfter};
        mesh.markOrientedOutward();
        return mesh;
    }
    mesh.positions.mut().reserve(size_t(row) * row); // no regrowth and copying
    mesh.indices.mut().reserve(6 * size_t(n) * size_t(n));
    for (uint32_t j = 0; j <= uint32_t(n); ++j)
        for (uint32_t i = 0; i <= uint32_t(n); ++i)
            mesh.positions.push_back(position(i, j));
    mesh.normals.assign(mesh.positions.size(), Vec3(0, 0, 1));
    if (texcoords) {
        std::vector<Vec2> uv;
        uv.reserve(mesh.positions.size());
        for (uint32_t j = 0; j <= uint32_t(n); ++j)
            for (uint32_t i = 0; i <= uint32_t(n); ++i)
                uv.push_back(texcoord(i, j));
        mesh.texcoords = std::move(uv);
    }
    for (uint32_t j = 0; j < uint32_t(n); ++j)
        for (uint32_t i = 0; i < uint32_t(n); ++i) {
            uint32_t a = j * row + i; // (i, j); b = (i+1, j), c = (i+1, j+1), d = (i, j+1)
            uint32_t b = a + 1, c = a + row + 1, d = a + row;
            addTriangle(mesh, a, b, c);
            addTriangle(mesh, a, c, d);
        }
    numberFaces(mesh);
    mesh.markOrientedOutward(); // one consistent open sheet: orientOutward keeps it
    return mesh;
}

Mesh makeTorus(double R, double r, int segmentsU, int segmentsV, bool texcoords) {
    requirePositive("torus", "R", R);
    requirePositive("torus", "r", r);
    if (!(r < R))
        throw InputError("torus: tube radius r (" + std::to_string(r) +
                         ") must be smaller than R (" + std::to_string(R) +
                         "), otherwise the surface intersects itself");
    requireRange("torus", "segmentsU", segmentsU, 3, kMaxTorusSegments);
    requireRange("torus", "segmentsV", segmentsV, 3, kMaxTorusSegments);
    Mesh mesh;
    const double twoPi = 2.0 * std::numbers::pi;
    // p(θ, φ) = ((R + r cos φ) cos θ, (R + r cos φ) sin θ, r sin φ),
    // n(θ, φ) = (cos φ cos θ, cos φ sin θ, sin φ).
    // With texture coordinates, the seams θ = 2π and φ = 2π get vertices of their own (u, v =
    // 1), at the positions of θ = 0 and φ = 0 computed from the same angles, so they are the
    // same doubles.
    const int rowsU = texcoords ? segmentsU + 1 : segmentsU;
    const int rowsV = texcoords ? segmentsV + 1 : segmentsV;
    for (int i = 0; i < rowsU; ++i) {
        const double theta = twoPi * (i % segmentsU) / segmentsU;
        for (int j = 0; j < rowsV; ++j) {
            const double phi = twoPi * (j % segmentsV) / segmentsV;
            if (texcoords)
                mesh.texcoords.emplace_back(double(i) / segmentsU, double(j) / segmentsV);
            Vec3 normal(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta),
                        std::sin(phi));
            Vec3 centre(R * std::cos(theta), R * std::sin(theta), 0.0);
            mesh.positions.emplace_back(centre + r * normal, 1.0);
            mesh.normals.push_back(normal);
        }
    }
    auto at = [&](int i, int j) {
        return texcoords ? uint32_t(i * rowsV + j)
                         : uint32_t((i % segmentsU) * segmentsV + (j % segmentsV));
    };
    // ∂p/∂θ × ∂p/∂φ points along +n, so (θ, φ) → (θ+1, φ) → (θ+1, φ+1) is counter-clockwise.
    for (int i = 0; i < segmentsU; ++i)
        for (int j = 0; j < segmentsV; ++j) {
            addTriangle(mesh, at(i, j), at(i + 1, j), at(i + 1, j + 1));
            addTriangle(mesh, at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    numberFaces(mesh);
    mesh.markOrientedOutward();
    return mesh;
}

Mesh makeTriangleSoup(uint64_t count, uint64_t seed, double extent, int parts, int part) {
    if (count < 1 || count > kMaxSoupTriangles)
        throw InputError("triangle soup: count must be in [1, " +
                         std::to_string(kMaxSoupTriangles) + "], got " + std::to_string(count));
    requirePositive("triangle soup", "extent", extent);
    const auto [begin, end] = faceShare(size_t(count), parts, part);
    // Triangle t takes draws 9t … 9t + 8, and splitmix64's state advances by a constant per
    // draw: a share starts its generator where the whole soup's is at its first triangle.
    SplitMix64 rng(seed + 9 * uint64_t(begin) * kSplitMix64Step);
    Mesh mesh;
    mesh.positions.reserve(3 * (end - begin));
    mesh.indices.reserve(3 * (end - begin));
    for (uint64_t v = 0; v < 3 * (end - begin); ++v) {
        // x = extent·(2u − 1), u uniform in [0, 1); drawn in the order x, y, z.
        double x = extent * (2.0 * rng.uniform() - 1.0);
        double y = extent * (2.0 * rng.uniform() - 1.0);
        double z = extent * (2.0 * rng.uniform() - 1.0);
        mesh.positions.emplace_back(x, y, z, 1.0);
        mesh.indices.push_back(uint32_t(v));
    }
    numberFaces(mesh);
    if (parts > 1) { // no two triangles share a vertex: no halo
        for (auto& id : mesh.faceIds.mut())
            id += uint32_t(begin);
        mesh.share = {count, begin, end, 0, 0};
    }
    return mesh;
}

} // namespace rf
