// mesh@world → mesh@world: I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q], flat / Gouraud / Phong.
#include "core/shade/Lighting.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/geometry/Normals.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace rf {

namespace {

template <typename T> using V3 = glm::tvec3<T, glm::defaultp>;

/// v/|v|; false when v is 0 or not finite. |v|² overflows in float32 once a component
/// passes ~1.8e19 (a scene at 1e30) and underflows below ~1e-19: then v is first divided by
/// its largest |component|, which is exact up to rounding and keeps the direction.
template <typename T> bool normalizeInPlace(V3<T>& v) {
    T len = glm::length(v);
    if (!(len > T(0)) || !std::isfinite(len)) {
        const T largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
        if (!(largest > T(0)) || !std::isfinite(largest))
            return false;
        v /= largest;
        len = glm::length(v);
    }
    v /= len;
    return true;
}

bool nonZero(const Vec3& c) { return c.x != 0.0 || c.y != 0.0 || c.z != 0.0; }

template <typename T>
Vec3 evaluate(const Material& material, const LightSet& lights, const Vec3& pWorldD,
              const Vec3& nWorldD, const Vec3& eyeD, ReflectionModel model,
              LightingCounters* counters) {
    const V3<T> ka(material.ka), kd(material.kd), ks(material.ks);
    const T q = T(material.shininess);
    V3<T> color = V3<T>(lights.ambient) * ka; // Ia·ka
    if (counters)
        ++counters->evaluations;
    V3<T> N(nWorldD);
    if (!isFinite(nWorldD) || !normalizeInPlace(N))
        return Vec3(color); // no orientation: ambient only
    const V3<T> p(pWorldD);
    const bool diffuse = nonZero(material.kd), specular = nonZero(material.ks);
    V3<T> V = V3<T>(eyeD) - p;
    if (specular && !normalizeInPlace(V))
        V = N; // eye at the point: look along the normal
    for (const Light& light : lights.lights) {
        V3<T> L =
            light.type == LightType::Point ? V3<T>(light.position) - p : -V3<T>(light.direction);
        if (!normalizeInPlace(L))
            continue; // light at the point (or no direction): L undefined, no contribution
        const T nDotL = glm::dot(N, L);
        if (!(nDotL > T(0)))
            continue; // the light is behind the surface
        const V3<T> Ip(light.intensity);
        if (diffuse) {
            color += Ip * kd * nDotL; // Lambert: Ip·kd·cos θ
            if (counters)
                ++counters->diffuseTerms;
        }
        if (specular) {
            T s;
            if (q == T(0)) {
                s = T(1); // x^0 = 1 for every lit point
            } else {
                T cosAlpha;
                if (model == ReflectionModel::Phong) {
                    const V3<T> R = T(2) * N * nDotL - L; // R = 2N(N·L) − L
                    cosAlpha = glm::dot(R, V);
                } else {
                    V3<T> H = L + V;
                    cosAlpha = normalizeInPlace(H) ? glm::dot(N, H) : T(0);
                }
                s = cosAlpha > T(0) ? std::pow(std::min(cosAlpha, T(1)), q) : T(0);
            }
            color += Ip * ks * s;
            if (counters)
                ++counters->specularTerms;
        }
    }
    return Vec3(color);
}

Vec3 xyz(const Vec4& p) { return Vec3(p.x, p.y, p.z); }

/// Clamps and marks one lit colour as the options say; counts overflow.
Vec3 finish(const Vec3& lit, bool clamp, bool markOverflow, LightingCounters* counters,
            bool* overflowedOut) {
    bool overflowed = false;
    Vec3 clamped = clampColor(lit, &overflowed);
    if (overflowed && counters)
        ++counters->overflows;
    if (overflowedOut)
        *overflowedOut = overflowed;
    if (overflowed && markOverflow)
        return kOverflowColor;
    return clamp ? clamped : lit;
}

/// Material of the first triangle using each vertex.
std::vector<uint32_t> vertexMaterialFaces(const Mesh& mesh) {
    std::vector<uint32_t> face(mesh.vertexCount(), 0);
    std::vector<uint8_t> seen(mesh.vertexCount(), 0);
    for (size_t f = 0; f < mesh.triangleCount(); ++f)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh.indices[3 * f + size_t(k)];
            if (!seen[v]) {
                seen[v] = 1;
                face[v] = uint32_t(f);
            }
        }
    return face;
}

} // namespace

Vec3 evaluateLighting(const Material& material, const LightSet& lights, const Vec3& pWorld,
                      const Vec3& nWorld, const Vec3& eye, ReflectionModel model,
                      Precision precision, LightingCounters* counters) {
    if (!(material.shininess >= 0.0) || !std::isfinite(material.shininess))
        throw InputError("lighting: material shininess q must be a finite number ≥ 0, got " +
                         std::to_string(material.shininess));
    if (precision == Precision::Float64)
        return evaluate<double>(material, lights, pWorld, nWorld, eye, model, counters);
    return evaluate<float>(material, lights, pWorld, nWorld, eye, model, counters);
}

Vec3 clampColor(const Vec3& color, bool* overflowed) {
    bool over = false;
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
        const double x = color[c];
        over = over || x > 1.0;
        out[c] = x > 1.0 ? 1.0 : (x >= 0.0 ? x : 0.0); // NaN fails both tests → 0
    }
    if (overflowed)
        *overflowed = over;
    return out;
}

