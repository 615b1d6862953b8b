#include "core/raster/Composite.h"

#include "core/Error.h"

#include <algorithm>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace rf {

std::string whyNotCompositable(const CompositeRule& rule) {
    if (rule.kind == CompositeRule::Kind::DepthTest && rule.depthWrite &&
        rule.compare == DepthCompare::NotEqual)
        return "the depth test notequal with depth writes keeps a fragment by the exact depth "
               "stored before it, which pieces drawn apart do not know";
    return "";
}

PixelPlanes planesOf(Framebuffer& fb, size_t begin, size_t end) {
    const size_t n = end - begin;
    PixelPlanes p{std::span(fb.color).subspan(begin, n), std::span(fb.depth).subspan(begin, n),
                  std::span(fb.primId).subspan(begin, n),
                  std::span(fb.overflow).subspan(begin, n), {}};
    if (!fb.hitInvW.empty())
        p.hitInvW = std::span(fb.hitInvW).subspan(begin, n);
    return p;
}

ConstPixelPlanes planesOf(const Framebuffer& fb, size_t begin, size_t end) {
    const size_t n = end - begin;
    ConstPixelPlanes p{std::span(fb.color).subspan(begin, n),
                       std::span(fb.depth).subspan(begin, n),
                       std::span(fb.primId).subspan(begin, n),
                       std::span(fb.overflow).subspan(begin, n),
                       {}};
    if (!fb.hitInvW.empty())
        p.hitInvW = std::span(fb.hitInvW).subspan(begin, n);
    return p;
}

namespace {

// Whether other's fragment at pixel k (which it covers) replaces mine's at pixel i. The later
// piece L wins when E does not cover the pixel, or by the rule's order (see compositePixels).
template <bool Ray>
inline bool otherWins(const CompositeRule& rule, const PixelPlanes& mine, size_t i,
                      const ConstPixelPlanes& other, size_t k, bool otherIsLater) {
    if (mine.primId[i] < 0)
        return true; // the other is the only one that covers it, earlier or later
    const double dL = otherIsLater ? other.depth[k] : mine.depth[i];
    const double dE = otherIsLater ? mine.depth[i] : other.depth[k];
    bool laterWins = false;
    if constexpr (Ray) {
        const double wL = otherIsLater ? other.hitInvW[k] : mine.hitInvW[i];
        const double wE = otherIsLater ? mine.hitInvW[i] : other.hitInvW[k];
        laterWins = wL > wE || (wL == wE && dL < dE);
    } else {
        laterWins = !rule.depthWrite || compareInOrder(rule.compare, dL, dE);
    }
    return laterWins == otherIsLater;
}

inline void copyPixel(const PixelPlanes& mine, size_t i, const ConstPixelPlanes& other, size_t k,
                      bool ray) {
    mine.color[i] = other.color[k];
    mine.depth[i] = other.depth[k];
    mine.primId[i] = other.primId[k];
    mine.overflow[i] = other.overflow[k];
    if (ray)
        mine.hitInvW[i] = other.hitInvW[k];
}

} // namespace

void compositePixels(const CompositeRule& rule, PixelPlanes mine, ConstPixelPlanes other,
                     bool otherIsLater) {
    const size_t n = mine.depth.size();
    const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
    if (mine.color.size() != n || mine.primId.size() != n || mine.overflow.size() != n ||
        other.color.size() != n || other.depth.size() != n || other.primId.size() != n ||
        other.overflow.size() != n || (ray && (mine.hitInvW.size() != n || other.hitInvW.size() != n)))
        throw InputError("composite: the two pieces' planes differ in length" +
                         std::string(ray ? " or lack the ray caster's 1/w" : ""));
    if (!whyNotCompositable(rule).empty())
        throw InputError("composite: " + whyNotCompositable(rule));
    for (size_t i = 0; i < n; ++i) {
        // A pixel the other piece does not cover keeps mine (covered or not).
        if (other.primId[i] < 0)
            continue;
        if (ray ? !otherWins<true>(rule, mine, i, other, i, otherIsLater)
                : !otherWins<false>(rule, mine, i, other, i, otherIsLater))
            continue;
        copyPixel(mine, i, other, i, ray);
    }
}

