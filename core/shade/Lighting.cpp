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

// The loads of a group's doubles into x, y, z float lanes (float(double) per element, as
// one vertex at a time) and the stores of its colours back, four vertices at a time: written
// lane by lane into arrays and read back as vectors, each load waited for the stores.
typedef double V4d __attribute__((vector_size(32)));
typedef int64_t V4l __attribute__((vector_size(32)));
typedef float V4f __attribute__((vector_size(16)));
typedef int32_t V4i __attribute__((vector_size(16)));
struct V4dx3 {
    V4d x, y, z;
};
[[gnu::always_inline]] RF_LANES_TARGET inline V4d loadV4d(const double* p) {
    V4d v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
// x, y, z of four Vec3s at p (12 doubles).
[[gnu::always_inline]] RF_LANES_TARGET inline V4dx3 loadVec3s(const Vec3* p) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double));
    const double* d = &p->x;
    // a = x0 y0 z0 x1, b = y1 z1 x2 y2, c = z2 x3 y3 z3
    const V4d a = loadV4d(d), b = loadV4d(d + 4), c = loadV4d(d + 8);
    const V4d x = __builtin_shufflevector(a, b, 0, 3, 6, 0); // x0 x1 x2 -
    const V4d y = __builtin_shufflevector(a, b, 1, 4, 7, 0); // y0 y1 y2 -
    const V4d z = __builtin_shufflevector(a, b, 2, 5, 0, 0); // z0 z1 - -
    return {__builtin_shufflevector(x, c, 0, 1, 2, 5), __builtin_shufflevector(y, c, 0, 1, 2, 6),
            __builtin_shufflevector(z, c, 0, 1, 4, 7)};
}
[[gnu::always_inline]] RF_LANES_TARGET inline V8f floats(V4d lo, V4d hi) {
    const V4f a = __builtin_convertvector(lo, V4f), b = __builtin_convertvector(hi, V4f);
    return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
}
[[gnu::always_inline]] RF_LANES_TARGET inline V8i maskLanes(V4l lo, V4l hi) {
    const V4i a = __builtin_convertvector(lo, V4i), b = __builtin_convertvector(hi, V4i);
    return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
}
// Stores x, y, z of four vertices as four Vec3s at p.
[[gnu::always_inline]] RF_LANES_TARGET inline void storeVec3s(Vec3* p, V4d x, V4d y, V4d z) {
    const V4d xy = __builtin_shufflevector(x, y, 0, 4, 1, 5); // x0 y0 x1 y1
    const V4d yz = __builtin_shufflevector(y, z, 1, 5, 2, 6); // y1 z1 y2 z2
    const V4d zx = __builtin_shufflevector(z, x, 2, 7, 3, 3); // z2 x3 z3 z3
    const V4d a = __builtin_shufflevector(xy, z, 0, 1, 4, 2); // x0 y0 z0 x1
    const V4d b = __builtin_shufflevector(yz, x, 0, 1, 6, 2); // y1 z1 x2 y2
    const V4d c = __builtin_shufflevector(zx, y, 0, 1, 7, 2); // z2 x3 y3 z3
    double* d = &p->x;
    std::memcpy(d, &a, sizeof a);
    std::memcpy(d + 4, &b, sizeof b);
    std::memcpy(d + 8, &c, sizeof c);
}

