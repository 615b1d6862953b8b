// mesh@screen → framebuffer: the painter's algorithm (depth sort, far to near, no depth test),
// with Newell's tests and the must-draw-before relation to find the pairs it cannot order.
#pragma once

#include "core/Values.h"
#include "core/raster/Triangle.h"
#include "core/raster/ZBuffer.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace rf {

/// The depth of a triangle the sort uses: farthest vertex, nearest vertex or the centroid
/// (mean of the three vertex depths).
enum class PainterKey { Max, Min, Centroid };
const char* painterKeyName(PainterKey key);
std::optional<PainterKey> parsePainterKey(std::string_view name);

/// @brief Defaults: sort by the farthest vertex, 8 subpixel bits, no culling, one thread,
/// overlap analysis on with at most 2·10^7 candidate pairs and 10^8 cycle steps.
struct PainterSettings {
    RasterSettings raster;
    PainterKey key = PainterKey::Max;
    bool cullBackFaces = false;
    Winding frontFace = Winding::CounterClockwise;
    int threads = 1;                    ///< ≥ 1; 0 = one per hardware thread
    bool analyze = true;                ///< find ambiguous pairs and cycles
    uint64_t maxPairTests = 20000000;   ///< candidate pairs examined before the analysis stops
    uint64_t maxCycleSteps = 100000000; ///< adjacency steps of the 3-cycle search
    /// Called before the pair tests when a quarter of the candidate pairs (the share whose
    /// boxes overlap) exceeds maxPairTests, so the analysis will stop at its cap, with a
    /// sentence giving the estimate.
    std::function<void(const std::string&)> warn;
};

/// How two screen triangles must be painted where their projections overlap.
enum class PairOrder {
    Disjoint,     ///< projections do not overlap (touching along an edge counts as disjoint)
    FirstBehind,  ///< the first is farther wherever they overlap: draw it first
    SecondBehind, ///< the second is farther wherever they overlap
    Coplanar,     ///< same depth over the overlap: either order
    Intersecting, ///< they pierce each other: no order is right (a cycle of two)
};
const char* pairOrderName(PairOrder order);

/// The exact order of two screen triangles (x, y px, depth): clips the first against the
/// second in 2-D (Sutherland–Hodgman) and compares their depth planes at the overlap polygon's
/// vertices, where the depth difference of two planes, affine in x, y, takes its extremes.
/// Triangles with zero screen area are Disjoint from everything.
PairOrder exactPairOrder(const Vec4 p[3], const Vec4 q[3]);

/// Newell's tests for drawing P before Q: (1, 2) x and y extents disjoint, (3) P entirely
/// behind Q's plane, (4) Q entirely in front of P's plane, (5) projections disjoint. True when
/// one of them succeeds.
bool newellAllowsFirst(const Vec4 p[3], const Vec4 q[3]);

/// What renderPainter did. Every triangle is in exactly one of culled, degenerate, offscreen,
/// drawn.
struct PainterCounters {
    uint64_t trianglesIn = 0;
    uint64_t culled = 0;
    uint64_t degenerate = 0;
    uint64_t offscreen = 0;
    uint64_t drawn = 0;
    uint64_t fragments = 0;         ///< covered pixel centres inside the rect
    uint64_t depthClipped = 0;      ///< fragments with depth outside [0,1] (dropped)
    uint64_t overdraw = 0;          ///< fragments written over an already written pixel
    uint64_t pairTests = 0;         ///< candidate pairs whose pixel bounding boxes overlap
    uint64_t overlappingPairs = 0;  ///< pairs whose projections overlap
    uint64_t depthOverlapPairs = 0; ///< of those, pairs whose depth ranges overlap
    /// Screen-overlapping pairs with overlapping depth ranges that Newell's tests 1–5 cannot
    /// separate in either order.
    uint64_t ambiguousPairs = 0;
    uint64_t misorderedPairs = 0; ///< the sort drew the nearer one of a (non-cyclic) pair first
    uint64_t cyclicPairs = 0;     ///< interpenetrating pairs (a 2-cycle of must-draw-before)
    uint64_t cyclicTriples = 0;   ///< 3-cycles of must-draw-before among one-way pairs
    /// Σ over grid cells of k(k − 1)/2 for the k boxes in the cell: the candidate pairs the
    /// analysis would examine at most, known before it examines any.
    uint64_t candidatePairs = 0;
    bool capped = false; ///< the analysis stopped at a work cap; its counts are partial
    uint64_t cyclicOverlaps() const { return cyclicPairs + cyclicTriples; }
};

/// How long the parts of renderPainter took.
struct PainterTimes {
    double sortMs = 0.0;     ///< triangle set-up and the depth sort
    double analysisMs = 0.0; ///< the overlap analysis (0 when off)
    double drawMs = 0.0;     ///< painting
};

/// Sorts the drawable triangles of `screenMesh` by `settings.key`, far to near (ties: higher
/// mesh index first, so the lowest index is painted last and wins as with a `less` z-buffer),
/// and draws them in that order with the shared kernel and no depth test: the depth buffer gets
/// each drawn fragment's depth. Fragments with depth outside [0,1] are dropped as the z-buffer
/// drops them. When settings.analyze, candidate pairs come from a uniform grid over the pixel
/// bounding boxes (each pair examined once, in the cell holding the corner of the boxes'
/// intersection), so the cost is O(n log n + k) for k candidate pairs, capped by maxPairTests.
/// Output is the same bytes for every thread count. Throws InputError as renderZBuffer does.
void renderPainter(const Mesh& screenMesh, Framebuffer& fb, const PainterSettings& settings,
                   const FragmentShader& shade, PainterCounters& counters,
                   PainterTimes* times = nullptr);

} // namespace rf
