// mesh@object → mesh@world (and any affine space change): model matrices, normal matrix,
// instancing and merging.
#include "core/geometry/Transform.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/geometry/Normals.h"
#include "core/geometry/UnitVectors.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace rf {

namespace {

/// (sin, cos) of `deg` degrees, exact at multiples of 90°.
std::pair<double, double> sinCosDeg(double deg) {
    double r = std::fmod(deg, 360.0); // exact
    if (r < 0.0)
        r += 360.0;
    if (r == 0.0)
        return {0.0, 1.0};
    if (r == 90.0)
        return {1.0, 0.0};
    if (r == 180.0)
        return {0.0, -1.0};
    if (r == 270.0)
        return {-1.0, 0.0};
    const double rad = r * (std::numbers::pi / 180.0);
    return {std::sin(rad), std::cos(rad)};
}

void requireFinite(const char* what, const Vec3& v) {
    if (!isFinite(v))
        throw InputError(std::string("model transform: ") + what + " has a non-finite component");
}

bool finiteMatrix(const Mat4& m) {
    for (int c = 0; c < 4; ++c)
        if (!isFinite(m[c]))
            return false;
    return true;
}

} // namespace

Mat4 translationMatrix(const Vec3& t) {
    Mat4 m(1.0);
    m[3] = Vec4(t, 1.0);
    return m;
}

Mat4 scaleMatrix(const Vec3& s) {
    Mat4 m(1.0);
    m[0][0] = s.x;
    m[1][1] = s.y;
    m[2][2] = s.z;
    return m;
}

// GLM is column-major: m[column][row].
Mat4 rotationXMatrix(double deg) {
    auto [s, c] = sinCosDeg(deg);
    Mat4 m(1.0); // y' = c·y − s·z, z' = s·y + c·z
    m[1][1] = c;
    m[1][2] = s;
    m[2][1] = -s;
    m[2][2] = c;
    return m;
}

Mat4 rotationYMatrix(double deg) {
    auto [s, c] = sinCosDeg(deg);
    Mat4 m(1.0); // z' = c·z − s·x, x' = s·z + c·x
    m[0][0] = c;
    m[0][2] = -s;
    m[2][0] = s;
    m[2][2] = c;
    return m;
}

Mat4 rotationZMatrix(double deg) {
    auto [s, c] = sinCosDeg(deg);
    Mat4 m(1.0); // x' = c·x − s·y, y' = s·x + c·y
    m[0][0] = c;
    m[0][1] = s;
    m[1][0] = -s;
    m[1][1] = c;
    return m;
}

Mat4 modelMatrix(const Vec3& translate, const Vec3& rotateDeg, const Vec3& scale) {
    requireFinite("translate", translate);
    requireFinite("rotate_deg", rotateDeg);
    requireFinite("scale", scale);
    return translationMatrix(translate) * rotationZMatrix(rotateDeg.z) *
           rotationYMatrix(rotateDeg.y) * rotationXMatrix(rotateDeg.x) * scaleMatrix(scale);
}

Mat3 normalMatrix(const Mat4& m) {
    const Vec3 a(m[0]), b(m[1]), c(m[2]); // columns of M₃ₓ₃
    // Cofactor matrix: columns b × c, c × a, a × b; M⁻ᵀ = cof / det.
    Mat3 cof(glm::cross(b, c), glm::cross(c, a), glm::cross(a, b));
    const double det = glm::dot(a, glm::cross(b, c));
    if (det == 0.0 || !std::isfinite(det))
        return cof;
    return cof * (1.0 / det);
}

SharedArray<Vec4> transformPoints(std::span<const Vec4> in, const Mat4& outFromIn,
                                  Precision precision, int threads) {
    SharedArray<Vec4> out = SharedArray<Vec4>::recycled(in.size()); // every element written
    const Vec4* src = in.data();
    Vec4* dst = in.empty() ? nullptr : out.mutableData();
    if (precision == Precision::Float64) {
        parallelFor(in.size(), threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i)
                dst[i] = outFromIn * src[i];
        });
    } else {
        // transformPoint's float32 path with the matrix rounded to float once.
        const Mat4f m(outFromIn);
        parallelFor(in.size(), threads, [&](size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i)
                dst[i] = Vec4(m * Vec4f(src[i]));
        });
    }
    return out;
}

