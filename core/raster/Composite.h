// framebuffer × framebuffer → framebuffer: sort-last depth composite of two renders of
// consecutive triangle ranges of one mesh, and the binary-swap schedule that spreads it.
#pragma once

#include "core/Values.h"
#include "core/raster/DepthFormat.h"

#include <cstddef>
#include <cstdint>
#include <memory>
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

/// Bytes that grow without being zeroed and keep their storage for reuse: what a composite
/// packs into or receives into is written before it is read, so neither the fill nor the
/// reallocation of a std::vector is paid for, and a buffer reused round after round touches
/// its pages once. Storage of 2 MB or more is asked for on 2 MB pages (adviseHugePages).
/// @brief Defaults: empty, no storage.
class CompositeBuffer {
public:
    /// Storage for `n` bytes without changing the size (kept contents up to the size).
    void reserve(size_t n);
    /// Sets the size to `n` bytes, aligned for double; the contents are unspecified (kept up to
    /// the old size while the storage suffices, otherwise lost).
    std::span<std::byte> resize(size_t n);
    std::byte* data() { return data_.get(); }
    const std::byte* data() const { return data_.get(); }
    size_t size() const { return size_; }
    std::span<const std::byte> bytes() const { return {data_.get(), size_}; }

private:
    struct Free {
        void operator()(std::byte* p) const;
    };
    std::unique_ptr<std::byte[], Free> data_;
    size_t size_ = 0, capacity_ = 0;
};

/// Asks the system to back the whole 2 MB pages inside [p, p + bytes) with 2 MB pages (Linux:
/// madvise MADV_HUGEPAGE; elsewhere, or where refused, nothing changes). Call it before the
/// memory is first written: each first write to a 4 KB page faults, and a fault per 2 MB costs
/// a small fraction of 512 of them.
void adviseHugePages(void* p, size_t bytes);

/// A copy of `fb` whose planes were advised onto 2 MB pages before being written: the copy a
/// composite makes of a piece it must not change.
Framebuffer copyOnHugePages(const Framebuffer& fb);

/// The pixels a piece covers (primId ≥ 0), packed to travel without the ones it does not: a
/// coverage mask of ⌈n/64⌉ 64-bit words for the n pixels of a run (bit i % 64 of word i / 64 set
/// when pixel i is covered), then the c covered pixels' planes in pixel order, as packPixels
/// lays them out: 8·⌈n/64⌉ + c·compositeBytesPerPixel bytes. A pixel a piece does not cover
/// never changes what it is composited with, so the receiver composites the covered ones only.
size_t coveredBytes(const CompositeRule& rule, size_t pixels, size_t covered);
/// How many of `primId` are covered (≥ 0).
size_t countCovered(std::span<const int32_t> primId);
/// The covered pixels of `planes` into `out` (resized to coveredBytes); returns their count.
/// Throws InputError when the planes differ in length or hitInvW is missing for RayNearest.
size_t packCovered(const CompositeRule& rule, ConstPixelPlanes planes, CompositeBuffer& out);
/// A view of what packCovered packed for a run of `pixels` pixels: the mask and the covered
/// pixels' planes (each `covered` long).
struct CoveredPixels {
    size_t pixels = 0, covered = 0;
    std::span<const uint64_t> mask;
    ConstPixelPlanes planes;
};
/// Checks `bytes` (aligned for double, alive while the view is used) against the layout: the
/// size matches the mask's count of covered pixels and no bit is set past `pixels`; throws
/// InputError otherwise.
CoveredPixels coveredPlanes(const CompositeRule& rule, std::span<const std::byte> bytes,
                            size_t pixels);
/// compositePixels(rule, mine, other, otherIsLater) for a packed `other`: the same bytes, at
/// the cost of the pixels it covers. Throws InputError when the lengths differ.
void compositeCovered(const CompositeRule& rule, PixelPlanes mine, const CoveredPixels& other,
                      bool otherIsLater);
/// Copies the covered pixels of `from` into `into` (the same length), leaving the others.
void unpackCovered(const CompositeRule& rule, const CoveredPixels& from, PixelPlanes into);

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