size_t compositeBytesPerPixel(const CompositeRule& rule) {
    const size_t base = sizeof(Vec3f) + sizeof(double) + sizeof(int32_t) + sizeof(uint8_t);
    return base + (rule.kind == CompositeRule::Kind::RayNearest ? sizeof(double) : 0);
}

namespace {

// Offsets of the planes in a packed run of `n` pixels: depth, hitInvW, colour, id, overflow
// (widest first, so each plane starts aligned for its type).
struct PackedLayout {
    size_t depth, hitInvW, color, primId, overflow, total;
};
PackedLayout layoutOf(const CompositeRule& rule, size_t n) {
    PackedLayout l{};
    l.depth = 0;
    l.hitInvW = n * sizeof(double);
    l.color = l.hitInvW + (rule.kind == CompositeRule::Kind::RayNearest ? n * sizeof(double) : 0);
    l.primId = l.color + n * sizeof(Vec3f);
    l.overflow = l.primId + n * sizeof(int32_t);
    l.total = l.overflow + n;
    return l;
}

template <class T> void copyIn(std::byte* out, const std::vector<T>& from, size_t begin, size_t n) {
    if (n)
        std::memcpy(out, from.data() + begin, n * sizeof(T));
}

} // namespace

void packPixels(const CompositeRule& rule, const Framebuffer& fb, size_t begin, size_t end,
                std::vector<std::byte>& out) {
    const size_t n = end - begin;
    const PackedLayout l = layoutOf(rule, n);
    const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
    if (end > fb.depth.size() || (ray && fb.hitInvW.size() != fb.depth.size()))
        throw InputError("composite: pixels [" + std::to_string(begin) + ", " +
                         std::to_string(end) + ") are not all in the framebuffer" +
                         (ray ? " or it lacks the ray caster's 1/w" : ""));
    out.resize(l.total);
    copyIn(out.data() + l.depth, fb.depth, begin, n);
    if (ray)
        copyIn(out.data() + l.hitInvW, fb.hitInvW, begin, n);
    copyIn(out.data() + l.color, fb.color, begin, n);
    copyIn(out.data() + l.primId, fb.primId, begin, n);
    copyIn(out.data() + l.overflow, fb.overflow, begin, n);
}

ConstPixelPlanes packedPlanes(const CompositeRule& rule, std::span<const std::byte> bytes,
                              size_t pixels) {
    const PackedLayout l = layoutOf(rule, pixels);
    if (bytes.size() != l.total)
        throw InputError("composite: a piece of " + std::to_string(pixels) + " pixels has " +
                         std::to_string(bytes.size()) + " bytes, expected " +
                         std::to_string(l.total));
    const std::byte* b = bytes.data();
    if (reinterpret_cast<uintptr_t>(b) % alignof(double) != 0)
        throw InputError("composite: packed planes must be aligned for double");
    ConstPixelPlanes p;
    p.depth = {reinterpret_cast<const double*>(b + l.depth), pixels};
    if (rule.kind == CompositeRule::Kind::RayNearest)
        p.hitInvW = {reinterpret_cast<const double*>(b + l.hitInvW), pixels};
    p.color = {reinterpret_cast<const Vec3f*>(b + l.color), pixels};
    p.primId = {reinterpret_cast<const int32_t*>(b + l.primId), pixels};
    p.overflow = {reinterpret_cast<const uint8_t*>(b + l.overflow), pixels};
    return p;
}

void unpackPixels(const CompositeRule& rule, std::span<const std::byte> bytes, size_t pixels,
                  Framebuffer& fb, size_t begin) {
    const PackedLayout l = layoutOf(rule, pixels);
    if (bytes.size() != l.total)
        throw InputError("composite: a piece of " + std::to_string(pixels) + " pixels has " +
                         std::to_string(bytes.size()) + " bytes, expected " +
                         std::to_string(l.total));
    if (begin + pixels > fb.depth.size() || fb.color.size() != fb.depth.size() ||
        fb.primId.size() != fb.depth.size() || fb.overflow.size() != fb.depth.size())
        throw InputError("composite: a gathered piece lies outside the framebuffer");
    // memcpy: the bytes need no alignment (pieces sit one after another in a gather).
    auto copyOut = [&](auto& plane, size_t offset) {
        if (pixels)
            std::memcpy(plane.data() + begin, bytes.data() + offset, pixels * sizeof(plane[0]));
    };
    copyOut(fb.depth, l.depth);
    if (rule.kind == CompositeRule::Kind::RayNearest) {
        fb.hitInvW.resize(fb.depth.size(), 0.0);
        copyOut(fb.hitInvW, l.hitInvW);
    }
    copyOut(fb.color, l.color);
    copyOut(fb.primId, l.primId);
    copyOut(fb.overflow, l.overflow);
}

