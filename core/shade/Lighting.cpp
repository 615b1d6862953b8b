// mesh@world → mesh@world: I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q], flat / Gouraud / Phong.
#include "core/shade/Lighting.h"

#include "core/Error.h"
#include "core/Parallel.h"
#include "core/geometry/Normals.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#if (defined(__x86_64__) || defined(__i386__)) && !defined(RF_NO_AVX2_PATH)
#include <immintrin.h>
#endif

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

#if (defined(__x86_64__) || defined(__i386__)) && !defined(RF_NO_AVX2_PATH)
#define RF_LIGHTING_LANES 1
// Gouraud in float32 for eight vertices at a time (AVX2): per lane exactly the operations of
// evaluate<float> in the same order — the same products, sums, square roots and divisions,
// IEEE in every lane, no fused multiply-add (neither the build nor the target enables it) —
// and std::pow per lane, so every colour and counter is the scalar one's. A lane that would
// leave the common path (a normal that is not finite, a vector whose length is 0 or not
// finite, which evaluate handles by rescaling) is marked and lit by evaluate instead.
#pragma GCC diagnostic ignored "-Wpsabi"
typedef float V8f __attribute__((vector_size(32)));
typedef int32_t V8i __attribute__((vector_size(32)));
constexpr int kLightLanes = 8;

struct V8x3 {
    V8f x, y, z;
};
#define RF_LANES_TARGET __attribute__((target("avx2")))
[[gnu::always_inline]] RF_LANES_TARGET inline V8f dot3(const V8x3& a, const V8x3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[gnu::always_inline]] RF_LANES_TARGET inline V8i isFiniteLanes(V8f v) {
    const V8f big = V8f{} + std::numeric_limits<float>::max();
    return (v == v) & (v <= big) & (v >= -big);
}
// v / |v| where |v| > 0 and finite; the lanes where it is not are or-ed into `slow`.
[[gnu::always_inline]] RF_LANES_TARGET inline void normalizeLanes(V8x3& v, V8i& slow) {
    const V8f len = V8f(_mm256_sqrt_ps(__m256(dot3(v, v))));
    slow |= ~((len > 0.0f) & isFiniteLanes(len));
    v.x /= len;
    v.y /= len;
    v.z /= len;
}

// clampColor's channel clamp, per lane.
[[gnu::always_inline]] RF_LANES_TARGET inline V8f clamp01(V8f x) {
    const V8f one = V8f{} + 1.0f;
    return (x > one) ? one : ((x >= 0.0f) ? x : V8f{});
}

