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
#include <functional>
#include <string>
#include <vector>

namespace rf {

/// A piece of a source triangle left by splitting: its screen vertices and, per vertex, the
/// perspective-correct weights of the source face's vertices 0, 1, 2 there. The piece covers
/// the pixels of the source triangle's rasterization that its half-planes keep (the split
/// lines and fan diagonals that cut it out), so pieces of one triangle partition its pixels
/// exactly: splitting opens no cracks even though split vertices do not sit on the
/// subpixel grid. Those half-planes are BspTree::halfPlanes[clipBegin .. clipBegin + clipCount)
/// for the pieces in a node (BspTree::nodePieces); a piece that was cut again has none (0, 0).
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
    uint64_t splits = 0;     ///< pieces cut in two by a plane
    uint64_t maxDepth = 0;   ///< nodes on the longest root-to-leaf path
    uint64_t planeTests = 0; ///< pieces classified against a node's plane: the build's work
    /// Piece indices far to near (back subtree, node, front subtree from the root).
    std::vector<uint32_t> backToFront() const;
};

/// How buildBsp picks the plane that splits a list.
enum class BspSplitter {
    First,     ///< the plane of the list's first piece (mesh order): the textbook choice
    FewestCuts ///< of kBspCandidates pieces spread over the list (the first among them), the
               ///< plane that cuts the fewest of kBspSample pieces spread over it (ties: the
               ///< earlier; so a list none of them cuts, as a convex mesh's, gets its first
               ///< piece's plane)
};
template <> struct ChoiceNames<BspSplitter> {
    static constexpr std::array<std::pair<BspSplitter, std::string_view>, 2> values{
        {{BspSplitter::First, "first"}, {BspSplitter::FewestCuts, "fewest_cuts"}}};
};

/// Pieces of a list whose planes BspSplitter::FewestCuts tries, and pieces it counts their
/// cuts on.
constexpr size_t kBspCandidates = 8;
constexpr size_t kBspSample = 64;

/// Builds the tree over `faces` of `screenMesh` (each with a non-zero screen area in double),
/// splitting each list by the plane `splitter` picks. A vertex
/// within a relative 1e-10 of a plane counts as on it. A split point at screen-space parameter t
/// along edge v0→v1 gets 1/w = (1 − t)/w0 + t/w1 and attribute weights interpolated at the
/// camera-space parameter t' = (t/w1) / ((1 − t)/w0 + t/w1). Iterative: deep trees (a convex mesh
/// gives a chain, O(n²) work) do not overflow the stack.
BspTree buildBsp(const Mesh& screenMesh, const std::vector<uint32_t>& faces,
                 BspSplitter splitter = BspSplitter::First);

/// The pieces of `tree` as a screen-space mesh: three vertices per piece, per-vertex arrays
/// (normals, colours, shade positions and normals) interpolated with the pieces' weights,
/// per-face arrays copied from the source face, faceIds = the source triangle's id.
Mesh bspSplitMesh(const Mesh& screenMesh, const BspTree& tree);

/// The work buildBsp would do over `faces`, known before building it.
struct BspEstimate {
    bool sampled = false;  ///< false: too few faces to be worth estimating (all counts 0)
    double planeTests = 0; ///< BspTree::planeTests
    double nodes = 0;
    double seconds = 0;  ///< kBspSecondsPerPlaneTest · planeTests + kBspSecondsPerNode · nodes
    double exponent = 0; ///< α of planeTests ∝ n^α: 2 for a convex mesh (a chain), ≈ 1 to 1.3
                         ///< for scattered triangles
};

/// Faces from which estimateBsp samples (fewer: not estimated; the build is under a second).
constexpr size_t kBspEstimateFrom = 8192;

/// Estimates buildBsp over `faces` from two builds over evenly spaced subsets of m = 512 and
/// 4m faces: planeTests(n) ≈ W(4m) · (n / 4m)^α with α = log₄(W(4m) / W(m)) clamped to [1, 3],
/// nodes alike. A subset of a convex mesh is convex, so its tree is a chain too and α = 2 is
/// measured, not assumed. Costs about 2.2·10⁶ plane tests at most (chains over 512 and 2048
/// faces: 35 ms).
BspEstimate estimateBsp(const Mesh& screenMesh, const std::vector<uint32_t>& faces,
                        BspSplitter splitter = BspSplitter::First);

/// Wall-clock time per plane test and per node of buildBsp: the chain of a level-6 icosphere
/// (15 ns a test) and random soups of 10k to 1M triangles (4 to 8 µs a node, cutting and
/// sorting pieces), bench/ScaleBench.cpp, 2026-12-23, a 2-core AMD EPYC VM shared with other
/// work (CPU time is about 2/3 of these). The cost model of estimateBsp's seconds.
constexpr double kBspSecondsPerPlaneTest = 15e-9;
constexpr double kBspSecondsPerNode = 8e-6;

/// @brief Defaults: 8 subpixel bits, perspective-correct, no culling, the first piece's plane,
/// one thread; refuses a
/// tree estimated at more than 60 s and warns above 10 s.
struct BspSettings {
    RasterSettings raster;
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    BspSplitter splitter = BspSplitter::First;
    int threads = 1; ///< ≥ 1; 0 = one per hardware thread
    /// Refuse (InputError) when estimateBsp's seconds exceed this; 0: no limit.
    double maxSeconds = 60.0;
    /// Call `warn` when they exceed this (and the build goes ahead); 0: never.
    double warnSeconds = 10.0;
    std::function<void(const std::string&)> warn;
};

/// How long the parts of renderBsp took.
struct BspTimes {
    double buildMs = 0.0; ///< triangle set-up, estimate and tree
    double drawMs = 0.0;  ///< back-to-front walk and painting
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
    uint64_t planeTests = 0;
    double estimatedPlaneTests = 0; ///< estimateBsp's, 0 when not estimated (few faces)
    double estimatedNodes = 0;
    double estimatedSeconds = 0;
    uint64_t fragments = 0;
    uint64_t depthClipped = 0; ///< fragments with depth outside [0,1] (dropped)
    uint64_t overdraw = 0;
};

/// Builds the tree over the drawable triangles and paints its pieces back to front with the
/// shared kernel and no depth test; each piece is drawn as its source triangle restricted to
/// the piece's half-planes, so depth and weights are those of the source triangle. Output is
/// the same bytes for every thread count. Throws InputError as renderZBuffer does, and before
/// building when estimateBsp's seconds exceed settings.maxSeconds (the message gives the
/// estimate and the param that overrides it).
void renderBsp(const Mesh& screenMesh, Framebuffer& fb, const BspSettings& settings,
               const FragmentShader& shade, BspCounters& counters, BspTimes* times = nullptr);

/// The sentence renderBsp warns or refuses with: "a BSP tree over N triangles would take about
/// S s (W plane tests and M nodes at 15 ns and 8 µs each; plane tests grow as n^α here…)".
std::string bspEstimateText(size_t faces, const BspEstimate& estimate);

} // namespace rf
