// mesh@object → mesh@object: every triangle scaled about its centroid, vertices unshared.
#include "bench/ShrinkTriangles.h"

#include "core/Error.h"

#include <string>

namespace rf::bench {

namespace {

/// Copies a per-vertex array to one entry per triangle corner (empty stays empty).
template <class T>
std::vector<T> perCorner(const std::vector<T>& perVertex, const std::vector<uint32_t>& indices) {
    std::vector<T> out;
    if (perVertex.empty())
        return out;
    out.reserve(indices.size());
    for (uint32_t i : indices)
        out.push_back(perVertex[i]);
    return out;
}

} // namespace

Mesh shrinkTriangles(const Mesh& mesh, double factor) {
    if (!(factor > 0.0 && factor <= 1.0))
        throw InputError("shrink: factor must be in (0, 1], got " + std::to_string(factor));
    if (mesh.space != Space::Object)
        throw InputError("shrink: the mesh must be in object space");
    for (uint32_t i : mesh.indices)
        if (i >= mesh.vertexCount())
            throw InputError("shrink: index " + std::to_string(i) + " is past the last vertex");
    Mesh out = mesh;
    out.positions.clear();
    out.positions.reserve(mesh.indices.size());
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        const Vec4& a = mesh.positions[mesh.indices[3 * t]];
        const Vec4& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Vec4& c = mesh.positions[mesh.indices[3 * t + 2]];
        // g + f·(p − g): the centroid stays, every edge is multiplied by f.
        const Vec4 g = (a + b + c) / 3.0;
        for (const Vec4* p : {&a, &b, &c})
            out.positions.push_back(g + factor * (*p - g));
    }
    out.normals = perCorner(mesh.normals.vec(), mesh.indices.vec());
    out.colors = perCorner(mesh.colors.vec(), mesh.indices.vec());
    out.texcoords = perCorner(mesh.texcoords.vec(), mesh.indices.vec());
    out.shadePositions = perCorner(mesh.shadePositions.vec(), mesh.indices.vec());
    out.shadeNormals = perCorner(mesh.shadeNormals.vec(), mesh.indices.vec());
    for (size_t v = 0; v < out.indices.size(); ++v)
        out.indices[v] = uint32_t(v);
    return out;
}

} // namespace rf::bench
