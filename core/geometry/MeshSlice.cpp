#include "core/geometry/MeshSlice.h"

#include "core/Error.h"

#include <limits>
#include <string>

namespace rf {

std::pair<size_t, size_t> faceShare(size_t faces, int parts, int part) {
    if (parts < 1 || part < 0 || part >= parts)
        throw InputError("share " + std::to_string(part) + " of " + std::to_string(parts));
    // ⌊faces·k/parts⌋ = q·k + ⌊r·k/parts⌋ with faces = q·parts + r: no product overflows.
    const size_t q = faces / size_t(parts), r = faces % size_t(parts);
    auto at = [&](int k) { return q * size_t(k) + r * size_t(k) / size_t(parts); };
    return {at(part), at(part + 1)};
}

Mesh sliceFaces(const Mesh& in, size_t begin, size_t end) {
    const size_t faces = in.triangleCount();
    if (begin > end || end > faces)
        throw InputError("slice: faces [" + std::to_string(begin) + ", " + std::to_string(end) +
                         ") of a mesh of " + std::to_string(faces) + " triangles");
    auto checkPerFace = [&](const char* name, size_t size) {
        if (size != 0 && size != faces)
            throw InputError(std::string("slice: mesh has ") + std::to_string(size) + " " + name +
                             " for " + std::to_string(faces) + " triangles");
    };
    checkPerFace("face ids", in.faceIds.size());
    checkPerFace("face normals", in.faceNormals.size());
    checkPerFace("face colours", in.faceColors.size());
    checkPerFace("face materials", in.faceMaterials.size());
    const std::vector<uint32_t> globalIds = [&] {
        std::vector<uint32_t> ids;
        if (in.faceIds.empty()) {
            ids.resize(faces);
            for (size_t f = 0; f < faces; ++f)
                ids[f] = uint32_t(f);
        }
        return ids;
    }();
    if (begin == 0 && end == faces) {
        Mesh out = in;
        if (out.faceIds.empty() && faces > 0)
            out.faceIds = globalIds;
        return out;
    }
    Mesh out;
    out.space = in.space;
    out.materials = in.materials;
    out.shading = in.shading;
    out.pixelLighting = in.pixelLighting;
    out.normalsGiven = in.normalsGiven;
    out.depthRange = in.depthRange;
    // The vertices the range uses, in their order: remap[v] = new index + 1 (0: unused).
    const size_t vertices = in.vertexCount();
    std::vector<uint32_t> remap(vertices, 0);
    for (size_t i = 3 * begin; i < 3 * end; ++i) {
        const uint32_t v = in.indices[i];
        if (v >= vertices)
            throw InputError("slice: index " + std::to_string(v) + " of a mesh of " +
                             std::to_string(vertices) + " vertices");
        remap[v] = 1;
    }
    std::vector<uint32_t> kept;
    for (size_t v = 0; v < vertices; ++v)
        if (remap[v]) {
            kept.push_back(uint32_t(v));
            remap[v] = uint32_t(kept.size());
        }
    auto perVertex = [&](auto& dst, const auto& src) {
        if (src.empty())
            return;
        if (src.size() != vertices)
            throw InputError("slice: a per-vertex array has " + std::to_string(src.size()) +
                             " entries for " + std::to_string(vertices) + " vertices");
        auto& v = dst.mut();
        v.reserve(kept.size());
        for (uint32_t k : kept)
            v.push_back(src[k]);
    };
    perVertex(out.positions, in.positions);
    perVertex(out.normals, in.normals);
    perVertex(out.colors, in.colors);
    perVertex(out.texcoords, in.texcoords);
    perVertex(out.shadePositions, in.shadePositions);
    perVertex(out.shadeNormals, in.shadeNormals);
    auto perFace = [&](auto& dst, const auto& src) {
        if (!src.empty())
            dst.assign(src.begin() + ptrdiff_t(begin), src.begin() + ptrdiff_t(end));
    };
    {
        auto& indices = out.indices.mut();
        indices.reserve(3 * (end - begin));
        for (size_t i = 3 * begin; i < 3 * end; ++i)
            indices.push_back(remap[in.indices[i]] - 1);
    }
    if (in.faceIds.empty())
        out.faceIds.assign(globalIds.begin() + ptrdiff_t(begin), globalIds.begin() + ptrdiff_t(end));
    else
        perFace(out.faceIds, in.faceIds);
    perFace(out.faceNormals, in.faceNormals);
    perFace(out.faceColors, in.faceColors);
    perFace(out.faceMaterials, in.faceMaterials);
    // Each kept triangle keeps its winding: still wound outward if the whole mesh was.
    if (in.orientedOutward())
        out.markOrientedOutward();
    return out;
}

} // namespace rf
