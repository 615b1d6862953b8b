// The lecture's illumination model: Lambert, Phong/Blinn specular, ambient, several coloured
// lights, clamping; degenerate inputs; flat / Gouraud / Phong shading of meshes.
#include "core/shade/Lighting.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"
#include "core/geometry/Procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace rf {
namespace {

constexpr double kPi = 3.14159265358979323846;

Material matte(double kd, double ka = 0.0) { return Material{Vec3(ka), Vec3(kd), Vec3(0.0), 1.0}; }

LightSet oneDirectional(const Vec3& towardsLight, Vec3 intensity = Vec3(1.0),
                        Vec3 ambient = Vec3(0.0)) {
    LightSet set;
    set.ambient = ambient;
    Light l;
    l.type = LightType::Directional;
    l.direction = -towardsLight; // the light shines along −L
    l.intensity = intensity;
    set.lights.push_back(l);
    return set;
}

void expectVecNear(const Vec3& a, const Vec3& b, double tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

const Vec3 kN(0, 0, 1);
const Vec3 kP(0.0);
const Vec3 kEye(0, 0, 10);

// ---- the lecture's formulas with hand-computed values ----------------------------------------

TEST(Lighting, LambertAtSeveralAnglesAndKd) {
    // Id = Ip·kd·cos θ with Ip = 1: θ = 0 → kd, 60° → kd/2, 90° and 120° → 0.
    const double s60 = std::sqrt(3.0) / 2.0;
    const struct {
        Vec3 L;
        double cosTheta;
    } angles[] = {{Vec3(0, 0, 1), 1.0},
                  {Vec3(s60, 0, 0.5), 0.5},
                  {Vec3(1, 0, 0), 0.0},
                  {Vec3(s60, 0, -0.5), 0.0}};
    for (double kd : {0.4, 0.55, 0.7, 0.85, 1.0})
        for (const auto& a : angles) {
            const Vec3 I = evaluateLighting(matte(kd), oneDirectional(a.L), kP, kN, kEye,
                                            ReflectionModel::Phong, Precision::Float64);
            expectVecNear(I, Vec3(kd * a.cosTheta), 1e-15);
        }
}

TEST(Lighting, ReflectionVector) {
    // N = +y, L at 45° on the +x side: R = 2N(N·L) − L is the mirror image on the −x side.
    const Vec3 N(0, 1, 0), L = glm::normalize(Vec3(1, 1, 0));
    const Vec3 R = reflectDirection(N, L);
    expectVecNear(R, glm::normalize(Vec3(-1, 1, 0)), 1e-15);
    // Angle of incidence = angle of reflection, unit length, coplanar with N and L.
    for (const Vec3& l :
         {L, glm::normalize(Vec3(0.3, 0.9, -0.2)), glm::normalize(Vec3(-2, 0.1, 1))}) {
        const Vec3 r = reflectDirection(N, l);
        EXPECT_NEAR(glm::length(r), 1.0, 1e-15);
        EXPECT_NEAR(glm::dot(N, r), glm::dot(N, l), 1e-15);
        EXPECT_NEAR(glm::dot(glm::cross(N, l), r), 0.0, 1e-15);
        expectVecNear(r + l, 2.0 * glm::dot(N, l) * N, 1e-15); // R + L along N
    }
}

TEST(Lighting, PhongSpecularCosPowerQ) {
    // L at 45°: R = (1,0,1)/√2. V exactly along R → (R·V)^q = 1; V 30° away → cos^q 30°.
    const Vec3 L = glm::normalize(Vec3(-1, 0, 1));
    Material m{Vec3(0.0), Vec3(0.0), Vec3(0.5), 10.0};
    const Vec3 alongR = 5.0 * glm::normalize(Vec3(1, 0, 1));
    Vec3 I = evaluateLighting(m, oneDirectional(L), kP, kN, alongR, ReflectionModel::Phong,
                              Precision::Float64);
    expectVecNear(I, Vec3(0.5), 1e-15);
    // Rotate R by 30° about y towards +z: angle to R = 30°; (√3/2)^10 = 243/1024.
    const double a = 45.0 * kPi / 180.0 - 30.0 * kPi / 180.0;
    const Vec3 V30 = 5.0 * Vec3(std::sin(a), 0, std::cos(a));
    I = evaluateLighting(m, oneDirectional(L), kP, kN, V30, ReflectionModel::Phong,
                         Precision::Float64);
    expectVecNear(I, Vec3(0.5 * 243.0 / 1024.0), 1e-14); // q = 10 amplifies rounding of R·V
    // V on the far side of N from R: R·V < 0 → no highlight.
    const Vec3 behind = 5.0 * glm::normalize(Vec3(-1, 0, -0.2));
    I = evaluateLighting(m, oneDirectional(L), kP, kN, behind, ReflectionModel::Phong,
                         Precision::Float64);
    EXPECT_EQ(I, Vec3(0.0));
}

TEST(Lighting, BlinnUsesHalfVector) {
    // V = L → H = L, (N·H)^q = (N·L)^q = cos^q 60° = 1/2^q.
    const double s60 = std::sqrt(3.0) / 2.0;
    const Vec3 L(s60, 0, 0.5);
    Material m{Vec3(0.0), Vec3(0.0), Vec3(1.0), 3.0};
    const Vec3 I = evaluateLighting(m, oneDirectional(L), kP, kN, 4.0 * L, ReflectionModel::Blinn,
                                    Precision::Float64);
    expectVecNear(I, Vec3(0.125), 1e-15);
    // Phong for the same configuration: R·V = cos 120° < 0 → 0.
    EXPECT_EQ(evaluateLighting(m, oneDirectional(L), kP, kN, 4.0 * L, ReflectionModel::Phong,
                               Precision::Float64),
              Vec3(0.0));
}

TEST(Lighting, AmbientOnly) {
    // The lecture's ambient strip: Ia = 1, ka = 0 .. 0.6, no light sources.
    LightSet set;
    set.ambient = Vec3(1.0);
    for (double ka : {0.0, 0.015, 0.3, 0.45, 0.6}) {
        Material m{Vec3(ka), Vec3(0.4), Vec3(0.3), 8.0};
        EXPECT_EQ(
            evaluateLighting(m, set, kP, kN, kEye, ReflectionModel::Phong, Precision::Float64),
            Vec3(ka));
    }
}

TEST(Lighting, SeveralColouredLightsSumAndClamp) {
    // I_λ = Ia_λ·ka_λ + Σ Im_λ [kd_λ (N·L) + ks_λ (R·V)^q], two lights, N = +z, eye on +z.
    LightSet set;
    set.ambient = Vec3(0.2, 0.2, 0.4);
    Light red;
    red.type = LightType::Directional;
    red.direction = Vec3(0, 0, -1); // L = +z: N·L = 1, R = +z, R·V = 1
    red.intensity = Vec3(1.0, 0.2, 0.0);
    Light blue;
    blue.type = LightType::Point;
    blue.position = Vec3(std::sqrt(3.0), 0, 1); // L at 60°: N·L = 1/2, R·V = cos 60° = 1/2
    blue.intensity = Vec3(0.0, 0.5, 2.0);
    set.lights = {red, blue};
    Material m{Vec3(0.5, 0.5, 0.5), Vec3(0.8, 0.6, 0.4), Vec3(0.2, 0.2, 0.2), 2.0};
    const Vec3 I =
        evaluateLighting(m, set, kP, kN, kEye, ReflectionModel::Phong, Precision::Float64);
    // red:   Ia·ka = 0.1 + 1.0·(0.8·1 + 0.2·1) + 0   = 1.1
    // green: 0.1 + 0.2·(0.6 + 0.2) + 0.5·(0.6·0.5 + 0.2·0.25) = 0.1 + 0.16 + 0.175 = 0.435
    // blue:  0.2 + 0 + 2.0·(0.4·0.5 + 0.2·0.25) = 0.2 + 0.5 = 0.7
    expectVecNear(I, Vec3(1.1, 0.435, 0.7), 1e-15);
    bool overflowed = false;
    const Vec3 clamped = clampColor(I, &overflowed);
    EXPECT_TRUE(overflowed);
    expectVecNear(clamped, Vec3(1.0, 0.435, 0.7), 1e-15);
    overflowed = true;
    EXPECT_EQ(clampColor(Vec3(0.25, 1.0, 0.0), &overflowed), Vec3(0.25, 1.0, 0.0));
    EXPECT_FALSE(overflowed);
    EXPECT_EQ(clampColor(Vec3(-0.5, NAN, 3.0)), Vec3(0.0, 0.0, 1.0));
}

TEST(Lighting, LightBehindSurfaceGivesNothing) {
    Material m{Vec3(0.0), Vec3(1.0), Vec3(1.0), 0.0}; // q = 0 would light everything lit
    const Vec3 I = evaluateLighting(m, oneDirectional(Vec3(0, 0, -1)), kP, kN, kEye,
                                    ReflectionModel::Phong, Precision::Float64);
    EXPECT_EQ(I, Vec3(0.0));
}

TEST(Lighting, ShininessExtremes) {
    const Vec3 L = glm::normalize(Vec3(-1, 0, 1));
    // q = 0: (R·V)^0 = 1 for every lit point, even when R·V ≤ 0.
    Material q0{Vec3(0.0), Vec3(0.0), Vec3(0.3), 0.0};
    const Vec3 away = glm::normalize(Vec3(-1, 0, 0.01)); // R·V < 0
    EXPECT_EQ(evaluateLighting(q0, oneDirectional(L), kP, kN, away, ReflectionModel::Phong,
                               Precision::Float64),
              Vec3(0.3));
    // q = 1e6: finite; exactly along R → ks, a little off → 0 (underflow, no NaN).
    Material q6{Vec3(0.0), Vec3(0.0), Vec3(0.3), 1e6};
    const Vec3 alongR = glm::normalize(Vec3(1, 0, 1));
    Vec3 I = evaluateLighting(q6, oneDirectional(L), kP, kN, alongR, ReflectionModel::Phong,
                              Precision::Float64);
    EXPECT_TRUE(isFinite(I));
    EXPECT_NEAR(I.x, 0.3, 1e-9); // R·V = 1 − O(ε): (1 − 1e-16)^1e6 ≈ 1 − 1e-10
    I = evaluateLighting(q6, oneDirectional(L), kP, kN, glm::normalize(Vec3(1, 0.1, 1)),
                         ReflectionModel::Phong, Precision::Float32);
    EXPECT_EQ(I, Vec3(0.0));
    Material bad{Vec3(0.0), Vec3(0.0), Vec3(0.3), -1.0};
    EXPECT_THROW(evaluateLighting(bad, oneDirectional(L), kP, kN, kEye, ReflectionModel::Phong,
                                  Precision::Float64),
                 InputError);
}

TEST(Lighting, DegenerateInputsNeverNaN) {
    Material m{Vec3(0.1), Vec3(0.7), Vec3(0.3), 32.0};
    LightSet set = oneDirectional(Vec3(0, 0, 1), Vec3(1.0), Vec3(1.0));
    // Zero or NaN normal → ambient only.
    for (const Vec3& n : {Vec3(0.0), Vec3(NAN, 0, 1), Vec3(INFINITY, 0, 0)})
        EXPECT_EQ(evaluateLighting(m, set, kP, n, kEye, ReflectionModel::Phong, Precision::Float64),
                  Vec3(0.1));
    // A point light exactly at the surface point contributes nothing.
    LightSet atPoint;
    Light l;
    l.position = kP;
    atPoint.lights.push_back(l);
    atPoint.ambient = Vec3(0.5);
    EXPECT_EQ(
        evaluateLighting(m, atPoint, kP, kN, kEye, ReflectionModel::Phong, Precision::Float64),
        Vec3(0.05));
    // Eye at the point: V = N. Light along N → R = N = V: full highlight.
    EXPECT_EQ(evaluateLighting(m, set, kP, kN, kP, ReflectionModel::Blinn, Precision::Float64),
              Vec3(0.1 + 0.7 + 0.3));
    // Blinn with L = −V (H = 0): no highlight, no NaN.
    const Vec3 L = glm::normalize(Vec3(1, 0, 1));
    const Vec3 I = evaluateLighting(m, oneDirectional(L), kP, kN, -3.0 * L, ReflectionModel::Blinn,
                                    Precision::Float64);
    EXPECT_TRUE(isFinite(I));
    expectVecNear(I, Vec3(0.7 * L.z), 1e-15);
}

TEST(Lighting, CountersSkipZeroTerms) {
    LightSet set = oneDirectional(Vec3(0, 0, 1));
    set.lights.push_back(set.lights[0]);
    set.lights[1].direction = Vec3(0, 0, 1); // behind: neither term
    LightingCounters c;
    evaluateLighting(Material{Vec3(0.1), Vec3(0.5), Vec3(0.0), 8.0}, set, kP, kN, kEye,
                     ReflectionModel::Phong, Precision::Float64, &c);
    EXPECT_EQ(c.evaluations, 1u);
    EXPECT_EQ(c.diffuseTerms, 1u);
    EXPECT_EQ(c.specularTerms, 0u); // ks = 0: no pow
    evaluateLighting(Material{Vec3(0.1), Vec3(0.0), Vec3(0.5), 8.0}, set, kP, kN, kEye,
                     ReflectionModel::Phong, Precision::Float64, &c);
    EXPECT_EQ(c.evaluations, 2u);
    EXPECT_EQ(c.diffuseTerms, 1u);
    EXPECT_EQ(c.specularTerms, 1u);
}

// ---- comparison with a long double reference ---------------------------------------------

using LV = long double;
struct V3L {
    LV x, y, z;
};
V3L sub(V3L a, V3L b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
LV dot(V3L a, V3L b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3L unit(V3L a) {
    LV l = std::sqrt(dot(a, a));
    return {a.x / l, a.y / l, a.z / l};
}
V3L L3(const Vec3& v) { return {v.x, v.y, v.z}; }

Vec3 referencePhong(const Material& m, const LightSet& s, Vec3 p, Vec3 n, Vec3 eye) {
    V3L N = unit(L3(n)), V = unit(sub(L3(eye), L3(p)));
    LV out[3];
    for (int c = 0; c < 3; ++c)
        out[c] = LV(s.ambient[c]) * LV(m.ka[c]);
    for (const Light& l : s.lights) {
        V3L L = l.type == LightType::Point
                    ? unit(sub(L3(l.position), L3(p)))
                    : unit(V3L{-l.direction.x, -l.direction.y, -l.direction.z});
        LV nl = dot(N, L);
        if (nl <= 0)
            continue;
        V3L R{2 * N.x * nl - L.x, 2 * N.y * nl - L.y, 2 * N.z * nl - L.z};
        LV rv = dot(R, V);
        LV spec = rv > 0 ? std::pow(rv, LV(m.shininess)) : 0;
        for (int c = 0; c < 3; ++c)
            out[c] += LV(l.intensity[c]) * (LV(m.kd[c]) * nl + LV(m.ks[c]) * spec);
    }
    return Vec3(double(out[0]), double(out[1]), double(out[2]));
}

TEST(Lighting, MatchesLongDoubleReference) {
    SplitMix64 rng(7);
    auto u = [&] { return 2.0 * rng.uniform() - 1.0; };
    double worst64 = 0.0, worst32 = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        LightSet s;
        s.ambient = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
        for (int k = 0; k < 3; ++k) {
            Light l;
            l.type = k % 2 ? LightType::Directional : LightType::Point;
            l.position = 10.0 * Vec3(u(), u(), u());
            l.direction = Vec3(u(), u(), u());
            l.intensity = Vec3(rng.uniform(), rng.uniform(), rng.uniform());
            s.lights.push_back(l);
        }
        Material m{Vec3(rng.uniform()), Vec3(rng.uniform(), rng.uniform(), rng.uniform()),
                   Vec3(rng.uniform()), 1.0 + 100.0 * rng.uniform()};
        const Vec3 p(u(), u(), u()), n(u(), u(), u()), eye = 10.0 * Vec3(u(), u(), u());
        const Vec3 ref = referencePhong(m, s, p, n, eye);
        const Vec3 d =
            evaluateLighting(m, s, p, n, eye, ReflectionModel::Phong, Precision::Float64);
        const Vec3 f =
            evaluateLighting(m, s, p, n, eye, ReflectionModel::Phong, Precision::Float32);
        for (int c = 0; c < 3; ++c) {
            worst64 = std::max(worst64, std::abs(d[c] - ref[c]));
            worst32 = std::max(worst32, std::abs(f[c] - ref[c]));
        }
    }
    // Values are O(1); q ≤ 101 amplifies the error of R·V about q-fold.
    EXPECT_LT(worst64, 1e-12);
    EXPECT_LT(worst32, 1e-4);
    EXPECT_GT(worst32, worst64);
}

// ---- shading meshes -----------------------------------------------------------------------

Mesh worldGrid() {
    Mesh m = makeGrid(2, 2.0);
    m.space = Space::World;
    m.normals.clear();
    return m;
}

TEST(ShadeMesh, FlatLightsEachFaceAtItsCentroid) {
    Mesh m = worldGrid();
    m.materials = {Material{Vec3(0.1), Vec3(0.5), Vec3(0.0), 1.0}};
    const LightSet lights = oneDirectional(Vec3(0, 0, 1), Vec3(1.0), Vec3(1.0));
    LightingCounters c;
    Mesh out = shadeMesh(m, lights, kEye, ShadingMode::Flat, ReflectionModel::Phong, true, false,
                         Precision::Float64, c);
    EXPECT_EQ(out.shading, ShadingMode::Flat);
    ASSERT_EQ(out.faceColors.size(), 8u);
    ASSERT_EQ(out.faceNormals.size(), 8u); // computed
    for (const Vec3& col : out.faceColors)
        EXPECT_EQ(col, Vec3(0.6));
    EXPECT_EQ(c.evaluations, 8u);
    EXPECT_EQ(c.diffuseTerms, 8u);
    EXPECT_EQ(c.specularTerms, 0u);

    // A point light: the face colour is the illumination at the centroid.
    LightSet point;
    Light l;
    l.position = Vec3(0.3, 0.7, 2.0);
    point.lights.push_back(l);
    out = shadeMesh(m, point, kEye, ShadingMode::Flat, ReflectionModel::Phong, false, false,
                    Precision::Float64, c);
    for (size_t f = 0; f < out.triangleCount(); ++f) {
        const uint32_t* t = &out.indices[3 * f];
        const Vec3 centroid =
            (Vec3(out.positions[t[0]]) + Vec3(out.positions[t[1]]) + Vec3(out.positions[t[2]])) /
            3.0;
        EXPECT_EQ(out.faceColors[f], evaluateLighting(m.materials[0], point, centroid, kN, kEye,
                                                      ReflectionModel::Phong, Precision::Float64));
    }
}

TEST(ShadeMesh, GouraudLightsVertices) {
    Mesh sphere = makeIcosphere(1, 1.0);
    sphere.space = Space::World;
    const LightSet lights =
        oneDirectional(glm::normalize(Vec3(1, 1, 1)), Vec3(0.9, 0.8, 0.7), Vec3(0.2));
    LightingCounters c;
    Mesh out = shadeMesh(sphere, lights, kEye, ShadingMode::Gouraud, ReflectionModel::Blinn, true,
                         false, Precision::Float64, c);
    ASSERT_EQ(out.colors.size(), sphere.vertexCount());
    for (size_t v = 0; v < sphere.vertexCount(); ++v)
        EXPECT_EQ(out.colors[v],
                  clampColor(evaluateLighting(sphere.materials[0], lights,
                                              Vec3(sphere.positions[v]), sphere.normals[v], kEye,
                                              ReflectionModel::Blinn, Precision::Float64)));
    EXPECT_EQ(c.evaluations, sphere.vertexCount());
    // Missing normals are computed.
    Mesh noNormals = sphere;
    noNormals.normals.clear();
    out = shadeMesh(noNormals, lights, kEye, ShadingMode::Gouraud, ReflectionModel::Blinn, true,
                    false, Precision::Float64, c);
    EXPECT_EQ(out.normals.size(), sphere.vertexCount());
}

// Gouraud in float32 lights eight vertices at a time where the CPU has AVX2: every colour and
// counter must be what evaluateLighting gives vertex by vertex, also for the vertices that
// leave the common path (zero, tiny, huge and non-finite normals, the eye or a point light at
// the vertex, L = −V in Blinn, kd = 0 and kd below float's range), for both models, q = 0 and
// several lights.
TEST(ShadeMesh, GouraudFloat32MatchesEvaluatePerVertex) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    const Vec3 eye(0.3, -0.2, 4.0);
    Mesh m;
    m.space = Space::World;
    const size_t n = 8 * 40 + 5; // a tail the lanes do not cover
    for (size_t v = 0; v < n; ++v) {
        m.positions.push_back(Vec4(u(rng), u(rng), u(rng), 1.0));
        m.normals.push_back(Vec3(u(rng), u(rng), u(rng)));
        m.colors.push_back(Vec3(0.5 + 0.25 * u(rng), 0.5, 0.5 + 0.25 * u(rng)));
    }
    for (size_t v = 0; v + 2 < n; v += 3)
        m.indices.insert(m.indices.end(), {uint32_t(v), uint32_t(v + 1), uint32_t(v + 2)});
    const double inf = std::numeric_limits<double>::infinity();
    m.normals[3] = Vec3(0.0);
    m.normals[9] = Vec3(1e-30, 0.0, 2e-30);  // |N|² underflows in float
    m.normals[10] = Vec3(3e20, -1e20, 1e20); // |N|² overflows in float
    m.normals[17] = Vec3(std::nan(""), 0.0, 1.0);
    m.normals[18] = Vec3(inf, 0.0, 0.0);
    m.positions[25] = Vec4(eye, 1.0);           // the eye at the vertex: V = N
    m.positions[33] = Vec4(1.0, 2.0, 3.0, 1.0); // the point light at the vertex
    m.colors[40] = Vec3(0.0);                   // kd = 0: no diffuse term
    m.colors[41] = Vec3(0.0, 0.0, 0.0);
    m.colors[42] = Vec3(1e-300, 0.0, 0.0); // kd ≠ 0 that float rounds to 0: a diffuse term
    m.normals[11] = Vec3(1e300, 0.0, 1.0); // finite, but not in float
    // L = −V for the directional light at vertex 50 (Blinn's H = 0).
    const Vec3 p50(0.25, 0.5, -0.75);
    m.positions[50] = Vec4(p50, 1.0);
    LightSet lights;
    lights.ambient = Vec3(0.1, 0.15, 0.2);
    Light point;
    point.position = Vec3(1.0, 2.0, 3.0);
    point.intensity = Vec3(1.9, 0.8, 1.6); // bright enough that some colours exceed 1
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = glm::normalize(eye - p50); // shines along V: L = −V at vertex 50
    sun.intensity = Vec3(0.5, 0.6, 0.7);
    lights.lights = {point, sun};
    for (const double q : {32.0, 0.0, 7.5})
        for (const ReflectionModel model : {ReflectionModel::Blinn, ReflectionModel::Phong})
            for (const bool vertexKd : {true, false})
                for (const auto& [clamp, mark] :
                     {std::pair{true, false}, std::pair{false, false}, std::pair{true, true}}) {
                    Mesh in = m;
                    in.materials = {
                        Material{Vec3(0.2, 0.3, 0.1), Vec3(0.7, 0.0, 0.4), Vec3(0.5, 0.4, 0.3), q}};
                    if (!vertexKd)
                        in.colors.clear();
                    LightingCounters c, expected;
                    const Mesh out = shadeMesh(in, lights, eye, ShadingMode::Gouraud, model, clamp,
                                               mark, Precision::Float32, c, 2);
                    ASSERT_EQ(out.colors.size(), n);
                    for (size_t v = 0; v < n; ++v) {
                        Material material = in.materials[0];
                        if (vertexKd)
                            material.kd = in.colors[v];
                        const Vec3 lit =
                            evaluateLighting(material, lights, Vec3(in.positions[v]), in.normals[v],
                                             eye, model, Precision::Float32, &expected);
                        bool over = false;
                        const Vec3 clamped = clampColor(lit, &over);
                        expected.overflows += over ? 1 : 0;
                        const Vec3 want = over && mark ? kOverflowColor : clamp ? clamped : lit;
                        for (int k = 0; k < 3; ++k)
                            EXPECT_EQ(std::memcmp(&out.colors[v][k], &want[k], sizeof(double)), 0)
                                << "vertex " << v << " channel " << k << ": " << out.colors[v][k]
                                << " vs " << want[k] << " (q " << q << ", model " << int(model)
                                << ", vertex kd " << vertexKd << ", clamp " << clamp << ", mark "
                                << mark << ")";
                    }
                    EXPECT_EQ(c.evaluations, expected.evaluations);
                    EXPECT_EQ(c.diffuseTerms, expected.diffuseTerms);
                    EXPECT_EQ(c.specularTerms, expected.specularTerms);
                    EXPECT_EQ(c.overflows, expected.overflows);
                    EXPECT_GT(expected.overflows, 0u) << "no lit colour exceeds 1: the clamp and "
                                                         "the overflow mark go untested";
                }
}

TEST(ShadeMesh, VertexColoursActAsKd) {
    Mesh m = worldGrid();
    m.colors.assign(m.vertexCount(), Vec3(1.0, 0.0, 0.5));
    m.materials = {Material{Vec3(0.0), Vec3(0.1), Vec3(0.0), 1.0}};
    const LightSet lights = oneDirectional(Vec3(0, 0, 1));
    LightingCounters c;
    Mesh g = shadeMesh(m, lights, kEye, ShadingMode::Gouraud, ReflectionModel::Phong, true, false,
                       Precision::Float64, c);
    for (const Vec3& col : g.colors)
        EXPECT_EQ(col, Vec3(1.0, 0.0, 0.5));
    m.colors[0] = Vec3(0.0, 1.0, 0.5); // face 0 averages (0,1,.5), (1,0,.5), (1,0,.5)
    Mesh f = shadeMesh(m, lights, kEye, ShadingMode::Flat, ReflectionModel::Phong, true, false,
                       Precision::Float64, c);
    expectVecNear(f.faceColors[0], Vec3(2.0 / 3.0, 1.0 / 3.0, 0.5), 1e-15);
}

TEST(ShadeMesh, ClampAndMarkOverflow) {
    Mesh m = worldGrid();
    m.materials = {Material{Vec3(0.0), Vec3(1.0), Vec3(1.0), 1.0}};
    const LightSet lights = oneDirectional(Vec3(0, 0, 1), Vec3(1.0)); // kd + ks = 2
    LightingCounters c;
    Mesh clamped = shadeMesh(m, lights, Vec3(0, 0, 100), ShadingMode::Gouraud,
                             ReflectionModel::Phong, true, false, Precision::Float64, c);
    Mesh raw = shadeMesh(m, lights, Vec3(0, 0, 100), ShadingMode::Gouraud, ReflectionModel::Phong,
                         false, false, Precision::Float64, c);
    Mesh marked = shadeMesh(m, lights, Vec3(0, 0, 100), ShadingMode::Gouraud,
                            ReflectionModel::Phong, true, true, Precision::Float64, c);
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        EXPECT_EQ(clamped.colors[v], Vec3(1.0));
        EXPECT_GT(raw.colors[v].x, 1.9);
        EXPECT_EQ(marked.colors[v], kOverflowColor);
    }
    EXPECT_EQ(c.overflows, 3 * m.vertexCount());
}

TEST(ShadeMesh, PhongDefersToPixels) {
    Mesh sphere = makeIcosphere(1, 1.0);
    sphere.space = Space::World;
    const LightSet lights = oneDirectional(Vec3(0, 1, 0), Vec3(0.8), Vec3(0.1));
    LightingCounters c;
    Mesh out = shadeMesh(sphere, lights, kEye, ShadingMode::Phong, ReflectionModel::Phong, true,
                         true, Precision::Float32, c);
    EXPECT_EQ(out.shading, ShadingMode::Phong);
    EXPECT_EQ(c.evaluations, 0u);
    ASSERT_EQ(out.shadePositions.size(), sphere.vertexCount());
    ASSERT_EQ(out.shadeNormals.size(), sphere.vertexCount());
    ASSERT_NE(out.pixelLighting, nullptr);
    EXPECT_EQ(out.pixelLighting->eye, kEye);
    EXPECT_TRUE(out.pixelLighting->markOverflow);
    EXPECT_EQ(out.pixelLighting->precision, Precision::Float32);
    // A pixel with an interpolated (short) normal is lit as with the unit normal.
    PixelLighting pl = *out.pixelLighting;
    pl.markOverflow = false;
    pl.precision = Precision::Float64;
    const Vec3 p(0.1, 0.9, 0.2), n(0.05, 0.45, 0.1);
    bool overflowed = true;
    const Vec3 pixel = shadePixel(pl, sphere.materials[0], p, n, &overflowed);
    EXPECT_EQ(pixel,
              clampColor(evaluateLighting(sphere.materials[0], lights, p, glm::normalize(n), kEye,
                                          ReflectionModel::Phong, Precision::Float64)));
    EXPECT_FALSE(overflowed);
    // Overflow at the highlight: marked as the options say.
    pl.markOverflow = true;
    pl.lights.lights[0].intensity = Vec3(1.5); // diffuse 1.5 > 1
    const Material shiny{Vec3(0.0), Vec3(1.0), Vec3(1.0), 1.0};
    EXPECT_EQ(shadePixel(pl, shiny, Vec3(0, 1, 0), Vec3(0, 1, 0), &overflowed), kOverflowColor);
    EXPECT_TRUE(overflowed);
}

TEST(ShadeMesh, NoLightsNeedsNoNormals) {
    Mesh m = worldGrid();
    LightSet ambient;
    ambient.ambient = Vec3(0.5);
    LightingCounters c;
    Mesh out = shadeMesh(m, ambient, kEye, ShadingMode::Flat, ReflectionModel::Phong, true, false,
                         Precision::Float64, c);
    EXPECT_TRUE(out.faceNormals.empty());
    for (const Vec3& col : out.faceColors)
        EXPECT_EQ(col, 0.5 * m.materials[0].ka);
}

TEST(ShadeMesh, Errors) {
    Mesh m = makeCube(1.0); // object space
    LightingCounters c;
    EXPECT_THROW(shadeMesh(m, LightSet{}, kEye, ShadingMode::Flat, ReflectionModel::Phong, true,
                           false, Precision::Float64, c),
                 InputError);
    m.space = Space::World;
    EXPECT_THROW(shadeMesh(m, LightSet{}, Vec3(NAN), ShadingMode::Flat, ReflectionModel::Phong,
                           true, false, Precision::Float64, c),
                 InputError);
}

} // namespace
} // namespace rf