SharedArray<Vec3> transformNormals(std::span<const Vec3> in, const Mat3& normalFromIn,
                                   Precision precision, int threads) {
    SharedArray<Vec3> out = SharedArray<Vec3>::recycled(in.size()); // every element written
    const Vec3* src = in.data();
    Vec3* dst = in.empty() ? nullptr : out.mutableData();
    if (precision == Precision::Float64) {
        parallelFor(in.size(), threads, [&](size_t begin, size_t end) {
            normalizeAll(&normalFromIn, src + begin, dst + begin, end - begin);
        });
    } else {
        const glm::mat3 nm(normalFromIn); // rounded to float once
        parallelFor(in.size(), threads, [&](size_t begin, size_t end) {
            normalizeAllFloat(nm, src + begin, dst + begin, end - begin);
        });
    }
    return out;
}

Mesh transformMesh(const Mesh& in, const Mat4& outFromIn, Space outSpace, Precision precision,
                   int threads) {
    if (!finiteMatrix(outFromIn))
        throw InputError("transform: the matrix has a non-finite entry");
    Mesh out = in; // shares every array; the ones that change are replaced below
    out.space = outSpace;
    out.positions = transformPoints(in.positions, outFromIn, precision, threads);
    if (!in.normals.empty() || !in.faceNormals.empty()) {
        const Mat3 nm = normalMatrix(outFromIn);
        if (!in.normals.empty())
            out.normals = transformNormals(in.normals, nm, precision, threads);
        if (!in.faceNormals.empty())
            out.faceNormals = transformNormals(in.faceNormals, nm, precision, threads);
    }
    const Vec3 a(outFromIn[0]), b(outFromIn[1]), c(outFromIn[2]);
    const double det = glm::dot(a, glm::cross(b, c));
    if (det < 0.0) { // a mirror reverses the winding: undo it
        std::vector<uint32_t> indices(in.indices.begin(), in.indices.end());
        for (size_t f = 0; f < in.triangleCount(); ++f)
            std::swap(indices[3 * f + 1], indices[3 * f + 2]);
        out.indices = std::move(indices);
    }
    // An invertible affine map keeps the winding outward (a mirror's was undone above).
    const bool affine = outFromIn[0][3] == 0.0 && outFromIn[1][3] == 0.0 &&
                        outFromIn[2][3] == 0.0 && outFromIn[3][3] == 1.0;
    if (in.orientedOutward() && affine && det != 0.0)
        out.markOrientedOutward();
    else
        out.outwardMark = {};
    return out;
}

