#include "core/raster/SurfaceShader.h"

#include "core/Error.h"
#include "core/shade/Lighting.h"

namespace rf {

FragmentShader surfaceShader(const Mesh& mesh, std::atomic<uint64_t>* evaluations) {
    if (mesh.shading != ShadingMode::Phong || !mesh.pixelLighting)
        return defaultFragmentShader(mesh);
    if (mesh.shadePositions.size() != mesh.vertexCount() ||
        mesh.shadeNormals.size() != mesh.vertexCount())
        throw InputError("a Phong-shaded mesh needs shadePositions and shadeNormals per vertex");
    const bool vertexKd = mesh.colors.size() == mesh.vertexCount();
    return [&mesh, vertexKd, evaluations](size_t face, double b0, double b1, double b2,
                                          bool* overflow) {
        if (evaluations)
            evaluations->fetch_add(1, std::memory_order_relaxed);
        const uint32_t* v = &mesh.indices[face * 3];
        // Attributes interpolated with the fragment's perspective-correct weights.
        Vec3 pWorld = b0 * mesh.shadePositions[v[0]] + b1 * mesh.shadePositions[v[1]] +
                      b2 * mesh.shadePositions[v[2]];
        Vec3 nWorld = b0 * mesh.shadeNormals[v[0]] + b1 * mesh.shadeNormals[v[1]] +
                      b2 * mesh.shadeNormals[v[2]];
        const Material& base = mesh.materialOf(face);
        Vec3 c =
            vertexKd
                ? shadePixel(*mesh.pixelLighting,
                             materialWithKd(base, b0 * mesh.colors[v[0]] + b1 * mesh.colors[v[1]] +
                                                      b2 * mesh.colors[v[2]]),
                             pWorld, nWorld, overflow)
                : shadePixel(*mesh.pixelLighting, base, pWorld, nWorld, overflow);
        return Vec3f(c);
    };
}

SurfaceShading surfaceShading(const Mesh& mesh, std::atomic<uint64_t>* evaluations) {
    if (mesh.shading != ShadingMode::Phong || !mesh.pixelLighting)
        return defaultSurfaceShading(mesh);
    SurfaceShading s;
    s.kind = SurfaceShading::Kind::Custom;
    s.mesh = &mesh;
    s.custom = surfaceShader(mesh, evaluations);
    return s;
}

} // namespace rf