Mesh shadeMesh(const Mesh& world, const LightSet& lights, const Vec3& eye, ShadingMode mode,
               ReflectionModel model, bool clamp, bool markOverflow, Precision precision,
               LightingCounters& counters, int threads) {
    if (world.space != Space::World)
        throw InputError(std::string("lighting: the mesh must be in world space, got ") +
                         spaceName(world.space));
    if (!isFinite(eye))
        throw InputError("lighting: the eye position is not finite");
    for (const Material& m : world.materials)
        if (!(m.shininess >= 0.0) || !std::isfinite(m.shininess))
            throw InputError("lighting: material shininess q must be a finite number ≥ 0, got " +
                             std::to_string(m.shininess));
    Mesh out = world; // shares every array; the ones the mode computes are replaced below
    out.shading = mode;
    const bool needNormals = !lights.lights.empty();
    const bool hasVertexKd = world.colors.size() == world.vertexCount() && !world.colors.empty();
    // Counters per chunk of parallelFor, added up after the loop (integers: any order).
    std::vector<LightingCounters> chunkCounters;
    auto sumCounters = [&] {
        for (const LightingCounters& c : chunkCounters)
            counters += c;
    };

    switch (mode) {
    case ShadingMode::None: out.shading = world.shading; return out;
    case ShadingMode::Flat: {
        if (needNormals && out.faceNormals.size() != out.triangleCount())
            computeFaceNormals(out, threads);
        const Mesh& in = out;
        const size_t faces = in.triangleCount();
        std::vector<Vec3> faceColors(faces);
        Vec3* dst = faceColors.data();
        chunkCounters.resize((faces + kParallelGrain - 1) / kParallelGrain);
        parallelFor(faces, threads, [&](size_t begin, size_t end) {
            LightingCounters& local = chunkCounters[begin / kParallelGrain];
            for (size_t f = begin; f < end; ++f) {
                const uint32_t* t = &in.indices[3 * f];
                const Vec3 centroid =
                    (xyz(in.positions[t[0]]) + xyz(in.positions[t[1]]) + xyz(in.positions[t[2]])) /
                    3.0;
                Material material = in.materialOf(f);
                if (hasVertexKd)
                    material.kd =
                        (world.colors[t[0]] + world.colors[t[1]] + world.colors[t[2]]) / 3.0;
                const Vec3 n = needNormals ? in.faceNormals[f] : Vec3(0.0);
                const Vec3 lit =
                    evaluateLighting(material, lights, centroid, n, eye, model, precision, &local);
                dst[f] = finish(lit, clamp, markOverflow, &local, nullptr);
            }
        });
        sumCounters();
        out.faceColors = std::move(faceColors);
        return out;
    }
    case ShadingMode::Gouraud: {
        if (needNormals && out.normals.size() != out.vertexCount())
            computeVertexNormals(out, true, threads);
        const Mesh& in = out;
        // With no per-face materials every vertex has material 0: no need to find its face.
        const bool perFaceMaterials = !in.faceMaterials.empty() && in.triangleCount() > 0;
        const std::vector<uint32_t> materialFace =
            perFaceMaterials ? vertexMaterialFaces(in) : std::vector<uint32_t>();
        const size_t vertices = in.vertexCount();
        std::vector<Vec3> colors(vertices);
        Vec3* dst = colors.data();
        chunkCounters.resize((vertices + kParallelGrain - 1) / kParallelGrain);
        parallelFor(vertices, threads, [&](size_t begin, size_t end) {
            LightingCounters& local = chunkCounters[begin / kParallelGrain];
            for (size_t v = begin; v < end; ++v) {
                Material material =
                    perFaceMaterials ? in.materialOf(materialFace[v]) : in.materials.at(0);
                if (hasVertexKd)
                    material.kd = world.colors[v];
                const Vec3 n = needNormals ? in.normals[v] : Vec3(0.0);
                const Vec3 lit = evaluateLighting(material, lights, xyz(in.positions[v]), n, eye,
                                                  model, precision, &local);
                dst[v] = finish(lit, clamp, markOverflow, &local, nullptr);
            }
        });
        sumCounters();
        out.colors = std::move(colors);
        return out;
    }
    case ShadingMode::Phong: {
        if (out.normals.size() != out.vertexCount())
            computeVertexNormals(out, true, threads);
        const Mesh& in = out;
        std::vector<Vec3> shadePositions(in.vertexCount());
        Vec3* dst = shadePositions.data();
        const Vec4* src = in.positions.data();
        parallelFor(shadePositions.size(), threads, [&](size_t begin, size_t end) {
            for (size_t v = begin; v < end; ++v)
                dst[v] = xyz(src[v]);
        });
        out.shadePositions = std::move(shadePositions);
        out.shadeNormals = in.normals; // shared: world-space normals are what Phong needs
        auto pixel = std::make_shared<PixelLighting>();
        pixel->lights = lights;
        pixel->eye = eye;
        pixel->model = model;
        pixel->clamp = clamp;
        pixel->markOverflow = markOverflow;
        pixel->precision = precision;
        out.pixelLighting = std::move(pixel);
        return out;
    }
    }
    return out;
}

Vec3 shadePixel(const PixelLighting& pixel, const Material& material, const Vec3& pWorld,
                const Vec3& nWorld, bool* overflowed, LightingCounters* counters) {
    // evaluateLighting renormalizes N (interpolated normals are shorter than 1).
    const Vec3 lit = evaluateLighting(material, pixel.lights, pWorld, nWorld, pixel.eye,
                                      pixel.model, pixel.precision, counters);
    return finish(lit, pixel.clamp, pixel.markOverflow, counters, overflowed);
}

} // namespace rf