// Lights vertices [v0, v0 + 8) of `in` (every one with material 0, kd per vertex when
// vertexKd), into dst as finish() leaves them.
RF_LANES_TARGET void gouraudLanes(const Mesh& in, const Material& material, const Vec3* vertexKd,
                                  const LightSet& lights, const Vec3& eye, ReflectionModel model,
                                  bool clamp, bool markOverflow, size_t v0, Vec3* dst,
                                  LightingCounters& counters) {
    float px[8], py[8], pz[8], nx[8], ny[8], nz[8], kr[8], kg[8], kb[8];
    V8i slow{};
    int32_t diffuseLane[8];
    for (int j = 0; j < kLightLanes; ++j) {
        const Vec4& p = in.positions[v0 + size_t(j)];
        const Vec3& n = in.normals[v0 + size_t(j)];
        const Vec3& kd = vertexKd ? vertexKd[v0 + size_t(j)] : material.kd;
        px[j] = float(p.x), py[j] = float(p.y), pz[j] = float(p.z);
        nx[j] = float(n.x), ny[j] = float(n.y), nz[j] = float(n.z);
        kr[j] = float(kd.x), kg[j] = float(kd.y), kb[j] = float(kd.z);
        diffuseLane[j] = nonZero(kd) ? -1 : 0;
        slow[j] = isFinite(n) ? 0 : -1;
    }
    const auto load = [](const float* a) {
        V8f v;
        std::memcpy(&v, a, sizeof v);
        return v;
    };
    V8i diffuse;
    std::memcpy(&diffuse, diffuseLane, sizeof diffuse);
    const V8x3 kd{load(kr), load(kg), load(kb)};
    const V8x3 p{load(px), load(py), load(pz)};
    V8x3 N{load(nx), load(ny), load(nz)};
    const V3<float> ka(material.ka), ks(material.ks);
    const float q = float(material.shininess);
    const V3<float> ambient = V3<float>(lights.ambient) * ka;
    V8x3 color{V8f{} + ambient.x, V8f{} + ambient.y, V8f{} + ambient.z};
    normalizeLanes(N, slow);
    const bool specular = nonZero(material.ks);
    const V3<float> eyeF(eye);
    V8x3 V{eyeF.x - p.x, eyeF.y - p.y, eyeF.z - p.z};
    if (specular) {
        V8i eyeAtPoint{};
        normalizeLanes(V, eyeAtPoint);
        slow |= eyeAtPoint; // V = N there: rare, left to evaluate
    }
    V8i diffuseTerms{}, specularTerms{};
    for (const Light& light : lights.lights) {
        V8x3 L;
        if (light.type == LightType::Point) {
            const V3<float> lp(light.position);
            L = {lp.x - p.x, lp.y - p.y, lp.z - p.z};
        } else {
            const V3<float> d = -V3<float>(light.direction);
            L = {V8f{} + d.x, V8f{} + d.y, V8f{} + d.z};
        }
        normalizeLanes(L, slow);
        const V8f nDotL = dot3(N, L);
        const V8i lit = nDotL > 0.0f;
        const V3<float> Ip(light.intensity);
        const V8i diffuseHere = lit & diffuse;
        diffuseTerms -= diffuseHere;
        color.x = diffuseHere ? color.x + Ip.x * kd.x * nDotL : color.x;
        color.y = diffuseHere ? color.y + Ip.y * kd.y * nDotL : color.y;
        color.z = diffuseHere ? color.z + Ip.z * kd.z * nDotL : color.z;
        if (!specular)
            continue;
        specularTerms -= lit;
        V8f s = V8f{} + 1.0f; // q = 0: x^0 = 1 for every lit point
        if (q != 0.0f) {
            V8f cosAlpha;
            if (model == ReflectionModel::Phong) {
                const V8x3 R{2.0f * N.x * nDotL - L.x, 2.0f * N.y * nDotL - L.y,
                             2.0f * N.z * nDotL - L.z};
                cosAlpha = dot3(R, V);
            } else {
                V8x3 H{L.x + V.x, L.y + V.y, L.z + V.z};
                normalizeLanes(H, slow);
                cosAlpha = dot3(N, H);
            }
            for (int j = 0; j < kLightLanes; ++j)
                s[j] =
                    lit[j] && cosAlpha[j] > 0.0f ? std::pow(std::min(cosAlpha[j], 1.0f), q) : 0.0f;
        }
        const float sx = Ip.x * ks.x, sy = Ip.y * ks.y, sz = Ip.z * ks.z;
        color.x = lit ? color.x + sx * s : color.x;
        color.y = lit ? color.y + sy * s : color.y;
        color.z = lit ? color.z + sz * s : color.z;
    }
    // finish() in lanes: a float channel converts to double exactly, so its tests against 1
    // and 0 and its clamp are finish's on the double (NaN fails both tests and gives 0).
    const V8f oneF = V8f{} + 1.0f;
    const V8i over = (color.x > oneF) | (color.y > oneF) | (color.z > oneF);
    const V8x3 shown = clamp ? V8x3{clamp01(color.x), clamp01(color.y), clamp01(color.z)} : color;
    for (int j = 0; j < kLightLanes; ++j) {
        const size_t v = v0 + size_t(j);
        if (slow[j]) {
            Material m = material;
            if (vertexKd)
                m.kd = vertexKd[v];
            const Vec3 lit = evaluate<float>(m, lights, xyz(in.positions[v]), in.normals[v], eye,
                                             model, &counters);
            dst[v] = finish(lit, clamp, markOverflow, &counters, nullptr);
            continue;
        }
        ++counters.evaluations;
        counters.diffuseTerms += diffuseTerms[j] ? uint64_t(diffuseTerms[j]) : 0;
        counters.specularTerms += specularTerms[j] ? uint64_t(specularTerms[j]) : 0;
        counters.overflows += over[j] ? 1 : 0;
        dst[v] = over[j] && markOverflow
                     ? kOverflowColor
                     : Vec3(double(shown.x[j]), double(shown.y[j]), double(shown.z[j]));
    }
}

bool lightingLanesAvailable() {
    static const bool lanes = __builtin_cpu_supports("avx2");
    return lanes;
}
#else
#define RF_LIGHTING_LANES 0
#endif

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
        SharedArray<Vec3> colors = SharedArray<Vec3>::recycled(vertices); // every one written
        Vec3* dst = vertices == 0 ? nullptr : colors.mutableData();
        chunkCounters.resize((vertices + kParallelGrain - 1) / kParallelGrain);
#if RF_LIGHTING_LANES
        const bool lanes = precision == Precision::Float32 && !perFaceMaterials && needNormals &&
                           lightingLanesAvailable();
#endif
        parallelFor(vertices, threads, [&](size_t begin, size_t end) {
            LightingCounters& local = chunkCounters[begin / kParallelGrain];
            size_t first = begin;
#if RF_LIGHTING_LANES
            if (lanes)
                for (; first + kLightLanes <= end; first += kLightLanes)
                    gouraudLanes(in, in.materials.at(0),
                                 hasVertexKd ? world.colors.data() : nullptr, lights, eye, model,
                                 clamp, markOverflow, first, dst, local);
#endif
            for (size_t v = first; v < end; ++v) {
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
