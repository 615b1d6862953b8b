// mesh@screen → framebuffer: object-precision visibility by a BSP tree built in screen space
// (x px, y px, depth). The projective map keeps planes planar and puts the viewer at
// depth → −∞, so for every node the viewer is on the near side (depth below the plane):
// drawing back subtree, node, front subtree paints far to near exactly, cycles included.
#pragma once

#include "core/Values.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"
#include "core/visibility/OrderedDraw.h"
#include "core/visibility/ScreenTriangles.h"

#include <cstdint>
#include <vector>

namespace rf {

/// A piece of a source triangle left by splitting: its screen vertices and, per vertex, the
/// perspective-correct weights of the source face's vertices 0, 1, 2 there. The piece covers
/// the pixels of the source triangle's rasterization that its half-planes keep (the split
/// lines and fan diagonals that cut it out), so pieces of one triangle partition its pixels
/// exactly: splitting opens no cracks even though split vertices do not sit on the
/// subpixel grid.
struct BspPiece {
    uint32_t face = 0;
    Vec4 v[3];
    Vec3 bary[3];
    uint32_t clipBegin = 0;
    uint32_t clipCount = 0;
};

/// A node: the plane of the triangle that split its subtree, the pieces lying in that plane
/// (nodePieces[firstPiece .. firstPiece + pieceCount)), and the subtrees nearer (front,
/// depth below the plane) and farther (back); −1 for none.
struct BspNode {
    DepthPlane plane;
    int32_t front = -1;
    int32_t back = -1;
    uint32_t firstPiece = 0;
    uint32_t pieceCount = 0;
};

struct BspTree {
    std::vector<BspNode> nodes;
    std::vector<BspPiece> pieces;
    std::vector<uint32_t> nodePieces;
    std::vector<HalfPlane> halfPlanes;
    int32_t root = -1;
    uint64_t splits = 0;   ///< pieces cut in two by a plane
    uint64_t maxDepth = 0; ///< nodes on the longest root-to-leaf path
    /// Piece indices far to near (back subtree, node, front subtree from the root).
    std::vector<uint32_t> backToFront() const;
};

/// Builds the tree over `faces` of `screenMesh` (each with a non-zero screen area in double),
/// splitting by the plane of the first piece of each list. A vertex within a relative 1e-10
/// of a plane counts as on it. A split point at screen-space parameter t along edge v0→v1
/// gets 1/w = (1 − t)/w0 + t/w1 and attribute weights interpolated at the camera-space
/// parameter t' = (t/w1) / ((1 − t)/w0 + t/w1). Iterative: deep trees (a convex mesh gives a
/// chain, O(n²) work) do not overflow the stack.
BspTree buildBsp(const Mesh& screenMesh, const std::vector<uint32_t>& faces);

/// The pieces of `tree` as a screen-space mesh: three vertices per piece, per-vertex arrays
/// (normals, colours, shade positions and normals) interpolated with the pieces' weights,
/// per-face arrays copied from the source face, faceIds = the source triangle's id.
Mesh bspSplitMesh(const Mesh& screenMesh, const BspTree& tree);

/// @brief Defaults: 8 subpixel bits, perspective-correct, no culling, one thread.
struct BspSettings {
    RasterSettings raster;
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    int threads = 1; ///< ≥ 1; 0 = one per hardware thread
};

/// What renderBsp did. Every triangle is in exactly one of culled, degenerate, offscreen,
/// inTree.
struct BspCounters {
    uint64_t trianglesIn = 0;
    uint64_t culled = 0;
    uint64_t degenerate = 0; ///< zero area after snapping, or in double
    uint64_t offscreen = 0;
    uint64_t inTree = 0;
    uint64_t nodes = 0;
    uint64_t splits = 0;
    uint64_t pieces = 0; ///< pieces in the tree (inTree + splits)
    uint64_t drawn = 0;  ///< pieces drawn (bounding box inside the framebuffer)
    uint64_t maxDepth = 0;
    uint64_t fragments = 0;
    uint64_t depthClipped = 0; ///< fragments with depth outside [0,1] (dropped)
    uint64_t overdraw = 0;
};

/// Builds the tree over the drawable triangles and paints its pieces back to front with the
/// shared kernel and no depth test; each piece is drawn as its source triangle restricted to
/// the piece's half-planes, so depth and weights are those of the source triangle. Output is
/// the same bytes for every thread count. Throws InputError as renderZBuffer does.
void renderBsp(const Mesh& screenMesh, Framebuffer& fb, const BspSettings& settings,
               const FragmentShader& shade, BspCounters& counters);

} // namespace rf
