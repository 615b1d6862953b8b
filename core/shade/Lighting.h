// mesh@world → mesh@world: the lecture's local illumination
// I = Ia·ka + Σ Ip·[kd(N·L) + ks(R·V)^q] per RGB channel, flat / Gouraud / Phong shading.
#pragma once

#include "core/Values.h"

#include <cstdint>

namespace rf {

/// What the lighting computed, for stats.json.
struct LightingCounters {
    uint64_t evaluations = 0;   ///< calls of the illumination model (points lit)
    uint64_t diffuseTerms = 0;  ///< light × point pairs with N·L > 0 and kd ≠ 0
    uint64_t specularTerms = 0; ///< light × point pairs with N·L > 0 and ks ≠ 0 (a pow each)
    uint64_t overflows = 0;     ///< lit colours with a channel > 1 before clamping
    LightingCounters& operator+=(const LightingCounters& o) {
        evaluations += o.evaluations;
        diffuseTerms += o.diffuseTerms;
        specularTerms += o.specularTerms;
        overflows += o.overflows;
        return *this;
    }
};

/// The colour that markOverflow paints where a channel exceeded 1: magenta.
inline const Vec3 kOverflowColor{1.0, 0.0, 1.0};

/// The mirror direction of the lecture, R = 2N(N·L) − L (N and L unit; R is then unit, in the
/// plane of N and L, with N·R = N·L).
inline Vec3 reflectDirection(const Vec3& N, const Vec3& L) { return 2.0 * N * glm::dot(N, L) - L; }

/// I = Ia·ka + Σ_lights Ip·[kd·(N·L) + ks·s], unclamped, per channel, with all vectors unit:
///  N = normalize(nWorld); L = normalize(light.position − pWorld) for a point light,
///  −normalize(direction) for a directional one; V = normalize(eye − pWorld);
///  Phong: s = (R·V)^q with R = 2N(N·L) − L;  Blinn: s = (N·H)^q with H = normalize(L + V).
/// A light with N·L ≤ 0 contributes nothing (neither diffuse nor specular); R·V ≤ 0 (N·H ≤ 0)
/// gives s = 0, except that q = 0 gives s = 1 for every lit point (x^0 = 1, also for x = 0).
/// Degenerate cases, never NaN: a zero or non-finite normal → ambient only; a point light at
/// the surface point (L undefined) contributes nothing; the eye at the point → V = N;
/// L = −V in Blinn (H undefined) → s = 0. Terms with kd = 0 or ks = 0 are skipped.
/// Float32 evaluates everything in float. Throws InputError when q is negative or not finite.
Vec3 evaluateLighting(const Material& material, const LightSet& lights, const Vec3& pWorld,
                      const Vec3& nWorld, const Vec3& eye, ReflectionModel model,
                      Precision precision, LightingCounters* counters = nullptr);

/// Each channel clamped to [0, 1] (OpenGL: "the color values are clamped to the range [0,1]");
/// *overflowed (when given) is set to whether a channel was > 1. NaN becomes 0.
Vec3 clampColor(const Vec3& color, bool* overflowed = nullptr);

/// Lights a world-space mesh.
/// - Flat: one colour per triangle in faceColors, lit at the centroid with the face normal
///   (faceNormals are computed when missing and kept).
/// - Gouraud: one colour per vertex in colors, lit with the vertex normal (normals computed,
///   area-weighted, when missing and kept).
/// - Phong: nothing is lit here; shadePositions = positions.xyz, shadeNormals = vertex
///   normals (computed when missing) and pixelLighting are set so the rasterizer calls
///   shadePixel per pixel with interpolated values. `colors`, if present, stay the file's
///   colours: a rasterizer then passes the interpolated colour as kd (materialWithKd).
/// - None: the mesh is returned unchanged.
/// Vertex colours from a file (mesh.colors before shading) replace the material's kd: per
/// vertex in Gouraud, their average over the triangle in Flat. With no lights, no normals are
/// computed (ambient only). clamp: colours are clamped to [0, 1]; markOverflow: a colour with a
/// channel > 1 is replaced by kOverflowColor (counted in counters.overflows either way).
/// Per-vertex material = the material of the first triangle that uses the vertex.
/// Throws InputError when the mesh is not in world space or the eye is not finite.
/// The output shares with `world` every array the mode does not compute (Phong shares the
/// normals as shadeNormals). Faces or vertices are lit on `threads` workers (0 = every core),
/// with the same bytes and counters for every count.
Mesh shadeMesh(const Mesh& world, const LightSet& lights, const Vec3& eye, ShadingMode mode,
               ReflectionModel model, bool clamp, bool markOverflow, Precision precision,
               LightingCounters& counters, int threads = 1);

/// Per-pixel (Phong shading) lighting: renormalizes the interpolated nWorld and evaluates the
/// model with the options in `pixel`, then clamps and marks overflow as pixel.clamp and
/// pixel.markOverflow say. *overflowed (when given) tells whether a channel exceeded 1.
Vec3 shadePixel(const PixelLighting& pixel, const Material& material, const Vec3& pWorld,
                const Vec3& nWorld, bool* overflowed = nullptr,
                LightingCounters* counters = nullptr);

/// `material` with kd replaced (vertex colours used as the diffuse coefficient).
inline Material materialWithKd(Material material, const Vec3& kd) {
    material.kd = kd;
    return material;
}

} // namespace rf
