#include "core/geometry/MeshSlice.h"

#include "core/Error.h"

#include <algorithm>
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
    Mesh out = meshSettingsOf(in);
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

ShareLayout
shareLayout(uint64_t faces, int parts, int part,
            const std::function<void(uint64_t, uint32_t*)>& corners,
            const std::function<std::vector<std::pair<uint64_t, uint64_t>>(uint64_t, uint64_t)>&
                candidates) {
    if (faces > std::numeric_limits<uint32_t>::max())
        throw InputError("share: a mesh of " + std::to_string(faces) +
                         " triangles has more than 2^32 faces");
    ShareLayout out;
    const auto [begin, end] = faceShare(size_t(faces), parts, part);
    out.begin = begin, out.end = end;
    std::vector<std::pair<uint64_t, uint64_t>> ranges;
    if (parts > 1)
        ranges = candidates(begin, end);
    for (size_t k = 0; k < ranges.size(); ++k) {
        const auto [b, e] = ranges[k];
        if (b > e || e > faces || (b < end && e > begin) || (k > 0 && b < ranges[k - 1].second))
            throw InputError("share: halo candidates [" + std::to_string(b) + ", " +
                             std::to_string(e) + ") for faces [" + std::to_string(begin) + ", " +
                             std::to_string(end) + ") of " + std::to_string(faces));
    }
    // The vertex ids seen, as a window [lo, hi] over the share's and the candidates' corners.
    uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0, v[3];
    auto widen = [&](uint64_t b, uint64_t e) {
        for (uint64_t f = b; f < e; ++f) {
            corners(f, v);
            lo = std::min({lo, v[0], v[1], v[2]});
            hi = std::max({hi, v[0], v[1], v[2]});
        }
    };
    widen(begin, end);
    for (const auto& [b, e] : ranges)
        widen(b, e);
    if (lo > hi) // no faces at all
        return out;
    // 1. The halo: candidates with a corner among the share's vertices.
    std::vector<uint32_t> mark(size_t(hi - lo) + 1, 0);
    for (uint64_t f = begin; f < end; ++f) {
        corners(f, v);
        mark[v[0] - lo] = mark[v[1] - lo] = mark[v[2] - lo] = 1;
    }
    std::vector<uint32_t> before, after;
    for (const auto& [b, e] : ranges)
        for (uint64_t f = b; f < e; ++f) {
            corners(f, v);
            if (mark[v[0] - lo] || mark[v[1] - lo] || mark[v[2] - lo])
                (f < begin ? before : after).push_back(uint32_t(f));
        }
    out.haloBefore = before.size(), out.haloAfter = after.size();
    out.faces = std::move(before);
    out.faces.reserve(out.faces.size() + size_t(end - begin) + after.size());
    for (uint64_t f = begin; f < end; ++f)
        out.faces.push_back(uint32_t(f));
    out.faces.insert(out.faces.end(), after.begin(), after.end());
    // 2. The vertices the faces use, ascending: mark[v − lo] = new index + 1 (0: unused).
    std::fill(mark.begin(), mark.end(), 0);
    for (uint32_t f : out.faces) {
        corners(f, v);
        mark[v[0] - lo] = mark[v[1] - lo] = mark[v[2] - lo] = 1;
    }
    for (size_t k = 0; k < mark.size(); ++k)
        if (mark[k]) {
            out.vertices.push_back(uint32_t(lo + k));
            mark[k] = uint32_t(out.vertices.size());
        }
    out.indices.reserve(3 * out.faces.size());
    for (uint32_t f : out.faces) {
        corners(f, v);
        for (uint32_t c : v)
            out.indices.push_back(mark[c - lo] - 1);
    }
    return out;
}

Mesh shareOfMesh(const Mesh& in, int parts, int part) {
    const size_t faces = in.triangleCount(), vertices = in.vertexCount();
    for (size_t f = 0; f < in.faceIds.size(); ++f)
        if (in.faceIds[f] != f)
            return in;
    if (parts == 1 || in.isShare())
        return in;
    if (const size_t i = firstIndexAtLeast(in.indices.data(), in.indices.size(), vertices);
        i < in.indices.size())
        throw InputError("share: triangle " + std::to_string(i / 3) + " uses vertex " +
                         std::to_string(in.indices[i]) + " of " + std::to_string(vertices));
    const uint32_t* idx = in.indices.data();
    const ShareLayout layout = shareLayout(
        faces, parts, part,
        [&](uint64_t f, uint32_t* v) {
            v[0] = idx[3 * f], v[1] = idx[3 * f + 1], v[2] = idx[3 * f + 2];
        },
        [&](uint64_t begin, uint64_t end) {
            return std::vector<std::pair<uint64_t, uint64_t>>{{0, begin}, {end, faces}};
        });
    Mesh out = meshSettingsOf(in);
    auto gather = [](auto& dst, const auto& src, const std::vector<uint32_t>& at, size_t count,
                     const char* what) {
        if (src.empty())
            return;
        if (src.size() != count)
            throw InputError(std::string("share: mesh has ") + std::to_string(src.size()) + " " +
                             what + " for " + std::to_string(count));
        auto& v = dst.mut();
        v.reserve(at.size());
        for (uint32_t k : at)
            v.push_back(src[k]);
    };
    gather(out.positions, in.positions, layout.vertices, vertices, "positions");
    gather(out.normals, in.normals, layout.vertices, vertices, "normals");
    gather(out.colors, in.colors, layout.vertices, vertices, "colours");
    gather(out.texcoords, in.texcoords, layout.vertices, vertices, "texture coordinates");
    gather(out.shadePositions, in.shadePositions, layout.vertices, vertices, "shade positions");
    gather(out.shadeNormals, in.shadeNormals, layout.vertices, vertices, "shade normals");
    gather(out.faceNormals, in.faceNormals, layout.faces, faces, "face normals");
    gather(out.faceColors, in.faceColors, layout.faces, faces, "face colours");
    gather(out.faceMaterials, in.faceMaterials, layout.faces, faces, "face materials");
    out.indices = layout.indices;
    out.faceIds = layout.faces;
    out.share = {faces, layout.begin, layout.end, layout.haloBefore, layout.haloAfter};
    if (in.orientedOutward()) // every face keeps its winding
        out.markOrientedOutward();
    return out;
}

Mesh dropHalo(const Mesh& in) {
    if (!in.isShare())
        return in;
    const Mesh::Share& s = in.share;
    const size_t faces = in.triangleCount();
    const uint64_t own = s.end - s.begin;
    auto where = [&] {
        return "a share of faces [" + std::to_string(s.begin) + ", " + std::to_string(s.end) +
               ") of " + std::to_string(s.wholeFaces) + " with " + std::to_string(s.haloBefore) +
               " + " + std::to_string(s.haloAfter) + " halo faces";
    };
    if (s.begin > s.end || s.haloBefore + own + s.haloAfter != faces ||
        in.faceIds.size() != faces ||
        (own > 0 && (in.faceIds[size_t(s.haloBefore)] != s.begin ||
                     in.faceIds[size_t(s.haloBefore + own - 1)] != s.end - 1)))
        throw RunError(where() + " arrives with " + std::to_string(faces) +
                       " triangles that are not those faces: a stage between the source and the "
                       "cut changed the faces");
    Mesh out = sliceFaces(in, size_t(s.haloBefore), size_t(s.haloBefore + own));
    out.share = {};
    return out;
}

} // namespace rf