namespace {

constexpr size_t kHugePage = size_t(2) << 20;

template <class T> void copyOnHugePages(const std::vector<T>& from, std::vector<T>& to) {
    to.reserve(from.size());
    adviseHugePages(to.data(), from.size() * sizeof(T));
    to.assign(from.begin(), from.end());
}

} // namespace

void adviseHugePages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t begin =
        (reinterpret_cast<uintptr_t>(p) + kHugePage - 1) / kHugePage * kHugePage;
    const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) / kHugePage * kHugePage;
    if (end > begin)
        ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE); // a hint only
#else
    (void)p, (void)bytes;
#endif
}

Framebuffer copyOnHugePages(const Framebuffer& fb) {
    Framebuffer out;
    out.width = fb.width;
    out.height = fb.height;
    out.gbufferSubpixelBits = fb.gbufferSubpixelBits;
    out.gbufferPerspective = fb.gbufferPerspective;
    copyOnHugePages(fb.color, out.color);
    copyOnHugePages(fb.depth, out.depth);
    copyOnHugePages(fb.primId, out.primId);
    copyOnHugePages(fb.overflow, out.overflow);
    copyOnHugePages(fb.triangle, out.triangle);
    copyOnHugePages(fb.hitInvW, out.hitInvW);
    return out;
}

void CompositeBuffer::Free::operator()(std::byte* p) const { std::free(p); }

void CompositeBuffer::reserve(size_t n) {
    if (n <= capacity_)
        return;
    // Whole 2 MB pages from a 2 MB boundary for large buffers, so every page can be a huge one.
    const bool huge = n >= kHugePage;
    const size_t bytes = huge ? (n + kHugePage - 1) / kHugePage * kHugePage : n;
    void* p = huge ? std::aligned_alloc(kHugePage, bytes) : std::malloc(bytes);
    if (!p)
        throw std::bad_alloc();
    if (huge)
        adviseHugePages(p, bytes);
    if (size_)
        std::memcpy(p, data_.get(), size_);
    data_.reset(static_cast<std::byte*>(p));
    capacity_ = bytes;
}

std::span<std::byte> CompositeBuffer::resize(size_t n) {
    if (n > capacity_) {
        size_ = 0; // the contents need not survive
        reserve(n);
    }
    size_ = n;
    return {data_.get(), n};
}

namespace {

size_t maskWords(size_t pixels) { return (pixels + 63) / 64; }

// f(begin, length) for each maximal run of set bits of `mask`, in order.
template <class F> void forEachRun(std::span<const uint64_t> mask, F&& f) {
    size_t runBegin = 0;
    bool inRun = false;
    for (size_t w = 0; w < mask.size(); ++w) {
        const uint64_t word = mask[w];
        unsigned bit = 0;
        while (bit < 64) {
            // Outside a run look for the next set bit, inside for the next clear one (the
            // zeros shifted in at the top say: not in this word).
            const uint64_t rest = (inRun ? ~word : word) >> bit;
            if (rest == 0)
                break;
            bit += unsigned(std::countr_zero(rest));
            if (inRun)
                f(runBegin, w * 64 + bit - runBegin);
            else
                runBegin = w * 64 + bit;
            inRun = !inRun;
        }
    }
    if (inRun)
        f(runBegin, mask.size() * 64 - runBegin);
}

void checkPlanes(const CompositeRule& rule, const ConstPixelPlanes& p, const char* what) {
    const size_t n = p.depth.size();
    const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
    if (p.color.size() != n || p.primId.size() != n || p.overflow.size() != n ||
        (ray && p.hitInvW.size() != n))
        throw InputError(std::string("composite: ") + what + ": planes of different lengths" +
                         (ray ? " or no ray caster's 1/w" : ""));
}

ConstPixelPlanes constant(const PixelPlanes& p) {
    return {p.color, p.depth, p.primId, p.overflow, p.hitInvW};
}

} // namespace

