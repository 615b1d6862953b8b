// → mesh@object: procedural shapes (cube, icosphere, grid, torus, triangle soup).
#pragma once

#include "core/Values.h"

#include <cstdint>

namespace rf {

/// Limits of the generators; beyond them the mesh would not fit a sane memory budget.
constexpr int kMaxIcosphereLevel = 8;   ///< 20·4^8 = 1 310 720 triangles
constexpr int kMaxGridCells = 2048;     ///< 2·2048² triangles
constexpr int kMaxTorusSegments = 4096; ///< per direction
constexpr uint64_t kMaxSoupTriangles = 4'000'000;

/// Every generator returns a Mesh in Space::Object with w = 1, faceIds 0..n−1 and triangles
/// counter-clockwise seen from outside (from +z for the grid), and marked so
/// (Mesh::markOrientedOutward, not the soup), so geometry.normals does not walk them again.
/// Sizes must be finite and > 0; anything out of range throws InputError naming the parameter.

/// Axis-aligned cube centred at the origin with edge `size`: 8 shared corners, 12 triangles,
/// no normals (geometry.normals computes them: averaged corner normals, or face normals).
Mesh makeCube(double size);

/// Icosahedron subdivided `level` times (0..8; each level splits a triangle into 4 and pushes
/// the new vertices onto the sphere), radius `radius`: 10·4^level + 2 vertices,
/// 20·4^level triangles. Vertex normals are the exact sphere normals p/|p|.
Mesh makeIcosphere(int level, double radius);

/// n × n quads in the plane z = 0, centred at the origin, side `size`: (n+1)² vertices,
/// 2n² triangles, normals +z. n in 1..2048.
Mesh makeGrid(int n, double size);

/// Torus around the z axis: tube centre circle of radius R in the plane z = 0, tube radius r
/// (0 < r < R), `segmentsU` steps around z, `segmentsV` steps around the tube (3..4096 each).
/// Vertex normals are the exact torus normals.
Mesh makeTorus(double R, double r, int segmentsU, int segmentsV);

/// `count` independent triangles (1..4 000 000, 3 vertices each) whose corners are uniform in
/// the cube [−extent, extent]³, drawn from splitmix64(seed) so the soup is bit-identical on
/// every platform. No normals; the winding is whatever the draw gives (a soup has no outside).
Mesh makeTriangleSoup(uint64_t count, uint64_t seed, double extent);

/// splitmix64 (Steele, Lea, Flood 2014): the generator of makeTriangleSoup, exposed for tests.
struct SplitMix64 {
    uint64_t state;
    explicit SplitMix64(uint64_t seed) : state(seed) {}
    uint64_t next() {
        uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1): the top 53 bits as a double (exact, no rounding).
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }
};

} // namespace rf