Mesh instanceMesh(const Mesh& in, std::span<const Mat4> outFromIn, Space outSpace,
                  Precision precision, int threads) {
    const uint64_t faces = in.triangleCount();
    uint64_t base = faces;
    if (!in.faceIds.empty())
        base = uint64_t(*std::max_element(in.faceIds.begin(), in.faceIds.end())) + 1;
    const uint64_t count = outFromIn.size();
    if (count * base > (uint64_t(1) << 32) || count * in.vertexCount() > (uint64_t(1) << 32))
        throw InputError("instancing: " + std::to_string(count) + " instances of a mesh with " +
                         std::to_string(in.vertexCount()) + " vertices and " +
                         std::to_string(faces) +
                         " triangles exceed the 32-bit vertex or face id range");
    if (count == 1) {
        // One instance: its face ids are the input's (0·B + id), its indices need no offset.
        Mesh out = transformMesh(in, outFromIn[0], outSpace, precision, threads);
        if (out.faceIds.empty() && faces > 0) {
            std::vector<uint32_t> ids(faces);
            for (uint64_t f = 0; f < faces; ++f)
                ids[f] = uint32_t(f);
            out.faceIds = std::move(ids);
        }
        return out;
    }
    Mesh out;
    out.space = outSpace;
    out.materials = in.materials;
    out.shading = in.shading;
    out.pixelLighting = in.pixelLighting;
    out.normalsGiven = in.normalsGiven;
    if (count == 0)
        return out;
    auto reserve = [&](auto& dst, const auto& src) { dst.reserve(src.size() * count); };
    reserve(out.positions, in.positions);
    reserve(out.normals, in.normals);
    reserve(out.colors, in.colors);
    reserve(out.texcoords, in.texcoords);
    reserve(out.shadePositions, in.shadePositions);
    reserve(out.shadeNormals, in.shadeNormals);
    reserve(out.faceNormals, in.faceNormals);
    reserve(out.faceColors, in.faceColors);
    reserve(out.faceMaterials, in.faceMaterials);
    reserve(out.indices, in.indices);
    out.faceIds.reserve(faces * count);
    for (uint64_t k = 0; k < count; ++k) {
        const Mesh c = transformMesh(in, outFromIn[k], outSpace, precision, threads);
        const uint32_t vertexOffset = uint32_t(out.positions.size());
        auto append = [](auto& dst, const auto& src) {
            auto& v = dst.mut();
            v.insert(v.end(), src.begin(), src.end());
        };
        append(out.positions, c.positions);
        append(out.normals, c.normals);
        append(out.colors, c.colors);
        append(out.texcoords, c.texcoords);
        append(out.shadePositions, c.shadePositions);
        append(out.shadeNormals, c.shadeNormals);
        append(out.faceNormals, c.faceNormals);
        append(out.faceColors, c.faceColors);
        append(out.faceMaterials, c.faceMaterials);
        std::vector<uint32_t>& indices = out.indices.mut();
        for (uint32_t i : c.indices)
            indices.push_back(i + vertexOffset);
        std::vector<uint32_t>& ids = out.faceIds.mut();
        for (uint64_t f = 0; f < faces; ++f) {
            const uint64_t id = in.faceIds.empty() ? f : in.faceIds[f];
            ids.push_back(uint32_t(k * base + id));
        }
    }
    return out;
}