// Lights vertices [v0, v0 + 8) of `in` (every one with material 0, kd per vertex when
// vertexKd), into dst as finish() leaves them.
RF_LANES_TARGET void gouraudLanes(const Mesh& in, const Material& material, const Vec3* vertexKd,
                                  const LightSet& lights, const Vec3& eye, ReflectionModel model,
                                  bool clamp, bool markOverflow, size_t v0, Vec3* dst,
                                  LightingCounters& counters) {
    // The inputs a group of four vertices at a time, as lanes.
    const Vec4* pos = in.positions.data() + v0;
    V4d pxyz[2][3];
    for (int h = 0; h < 2; ++h) {
        const double* d = &pos[4 * h].x;
        const V4d p0 = loadV4d(d), p1 = loadV4d(d + 4), p2 = loadV4d(d + 8), p3 = loadV4d(d + 12);
        const V4d t01 = __builtin_shufflevector(p0, p1, 0, 4, 1, 5); // x0 x1 y0 y1
        const V4d t23 = __builtin_shufflevector(p2, p3, 0, 4, 1, 5);
        const V4d u01 = __builtin_shufflevector(p0, p1, 2, 6, 3, 7); // z0 z1 w0 w1
        const V4d u23 = __builtin_shufflevector(p2, p3, 2, 6, 3, 7);
        pxyz[h][0] = __builtin_shufflevector(t01, t23, 0, 1, 4, 5);
        pxyz[h][1] = __builtin_shufflevector(t01, t23, 2, 3, 6, 7);
        pxyz[h][2] = __builtin_shufflevector(u01, u23, 0, 1, 4, 5);
    }
    const V4dx3 n0 = loadVec3s(in.normals.data() + v0), n1 = loadVec3s(in.normals.data() + v0 + 4);
    // nonZero(kd) per vertex: |x| + |y| + |z| ≠ 0 (a sum of magnitudes is 0 only when each is;
    // NaN is not 0), on the doubles, which may be nonzero below float's range.
    V8i diffuse;
    V8x3 kd;
    if (vertexKd) {
        const V4dx3 k0 = loadVec3s(vertexKd + v0), k1 = loadVec3s(vertexKd + v0 + 4);
        const auto mag = [](const V4dx3& k) {
            const V4d ax = (V4d)((V4l)k.x & INT64_MAX), ay = (V4d)((V4l)k.y & INT64_MAX),
                      az = (V4d)((V4l)k.z & INT64_MAX);
            return (V4l)(ax + ay + az != 0.0);
        };
        diffuse = maskLanes(mag(k0), mag(k1));
        kd = {floats(k0.x, k1.x), floats(k0.y, k1.y), floats(k0.z, k1.z)};
    } else {
        diffuse = V8i{} - (nonZero(material.kd) ? 1 : 0);
        const V3<float> k(material.kd);
        kd = {V8f{} + k.x, V8f{} + k.y, V8f{} + k.z};
    }
    const V8x3 p{floats(pxyz[0][0], pxyz[1][0]), floats(pxyz[0][1], pxyz[1][1]),
                 floats(pxyz[0][2], pxyz[1][2])};
    V8x3 N{floats(n0.x, n1.x), floats(n0.y, n1.y), floats(n0.z, n1.z)};
    // isFinite(n) per vertex, on the doubles.
    const auto finite = [](const V4dx3& n) {
        const V4d big = V4d{} + std::numeric_limits<double>::max();
        const auto ok = [&](V4d v) { return (v == v) & (v <= big) & (v >= -big); };
        return ok(n.x) & ok(n.y) & ok(n.z);
    };
    V8i slow = ~maskLanes(finite(n0), finite(n1));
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
    // Every lane's colour stored four vertices at a time, then the lanes that are not that
    // colour (slow, or marked as overflowing) rewritten one by one.
    const auto half = [](V8f v, int h) {
        const V4f quad = h == 0 ? __builtin_shufflevector(v, v, 0, 1, 2, 3)
                                : __builtin_shufflevector(v, v, 4, 5, 6, 7);
        return __builtin_convertvector(quad, V4d);
    };
    for (int h = 0; h < 2; ++h)
        storeVec3s(dst + v0 + size_t(4 * h), half(shown.x, h), half(shown.y, h), half(shown.z, h));
    uint64_t evaluations = 0, diffuseSum = 0, specularSum = 0, overflows = 0;
    for (int j = 0; j < kLightLanes; ++j) {
        const uint64_t fast = slow[j] ? 0 : 1;
        evaluations += fast;
        diffuseSum += fast * uint64_t(uint32_t(diffuseTerms[j]));
        specularSum += fast * uint64_t(uint32_t(specularTerms[j]));
        overflows += fast & (over[j] ? 1 : 0);
    }
    counters.evaluations += evaluations;
    counters.diffuseTerms += diffuseSum;
    counters.specularTerms += specularSum;
    counters.overflows += overflows;
    const V8i rewrite = slow | (markOverflow ? over : V8i{});
    if (_mm256_movemask_ps(__m256(rewrite)) == 0)
        return;
    for (int j = 0; j < kLightLanes; ++j) {
        const size_t v = v0 + size_t(j);
        if (slow[j]) {
            Material m = material;
            if (vertexKd)
                m.kd = vertexKd[v];
            const Vec3 lit = evaluate<float>(m, lights, xyz(in.positions[v]), in.normals[v], eye,
                                             model, &counters);
            dst[v] = finish(lit, clamp, markOverflow, &counters, nullptr);
        } else if (over[j] && markOverflow) {
            dst[v] = kOverflowColor;
        }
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
