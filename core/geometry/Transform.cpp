// mesh@object → mesh@world (and any affine space change): model matrices, normal matrix,
// instancing and merging.
#include "core/geometry/Transform.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"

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

Vec3 transformNormal(const Mat3& nm, const Vec3& n, Precision precision) {
    if (precision == Precision::Float64) {
        Vec3 r = nm * n;
        double len = glm::length(r);
        return len > 0.0 && std::isfinite(len) ? r / len : Vec3(0.0);
    }
    glm::vec3 r = glm::mat3(nm) * glm::vec3(n);
    float len = glm::length(r);
    return len > 0.0f && std::isfinite(len) ? Vec3(r / len) : Vec3(0.0);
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

Mesh transformMesh(const Mesh& in, const Mat4& outFromIn, Space outSpace, Precision precision) {
    if (!finiteMatrix(outFromIn))
        throw InputError("transform: the matrix has a non-finite entry");
    Mesh out = in;
    out.space = outSpace;
    for (auto& p : out.positions)
        p = transformPoint(outFromIn, p, precision);
    if (!out.normals.empty() || !out.faceNormals.empty()) {
        const Mat3 nm = normalMatrix(outFromIn);
        for (auto& n : out.normals)
            n = transformNormal(nm, n, precision);
        for (auto& n : out.faceNormals)
            n = transformNormal(nm, n, precision);
    }
    const Vec3 a(outFromIn[0]), b(outFromIn[1]), c(outFromIn[2]);
    if (glm::dot(a, glm::cross(b, c)) < 0.0) // a mirror reverses the winding: undo it
        for (size_t f = 0; f < out.triangleCount(); ++f)
            std::swap(out.indices[3 * f + 1], out.indices[3 * f + 2]);
    return out;
}

Mesh instanceMesh(const Mesh& in, std::span<const Mat4> outFromIn, Space outSpace,
                  Precision precision) {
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
    std::vector<Mesh> copies;
    copies.reserve(count);
    for (const Mat4& m : outFromIn)
        copies.push_back(transformMesh(in, m, outSpace, precision));
    Mesh out;
    out.space = outSpace;
    out.materials = in.materials;
    out.shading = in.shading;
    out.pixelLighting = in.pixelLighting;
    for (uint64_t k = 0; k < count; ++k) {
        Mesh& c = copies[k];
        const uint32_t vertexOffset = uint32_t(out.positions.size());
        auto append = [](auto& dst, const auto& src) { dst.insert(dst.end(), src.begin(), src.end()); };
        append(out.positions, c.positions);
        append(out.normals, c.normals);
        append(out.colors, c.colors);
        append(out.shadePositions, c.shadePositions);
        append(out.shadeNormals, c.shadeNormals);
        append(out.faceNormals, c.faceNormals);
        append(out.faceColors, c.faceColors);
        append(out.faceMaterials, c.faceMaterials);
        for (uint32_t i : c.indices)
            out.indices.push_back(i + vertexOffset);
        for (uint64_t f = 0; f < faces; ++f) {
            const uint64_t id = in.faceIds.empty() ? f : in.faceIds[f];
            out.faceIds.push_back(uint32_t(k * base + id));
        }
    }
    return out;
}

Mesh mergeMeshes(std::span<const Mesh* const> meshes) {
    if (meshes.empty())
        throw InputError("merge: no meshes to merge");
    const Mesh& first = *meshes[0];
    uint64_t totalVertices = 0, totalIdRange = 0;
    bool anyNormals = false, anyFaceNormals = false, anyColors = false;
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
    }
    if (totalVertices > (uint64_t(1) << 32) || totalIdRange > (uint64_t(1) << 32))
        throw InputError("merge: the merged mesh exceeds the 32-bit vertex or face id range");

    Mesh out;
    out.space = first.space;
    out.shading = first.shading;
    out.pixelLighting = first.pixelLighting;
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