size_t coveredBytes(const CompositeRule& rule, size_t pixels, size_t covered) {
    return maskWords(pixels) * sizeof(uint64_t) + covered * compositeBytesPerPixel(rule);
}

size_t countCovered(std::span<const int32_t> primId) {
    size_t covered = 0;
    for (const int32_t id : primId)
        covered += id >= 0 ? 1 : 0;
    return covered;
}

size_t packCovered(const CompositeRule& rule, ConstPixelPlanes planes, CompositeBuffer& out) {
    checkPlanes(rule, planes, "packing covered pixels");
    const size_t n = planes.depth.size(), words = maskWords(n);
    const size_t covered = countCovered(planes.primId);
    std::byte* b = out.resize(coveredBytes(rule, n, covered)).data();
    auto* mask = reinterpret_cast<uint64_t*>(b);
    for (size_t w = 0; w < words; ++w) {
        const size_t from = w * 64, to = std::min(n, from + 64);
        uint64_t word = 0;
        for (size_t i = from; i < to; ++i)
            word |= uint64_t(planes.primId[i] >= 0) << (i - from);
        mask[w] = word;
    }
    const PackedLayout l = layoutOf(rule, covered);
    std::byte* p = b + words * sizeof(uint64_t);
    const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
    size_t k = 0;
    auto copyRun = [&](std::byte* to, auto plane, size_t begin, size_t length) {
        std::memcpy(to + k * sizeof(plane[0]), plane.data() + begin, length * sizeof(plane[0]));
    };
    forEachRun({mask, words}, [&](size_t begin, size_t length) {
        copyRun(p + l.depth, planes.depth, begin, length);
        if (ray)
            copyRun(p + l.hitInvW, planes.hitInvW, begin, length);
        copyRun(p + l.color, planes.color, begin, length);
        copyRun(p + l.primId, planes.primId, begin, length);
        copyRun(p + l.overflow, planes.overflow, begin, length);
        k += length;
    });
    return covered;
}

CoveredPixels coveredPlanes(const CompositeRule& rule, std::span<const std::byte> bytes,
                            size_t pixels) {
    const size_t words = maskWords(pixels);
    auto wrong = [&](const std::string& why) {
        return InputError("composite: " + std::to_string(bytes.size()) +
                          " bytes of covered pixels for a run of " + std::to_string(pixels) +
                          " pixels: " + why);
    };
    if (bytes.size() < words * sizeof(uint64_t))
        throw wrong("shorter than the coverage mask");
    if (reinterpret_cast<uintptr_t>(bytes.data()) % alignof(double) != 0)
        throw wrong("not aligned for double");
    CoveredPixels c;
    c.pixels = pixels;
    c.mask = {reinterpret_cast<const uint64_t*>(bytes.data()), words};
    for (const uint64_t word : c.mask)
        c.covered += size_t(std::popcount(word));
    if (pixels % 64 && words && c.mask.back() >> (pixels % 64))
        throw wrong("the mask covers pixels past the run");
    if (bytes.size() != coveredBytes(rule, pixels, c.covered))
        throw wrong("expected " + std::to_string(coveredBytes(rule, pixels, c.covered)) +
                    " for the " + std::to_string(c.covered) + " pixels the mask covers");
    const PackedLayout l = layoutOf(rule, c.covered);
    const std::byte* p = bytes.data() + words * sizeof(uint64_t);
    c.planes.depth = {reinterpret_cast<const double*>(p + l.depth), c.covered};
    if (rule.kind == CompositeRule::Kind::RayNearest)
        c.planes.hitInvW = {reinterpret_cast<const double*>(p + l.hitInvW), c.covered};
    c.planes.color = {reinterpret_cast<const Vec3f*>(p + l.color), c.covered};
    c.planes.primId = {reinterpret_cast<const int32_t*>(p + l.primId), c.covered};
    c.planes.overflow = {reinterpret_cast<const uint8_t*>(p + l.overflow), c.covered};
    return c;
}

