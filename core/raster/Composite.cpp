#include "core/raster/Composite.h"

#include "core/Error.h"

#include <bit>
#include <cstring>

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
        const bool mineCovers = mine.primId[i] >= 0, otherCovers = other.primId[i] >= 0;
        // Which of the two is the later piece (L) and which the earlier (E).
        const bool laterCovers = otherIsLater ? otherCovers : mineCovers;
        const bool earlierCovers = otherIsLater ? mineCovers : otherCovers;
        if (!laterCovers && !earlierCovers)
            continue;
        bool laterWins = false;
        if (laterCovers && !earlierCovers) {
            laterWins = true;
        } else if (laterCovers) {
            const double dL = otherIsLater ? other.depth[i] : mine.depth[i];
            const double dE = otherIsLater ? mine.depth[i] : other.depth[i];
            if (ray) {
                const double wL = otherIsLater ? other.hitInvW[i] : mine.hitInvW[i];
                const double wE = otherIsLater ? mine.hitInvW[i] : other.hitInvW[i];
                laterWins = wL > wE || (wL == wE && dL < dE);
            } else {
                laterWins = !rule.depthWrite || compareInOrder(rule.compare, dL, dE);
            }
        }
        // Mine stays unless the other piece wins.
        if (laterWins != otherIsLater)
            continue;
        mine.color[i] = other.color[i];
        mine.depth[i] = other.depth[i];
        mine.primId[i] = other.primId[i];
        mine.overflow[i] = other.overflow[i];
        if (ray)
            mine.hitInvW[i] = other.hitInvW[i];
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