Mesh mergeMeshes(std::span<const Mesh* const> meshes) {
    if (meshes.empty())
        throw InputError("merge: no meshes to merge");
    const Mesh& first = *meshes[0];
    uint64_t totalVertices = 0, totalIdRange = 0;
    bool anyNormals = false, anyFaceNormals = false, anyColors = false, anyTexcoords = false;
    bool anyNormalsGiven = false;
    for (const Mesh* m : meshes) {
        if (m->space != first.space)
            throw InputError(std::string("merge: meshes are in different spaces (") +
                             spaceName(first.space) + " and " + spaceName(m->space) + ")");
        if (m->shading != first.shading || m->pixelLighting != first.pixelLighting)
            throw InputError("merge: meshes were shaded differently; merge before shade.lighting");
        if (m->faceColors.empty() != first.faceColors.empty() ||
            m->shadePositions.empty() != first.shadePositions.empty() ||
            m->shadeNormals.empty() != first.shadeNormals.empty())
            throw InputError("merge: only some meshes carry shading results (face colours or "
                             "per-pixel lighting data); merge before shade.lighting");
        totalVertices += m->vertexCount();
        uint64_t range = m->triangleCount();
        if (!m->faceIds.empty())
            range = uint64_t(*std::max_element(m->faceIds.begin(), m->faceIds.end())) + 1;
        totalIdRange += range;
        anyNormals = anyNormals || !m->normals.empty();
        anyFaceNormals = anyFaceNormals || !m->faceNormals.empty();
        anyColors = anyColors || !m->colors.empty();
        anyTexcoords = anyTexcoords || !m->texcoords.empty();
        anyNormalsGiven = anyNormalsGiven || m->normalsGiven;
    }
    if (totalVertices > (uint64_t(1) << 32) || totalIdRange > (uint64_t(1) << 32))
        throw InputError("merge: the merged mesh exceeds the 32-bit vertex or face id range");

    if (meshes.size() == 1 && !first.materials.empty()) {
        // Nothing to concatenate: every array is shared, only implicit face ids and material
        // indices are made explicit as below.
        Mesh out = first;
        const size_t faces = first.triangleCount();
        if (out.faceIds.empty() && faces > 0) {
            std::vector<uint32_t> ids(faces);
            for (size_t f = 0; f < faces; ++f)
                ids[f] = uint32_t(f);
            out.faceIds = std::move(ids);
        }
        if (out.materials.size() == 1)
            out.faceMaterials.clear();
        else if (out.faceMaterials.empty())
            out.faceMaterials.assign(faces, 0u);
        return out;
    }

    Mesh out;
    out.space = first.space;
    out.shading = first.shading;
    out.pixelLighting = first.pixelLighting;
    out.normalsGiven = anyNormalsGiven;
    out.materials.clear();
    uint32_t idOffset = 0;
    auto append = [](auto& dst, const auto& src) { dst.insert(dst.end(), src.begin(), src.end()); };
    for (const Mesh* src : meshes) {
        const Mesh* m = src;
        Mesh filled;
        const bool needNormals = anyNormals && m->normals.empty() && m->vertexCount() > 0;
        const bool needFaceNormals =
            anyFaceNormals && m->faceNormals.empty() && m->triangleCount() > 0;
        if (needNormals || needFaceNormals) {
            filled = *m;
            if (needNormals)
                computeVertexNormals(filled, true);
            if (needFaceNormals)
                computeFaceNormals(filled);
            m = &filled;
        }
        const uint32_t vertexOffset = uint32_t(out.positions.size());
        const uint32_t materialOffset = uint32_t(out.materials.size());
        append(out.positions, m->positions);
        append(out.normals, m->normals);
        if (anyColors) {
            if (!m->colors.empty()) {
                append(out.colors, m->colors);
            } else {
                // kd of the material of the first triangle that uses each vertex.
                std::vector<Vec3> kd(m->vertexCount(), m->materials.at(0).kd);
                std::vector<uint8_t> seen(m->vertexCount(), 0);
                for (size_t f = 0; f < m->triangleCount(); ++f)
                    for (int k = 0; k < 3; ++k) {
                        uint32_t v = m->indices[3 * f + size_t(k)];
                        if (!seen[v]) {
                            seen[v] = 1;
                            kd[v] = m->materialOf(f).kd;
                        }
                    }
                append(out.colors, kd);
            }
        }
        if (anyTexcoords) {
            if (!m->texcoords.empty())
                append(out.texcoords, m->texcoords);
            else // (0, 0) for the meshes that have none
                out.texcoords.mut().resize(out.texcoords.size() + m->vertexCount(), Vec2(0.0));
        }
        append(out.shadePositions, m->shadePositions);
        append(out.shadeNormals, m->shadeNormals);
        append(out.faceNormals, m->faceNormals);
        append(out.faceColors, m->faceColors);
        append(out.materials, m->materials);
        for (uint32_t i : m->indices)
            out.indices.push_back(i + vertexOffset);
        uint32_t maxId = 0;
        for (size_t f = 0; f < m->triangleCount(); ++f) {
            const uint32_t id = m->faceIds.empty() ? uint32_t(f) : m->faceIds[f];
            maxId = std::max(maxId, id);
            out.faceIds.push_back(idOffset + id);
            out.faceMaterials.push_back(materialOffset +
                                        (m->faceMaterials.empty() ? 0u : m->faceMaterials[f]));
        }
        idOffset += m->triangleCount() == 0 ? 0 : maxId + 1;
    }
    if (out.materials.empty())
        out.materials.push_back(Material{});
    if (out.materials.size() == 1)
        out.faceMaterials.clear(); // every face uses material 0
    return out;
}

} // namespace rf