void compositeCovered(const CompositeRule& rule, PixelPlanes mine, const CoveredPixels& other,
                      bool otherIsLater) {
    checkPlanes(rule, constant(mine), "compositing covered pixels");
    checkPlanes(rule, other.planes, "compositing covered pixels");
    if (mine.depth.size() != other.pixels || other.planes.depth.size() != other.covered)
        throw InputError("composite: a run of " + std::to_string(mine.depth.size()) +
                         " pixels and covered pixels of a run of " + std::to_string(other.pixels));
    if (!whyNotCompositable(rule).empty())
        throw InputError("composite: " + whyNotCompositable(rule));
    const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
    size_t k = 0;
    auto merge = [&]<bool Ray>(size_t begin, size_t length) {
        for (size_t i = begin; i < begin + length; ++i, ++k)
            if (otherWins<Ray>(rule, mine, i, other.planes, k, otherIsLater))
                copyPixel(mine, i, other.planes, k, Ray);
    };
    forEachRun(other.mask, [&](size_t begin, size_t length) {
        if (ray)
            merge.template operator()<true>(begin, length);
        else
            merge.template operator()<false>(begin, length);
    });
}

void unpackCovered(const CompositeRule& rule, const CoveredPixels& from, PixelPlanes into) {
    checkPlanes(rule, constant(into), "unpacking covered pixels");
    checkPlanes(rule, from.planes, "unpacking covered pixels");
    if (into.depth.size() != from.pixels || from.planes.depth.size() != from.covered)
        throw InputError("composite: covered pixels of a run of " + std::to_string(from.pixels) +
                         " pixels into " + std::to_string(into.depth.size()));
    const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
    size_t k = 0;
    auto copyRun = [&](auto to, auto plane, size_t begin, size_t length) {
        std::memcpy(to.data() + begin, plane.data() + k, length * sizeof(plane[0]));
    };
    forEachRun(from.mask, [&](size_t begin, size_t length) {
        copyRun(into.depth, from.planes.depth, begin, length);
        if (ray)
            copyRun(into.hitInvW, from.planes.hitInvW, begin, length);
        copyRun(into.color, from.planes.color, begin, length);
        copyRun(into.primId, from.planes.primId, begin, length);
        copyRun(into.overflow, from.planes.overflow, begin, length);
        k += length;
    });
}

CompositePlan compositePlan(int ranks, int rank, size_t pixels) {
    CompositePlan plan;
    if (ranks < 1 || rank < 0 || rank >= ranks)
        throw InputError("composite: rank " + std::to_string(rank) + " of " +
                         std::to_string(ranks));
    const int p = int(std::bit_floor(unsigned(ranks)));
    const int extra = ranks - p;
    // The fold: rank 2i + 1 into rank 2i for i < extra; virtual rank v of the P left.
    int v = -1;
    if (rank < 2 * extra) {
        if (rank % 2) {
            plan.foldTo = rank - 1;
            return plan; // holds no pixels at the end
        }
        plan.foldFrom = rank + 1;
        v = rank / 2;
    } else {
        v = rank - extra;
    }
    auto rankOf = [&](int vr) { return vr < extra ? 2 * vr : vr + extra; };
    size_t lo = 0, hi = pixels;
    for (int bit = 1; bit < p; bit <<= 1) {
        const size_t mid = lo + (hi - lo) / 2;
        const int pv = v ^ bit;
        CompositeStep step;
        step.partner = rankOf(pv);
        step.partnerIsLater = pv > v;
        if (v & bit) { // keep the upper half
            step.sendBegin = lo, step.sendEnd = mid;
            lo = mid;
        } else {
            step.sendBegin = mid, step.sendEnd = hi;
            hi = mid;
        }
        step.keepBegin = lo, step.keepEnd = hi;
        plan.rounds.push_back(step);
    }
    plan.finalBegin = lo, plan.finalEnd = hi;
    return plan;
}

} // namespace rf
