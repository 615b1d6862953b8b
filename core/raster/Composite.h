// framebuffer × framebuffer → framebuffer: sort-last depth composite of two renders of
// consecutive triangle ranges of one mesh, and the binary-swap schedule that spreads it.
#pragma once

#include "core/Values.h"
#include "core/raster/DepthFormat.h"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rf {

/// How the visibility stage that drew both pieces picks a pixel's fragment, so the composite
/// picks the same one.
/// @brief Defaults: the z-buffer's `less` with depth writes on.
struct CompositeRule {
    enum class Kind {
        /// visibility.zbuffer: fragments in mesh order, each kept when compare(its depth, the
        /// stored depth) holds (in depth terms: less = nearer), the stored depth updated.
        DepthTest,
        /// visibility.raycast: the nearest hit, larger 1/w first, then smaller depth, then
        /// the earlier triangle.
        RayNearest,
    };
    Kind kind = Kind::DepthTest;
    DepthCompare compare = DepthCompare::Less;
    bool depthWrite = true;
};

/// Why two pieces drawn with `rule` cannot be composited into what one pass over the whole
/// mesh gives, or "" when they can. Only `notequal` with depth writes fails: whether a later
/// fragment passes depends on the exact depth stored before it, not on an order of depths.
std::string whyNotCompositable(const CompositeRule& rule);

/// One piece's planes over a run of pixels, all the same length (hitInvW only for
/// RayNearest).
struct PixelPlanes {
    std::span<Vec3f> color;
    std::span<double> depth;
    std::span<int32_t> primId;
    std::span<uint8_t> overflow;
    std::span<double> hitInvW;
};
struct ConstPixelPlanes {
    std::span<const Vec3f> color;
    std::span<const double> depth;
    std::span<const int32_t> primId;
    std::span<const uint8_t> overflow;
    std::span<const double> hitInvW;
};

/// The planes of pixels [begin, end) of `fb`.
PixelPlanes planesOf(Framebuffer& fb, size_t begin, size_t end);
ConstPixelPlanes planesOf(const Framebuffer& fb, size_t begin, size_t end);

/// Merges `other` into `mine`, pixel by pixel. Both were drawn from the same cleared
/// framebuffer, each from a run of consecutive triangles of one mesh; `otherIsLater` says
/// whether other's triangles come after mine's in the mesh. A pixel no triangle of a piece
/// covers has primId −1. The later piece L wins a pixel over the earlier piece E when L covers
/// it and
///  - DepthTest with depth writes: E does not cover it, or compare(depth_L, depth_E) holds
///    (less and greater keep the earlier of equal depths, lequal, gequal, equal and always the
///    later one, as one pass in mesh order does: the pass keeps the first fragment of the
///    pieces' minimum, or the last for the non-strict compares);
///  - DepthTest without depth writes: always (every fragment is tested against the cleared
///    depth, so the last passing one stays);
///  - RayNearest: E does not cover it, or 1/w_L > 1/w_E, or equal 1/w and depth_L < depth_E
///    (a complete tie keeps the earlier triangle).
/// Depths compare as stored in fb.depth: decoded from the depth format, 0 near and 1 far for
/// either depth range, so equal stored values are equal depths and the order is the format's.
/// Throws InputError when the planes differ in length or hitInvW is missing for RayNearest.
void compositePixels(const CompositeRule& rule, PixelPlanes mine, ConstPixelPlanes other,
                     bool otherIsLater);

/// Bytes per pixel a piece travels with: colour 12, depth 8, primitive id 4, overflow 1, and
/// 8 more for hitInvW (RayNearest).
size_t compositeBytesPerPixel(const CompositeRule& rule);
/// The planes of pixels [begin, end) of `fb` into `out` (resized to compositeBytesPerPixel ×
/// pixels): depth, hitInvW, colour, primitive id, overflow, each plane contiguous.
void packPixels(const CompositeRule& rule, const Framebuffer& fb, size_t begin, size_t end,
                std::vector<std::byte>& out);
/// A view of planes packed by packPixels for `pixels` pixels; `bytes` must stay alive and be
/// aligned for double (a std::vector<std::byte>'s storage is; InputError otherwise).
ConstPixelPlanes packedPlanes(const CompositeRule& rule, std::span<const std::byte> bytes,
                              size_t pixels);
/// Copies packed planes into pixels [begin, begin + pixels) of `fb` (`bytes` need not be
/// aligned).
void unpackPixels(const CompositeRule& rule, std::span<const std::byte> bytes, size_t pixels,
                  Framebuffer& fb, size_t begin);

/// One rank's part in a binary-swap composite of `ranks` pieces of `pixels` pixels, piece r
/// drawn from the r-th run of consecutive triangles. With P the largest power of two ≤ ranks
/// and E = ranks − P, ranks 2i + 1 (i < E) first send their whole piece to rank 2i (the fold),
/// so the P pieces left are each one run of consecutive ranks, in rank order; then in round
/// k = 0 … log2 P − 1 the pieces v and v xor 2^k (v counts the P ranks left, in order) split
/// their current pixel range in halves, each sending the half the other keeps and compositing
/// the half it receives (the higher v is the later piece). At the end each of the P ranks holds
/// its range composited over all ranks; rank 0 gathers them.
struct CompositeStep {
    int partner = -1;
    size_t sendBegin = 0, sendEnd = 0; ///< the pixels sent (an empty range: none)
    size_t keepBegin = 0, keepEnd = 0; ///< the pixels received and composited into mine
    bool partnerIsLater = false;
};
struct CompositePlan {
    /// The fold: the rank this one sends its whole piece to (then it takes no further part),
    /// or −1.
    int foldTo = -1;
    /// The fold: the rank whose whole piece this one receives first, or −1.
    int foldFrom = -1;
    std::vector<CompositeStep> rounds; ///< the swap rounds, in order
    size_t finalBegin = 0, finalEnd = 0; ///< the pixels this rank holds at the end (gathered)
};
CompositePlan compositePlan(int ranks, int rank, size_t pixels);

} // namespace rf
