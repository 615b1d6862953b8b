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
/// The grid and the soup can also make share `part` of `parts` of themselves alone (a rank's in
/// a sort-last run): the faces faceShare gives, with the halo Mesh::Share describes, the same
/// doubles as the whole mesh's, and marked a share; `parts` 1 is the whole mesh.

/// Axis-aligned cube centred at the origin with edge `size`: 8 shared corners, 12 triangles,
/// no normals (geometry.normals computes them: averaged corner normals, or face normals).
/// With `texcoords`, each face has 4 corners of its own (24 vertices) with (u, v) (0, 0),
/// (1, 0), (1, 1), (0, 1) counter-clockwise from its first corner.
Mesh makeCube(double size, bool texcoords = false);

/// Icosahedron subdivided `level` times (0..8; each level splits a triangle into 4 and pushes
/// the new vertices onto the sphere), radius `radius`: 10·4^level + 2 vertices,
/// 20·4^level triangles. Vertex normals are the exact sphere normals p/|p|.
/// With `texcoords`, (u, v) as addSphereTexcoords gives them.
Mesh makeIcosphere(int level, double radius, bool texcoords = false);

/// Equirectangular texture coordinates of a mesh around the origin from its vertex normals d
/// (unit, the directions from the centre): u = 0.5 + atan2(d.x, d.z)/2π, v = 0.5 +
/// asin(d.y)/π (v = 1 at the north pole +y). Per triangle, u runs continuously: its
/// longitudes are continued from the one that makes the shortest arc through them, so a
/// vertex on the seam (d.x = 0, d.z < 0) is u = 0 in triangles on one side and u = 1 on the
/// other, and a triangle across the seam has u past 1 (repeat wrap takes it back); a pole
/// vertex (d.x = d.z = 0) takes the mean u of the triangle's other vertices. A vertex that
/// needs another u gets a copy at the same position, after the original vertices; triangles
/// keep their order and winding. Throws InputError without vertex normals.
void addSphereTexcoords(Mesh& mesh);

/// n × n quads in the plane z = 0, centred at the origin, side `size`: (n+1)² vertices,
/// 2n² triangles, normals +z. n in 1..2048.
/// With `texcoords`, vertex (i, j) has (u, v) = (i/n, j/n).
Mesh makeGrid(int n, double size, bool texcoords = false, int parts = 1, int part = 0);

/// Torus around the z axis: tube centre circle of radius R in the plane z = 0, tube radius r
/// (0 < r < R), `segmentsU` steps around z, `segmentsV` steps around the tube (3..4096 each).
/// Vertex normals are the exact torus normals.
/// With `texcoords`, (u, v) = (i/segmentsU, j/segmentsV) and the seams u = 1 and v = 1 get
/// vertices of their own at the same positions (bit for bit) as u = 0 and v = 0:
/// (segmentsU + 1)(segmentsV + 1) vertices.
Mesh makeTorus(double R, double r, int segmentsU, int segmentsV, bool texcoords = false);

/// `count` independent triangles (1..4 000 000, 3 vertices each) whose corners are uniform in
/// the cube [−extent, extent]³, drawn from splitmix64(seed) so the soup is bit-identical on
/// every platform. No normals; the winding is whatever the draw gives (a soup has no outside).
Mesh makeTriangleSoup(uint64_t count, uint64_t seed, double extent, int parts = 1, int part = 0);

/// What splitmix64's state advances by per draw.
constexpr uint64_t kSplitMix64Step = 0x9E3779B97F4A7C15ULL;

/// splitmix64 (Steele, Lea, Flood 2014): the generator of makeTriangleSoup, exposed for tests.
struct SplitMix64 {
    uint64_t state;
    explicit SplitMix64(uint64_t seed) : state(seed) {}
    uint64_t next() {
        uint64_t z = (state += kSplitMix64Step);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, 1): the top 53 bits as a double (exact, no rounding).
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }
};

} // namespace rf
