// Sort-last composite: pieces of consecutive triangles, drawn apart and composited by the
// binary-swap schedule (simulated in one process), give the bytes of one pass over the whole
// mesh, for every depth format, compare, depth range and rank count; the schedule's invariants.
#include "core/raster/Composite.h"

#include "core/Error.h"
#include "core/geometry/MeshSlice.h"
#include "core/raster/SurfaceShader.h"
#include "core/raster/ZBuffer.h"
#include "core/visibility/Raycast.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <functional>
#include <random>
#include <tuple>
#include <utility>

namespace rf {
namespace {

constexpr int kW = 61, kH = 47; // odd sizes: halves of unequal length

// Random screen triangles whose depths take few values (many exact ties between triangles)
// and whose w varies (perspective 1/w for the ray caster), with vertex colours.
Mesh tieMesh(uint32_t seed, size_t triangles) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(-5, kW + 5), y(-5, kH + 5), w(1.0, 3.0);
    std::uniform_int_distribution<int> level(1, 4);
    Mesh m;
    m.space = Space::Screen;
    for (size_t t = 0; t < triangles; ++t) {
        // A quarter of the triangles are flat at one of four depths (ties), the rest slanted.
        const bool flat = t % 4 == 0;
        const double z0 = 0.2 * level(rng);
        for (int k = 0; k < 3; ++k) {
            const double z = flat ? z0 : 0.2 * level(rng);
            m.positions.push_back(Vec4(x(rng), y(rng), z, flat ? 1.0 : w(rng)));
            m.colors.push_back(Vec3(double(t % 7) / 7.0, double(k) / 3.0, double(t % 5) / 5.0));
            m.indices.push_back(uint32_t(m.positions.size() - 1));
        }
    }
    // Whole duplicated triangles: the same depths exactly, later in the mesh.
    for (size_t t = 0; t < triangles / 4; ++t) {
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back(Vec4(m.positions[3 * t + size_t(k)]));
            m.colors.push_back(Vec3(1.0, 0.5, double(k) / 2.0));
            m.indices.push_back(uint32_t(m.positions.size() - 1));
        }
    }
    return m;
}

using Render = std::function<void(const Mesh&, Framebuffer&)>;

// How the pieces travel: every pixel (packPixels), or the covered ones (packCovered).
enum class Transport { Dense, Sparse };

// What each rank sent and received, in bytes (the sparse transport's message sizes).
struct Traffic {
    std::vector<size_t> sent, received;
};

// The pieces of `ranks` consecutive shares as `render` draws them.
std::vector<Framebuffer> piecesOf(const Mesh& mesh, int ranks, const Render& render) {
    std::vector<Framebuffer> fb;
    for (int r = 0; r < ranks; ++r) {
        const auto [begin, end] = faceShare(mesh.triangleCount(), ranks, r);
        fb.emplace_back(kW, kH, Vec3f(0.1f, 0.2f, 0.3f));
        render(sliceFaces(mesh, begin, end), fb.back());
    }
    return fb;
}

// The pieces composited as compositePlan says, gathered, as apps/MpiComposite does over MPI.
Framebuffer compositeInProcess(std::vector<Framebuffer> fb, const CompositeRule& rule,
                               Transport transport, Traffic* traffic = nullptr) {
    const int ranks = int(fb.size());
    const size_t pixels = size_t(kW) * size_t(kH);
    std::vector<CompositePlan> plans;
    for (int r = 0; r < ranks; ++r)
        plans.push_back(compositePlan(ranks, r, pixels));
    Traffic counted{std::vector<size_t>(size_t(ranks)), std::vector<size_t>(size_t(ranks))};
    // `from` sends pixels [begin, end) of its piece to `to`, which merges them into the same
    // pixels of its own (or, for the gather, copies them into `into`).
    std::vector<std::byte> dense;
    std::vector<CompositeBuffer> sparse(static_cast<size_t>(ranks));
    auto pack = [&](int from, int to, size_t begin, size_t end) {
        if (transport == Transport::Dense) {
            packPixels(rule, fb[size_t(from)], begin, end, dense);
            return;
        }
        packCovered(rule, planesOf(std::as_const(fb[size_t(from)]), begin, end),
                    sparse[size_t(from)]);
        counted.sent[size_t(from)] += sparse[size_t(from)].size();
        counted.received[size_t(to)] += sparse[size_t(from)].size();
    };
    auto merge = [&](int from, int into, size_t begin, size_t end, bool otherIsLater) {
        if (transport == Transport::Dense)
            compositePixels(rule, planesOf(fb[size_t(into)], begin, end),
                            packedPlanes(rule, dense, end - begin), otherIsLater);
        else
            compositeCovered(rule, planesOf(fb[size_t(into)], begin, end),
                             coveredPlanes(rule, sparse[size_t(from)].bytes(), end - begin),
                             otherIsLater);
    };
    for (int r = 0; r < ranks; ++r)
        if (const int from = plans[size_t(r)].foldFrom; from >= 0) {
            pack(from, r, 0, pixels);
            merge(from, r, 0, pixels, true);
        }
    for (size_t round = 0;; ++round) {
        std::vector<std::vector<std::byte>> sent{size_t(ranks)};
        bool any = false;
        for (int r = 0; r < ranks; ++r)
            if (round < plans[size_t(r)].rounds.size()) {
                const CompositeStep& s = plans[size_t(r)].rounds[round];
                pack(r, s.partner, s.sendBegin, s.sendEnd);
                if (transport == Transport::Dense)
                    sent[size_t(r)] = dense;
                any = true;
            }
        if (!any)
            break;
        for (int r = 0; r < ranks; ++r)
            if (round < plans[size_t(r)].rounds.size()) {
                const CompositeStep& s = plans[size_t(r)].rounds[round];
                if (transport == Transport::Dense)
                    dense = sent[size_t(s.partner)];
                merge(s.partner, r, s.keepBegin, s.keepEnd, s.partnerIsLater);
            }
    }
    Framebuffer out = fb[0];
    for (int r = 1; r < ranks; ++r) {
        const CompositePlan& p = plans[size_t(r)];
        if (p.foldTo >= 0)
            continue;
        pack(r, 0, p.finalBegin, p.finalEnd);
        if (transport == Transport::Dense)
            unpackPixels(rule, dense, p.finalEnd - p.finalBegin, out, p.finalBegin);
        else
            unpackCovered(rule,
                          coveredPlanes(rule, sparse[size_t(r)].bytes(), p.finalEnd - p.finalBegin),
                          planesOf(out, p.finalBegin, p.finalEnd));
    }
    if (traffic)
        *traffic = counted;
    return out;
}

Framebuffer compositeInProcess(const Mesh& mesh, int ranks, const CompositeRule& rule,
                               const Render& render, Transport transport) {
    return compositeInProcess(piecesOf(mesh, ranks, render), rule, transport);
}

void expectSameBytes(const Framebuffer& a, const Framebuffer& b, const std::string& what) {
    ASSERT_EQ(a.depth.size(), b.depth.size()) << what;
    size_t diff = 0;
    for (size_t i = 0; i < a.depth.size(); ++i)
        if (a.primId[i] != b.primId[i] || a.depth[i] != b.depth[i] ||
            !(a.color[i] == b.color[i]) || a.overflow[i] != b.overflow[i])
            ++diff;
    EXPECT_EQ(diff, 0u) << what << ": pixels that differ from one pass over the whole mesh";
    EXPECT_EQ(a.hitInvW, b.hitInvW) << what;
}

using ZCase = std::tuple<DepthFormat, DepthCompare, bool, DepthRange>;

class CompositeZBufferTest : public ::testing::TestWithParam<ZCase> {};

TEST_P(CompositeZBufferTest, AnyRankCountGivesTheBytesOfOnePass) {
    const auto [format, compare, depthWrite, range] = GetParam();
    Mesh mesh = tieMesh(7, 160);
    mesh.depthRange = range;
    ZBufferSettings s;
    s.format = format;
    s.compare = compare;
    s.depthWrite = depthWrite;
    const Render render = [&](const Mesh& m, Framebuffer& fb) {
        ZBufferCounters c;
        renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    };
    Framebuffer whole(kW, kH, Vec3f(0.1f, 0.2f, 0.3f));
    render(mesh, whole);
    const CompositeRule rule{CompositeRule::Kind::DepthTest, compare, depthWrite};
    for (int ranks = 1; ranks <= 7; ++ranks)
        for (Transport t : {Transport::Dense, Transport::Sparse})
            expectSameBytes(compositeInProcess(mesh, ranks, rule, render, t), whole,
                            std::to_string(ranks) + " ranks" +
                                (t == Transport::Sparse ? ", covered pixels only" : ""));
}

INSTANTIATE_TEST_SUITE_P(
    EveryFormatAndCompare, CompositeZBufferTest,
    ::testing::Combine(::testing::Values(DepthFormat::Unorm16, DepthFormat::Unorm24,
                                         DepthFormat::Float32, DepthFormat::Float32Reversed,
                                         DepthFormat::Decimal),
                       ::testing::Values(DepthCompare::Never, DepthCompare::Less,
                                         DepthCompare::Equal, DepthCompare::LessEqual,
                                         DepthCompare::Greater, DepthCompare::GreaterEqual,
                                         DepthCompare::Always),
                       ::testing::Bool(),
                       ::testing::Values(DepthRange::Standard, DepthRange::Reversed)));

TEST(CompositeZBuffer, NotEqualWithoutDepthWritesComposites) {
    const Mesh mesh = tieMesh(11, 120);
    ZBufferSettings s;
    s.compare = DepthCompare::NotEqual;
    s.depthWrite = false;
    const Render render = [&](const Mesh& m, Framebuffer& fb) {
        ZBufferCounters c;
        renderZBuffer(m, fb, s, defaultSurfaceShading(m), c);
    };
    Framebuffer whole(kW, kH, Vec3f(0.1f, 0.2f, 0.3f));
    render(mesh, whole);
    const CompositeRule rule{CompositeRule::Kind::DepthTest, DepthCompare::NotEqual, false};
    for (int ranks = 1; ranks <= 5; ++ranks)
        for (Transport t : {Transport::Dense, Transport::Sparse})
            expectSameBytes(compositeInProcess(mesh, ranks, rule, render, t), whole,
                            std::to_string(ranks) + " ranks" +
                                (t == Transport::Sparse ? ", covered pixels only" : ""));
}

TEST(CompositeZBuffer, NotEqualWithDepthWritesIsRefused) {
    const CompositeRule rule{CompositeRule::Kind::DepthTest, DepthCompare::NotEqual, true};
    EXPECT_NE(whyNotCompositable(rule), "");
    Framebuffer a(4, 4), b(4, 4);
    EXPECT_THROW(compositePixels(rule, planesOf(a, 0, 16), planesOf(std::as_const(b), 0, 16), true), InputError);
    for (DepthCompare c : {DepthCompare::Less, DepthCompare::Always, DepthCompare::Equal})
        EXPECT_EQ(whyNotCompositable({CompositeRule::Kind::DepthTest, c, true}), "");
}

TEST(CompositeRaycast, AnyRankCountGivesTheBytesOfOnePass) {
    const Mesh mesh = tieMesh(3, 160);
    const Render render = [](const Mesh& m, Framebuffer& fb) {
        RaycastSettings s;
        s.leafSize = 2;
        RaycastCounters c;
        renderRaycast(m, fb, s, surfaceShader(m), c);
    };
    Framebuffer whole(kW, kH, Vec3f(0.1f, 0.2f, 0.3f));
    render(mesh, whole);
    const CompositeRule rule{CompositeRule::Kind::RayNearest, DepthCompare::Less, true};
    for (int ranks = 1; ranks <= 7; ++ranks)
        for (Transport t : {Transport::Dense, Transport::Sparse})
            expectSameBytes(compositeInProcess(mesh, ranks, rule, render, t), whole,
                            std::to_string(ranks) + " ranks" +
                                (t == Transport::Sparse ? ", covered pixels only" : ""));
}

// Analytic cases: which piece keeps a pixel of equal depth, per compare.
TEST(CompositePixels, EqualDepthsFollowMeshOrder) {
    auto winner = [](DepthCompare compare, bool write) {
        Framebuffer earlier(1, 1), later(1, 1);
        earlier.depth[0] = later.depth[0] = 0.5;
        earlier.primId[0] = 3;
        later.primId[0] = 9;
        compositePixels({CompositeRule::Kind::DepthTest, compare, write}, planesOf(earlier, 0, 1),
                        planesOf(std::as_const(later), 0, 1), true);
        return earlier.primId[0];
    };
    EXPECT_EQ(winner(DepthCompare::Less, true), 3);
    EXPECT_EQ(winner(DepthCompare::Greater, true), 3);
    EXPECT_EQ(winner(DepthCompare::LessEqual, true), 9);
    EXPECT_EQ(winner(DepthCompare::GreaterEqual, true), 9);
    EXPECT_EQ(winner(DepthCompare::Always, true), 9);
    EXPECT_EQ(winner(DepthCompare::Less, false), 9);
}

TEST(CompositePixels, UncoveredNeverWinsAndNearerDoes) {
    Framebuffer mine(3, 1), other(3, 1);
    mine.primId = {-1, 4, 4};
    mine.depth = {1.0, 0.3, 0.3};
    other.primId = {7, -1, 7};
    other.depth = {0.9, 1.0, 0.2};
    other.color[2] = Vec3f(1.0f, 0.0f, 0.0f);
    compositePixels({}, planesOf(mine, 0, 3), planesOf(std::as_const(other), 0, 3), false);
    EXPECT_EQ(mine.primId, (std::vector<int32_t>{7, 4, 7}));
    EXPECT_EQ(mine.depth, (std::vector<double>{0.9, 0.3, 0.2}));
    EXPECT_EQ(mine.color[2], Vec3f(1.0f, 0.0f, 0.0f));
}

TEST(CompositePixels, MismatchedPlanesThrow) {
    Framebuffer a(4, 4), b(4, 4);
    EXPECT_THROW(compositePixels({}, planesOf(a, 0, 16), planesOf(std::as_const(b), 0, 8), true), InputError);
    // The ray caster's rule needs 1/w.
    EXPECT_THROW(compositePixels({CompositeRule::Kind::RayNearest}, planesOf(a, 0, 16),
                                 planesOf(std::as_const(b), 0, 16), true),
                 InputError);
}

TEST(CompositePack, RoundTripsEveryPlane) {
    Framebuffer fb(5, 3);
    fb.hitInvW.assign(15, 0.0);
    for (size_t i = 0; i < 15; ++i) {
        fb.depth[i] = 0.01 * double(i);
        fb.hitInvW[i] = 1.0 / double(i + 1);
        fb.color[i] = Vec3f(float(i), 1.0f, 2.0f);
        fb.primId[i] = int32_t(i) - 3;
        fb.overflow[i] = uint8_t(i % 2);
    }
    const CompositeRule ray{CompositeRule::Kind::RayNearest};
    std::vector<std::byte> bytes;
    packPixels(ray, fb, 4, 11, bytes);
    EXPECT_EQ(bytes.size(), 7 * compositeBytesPerPixel(ray));
    EXPECT_EQ(compositeBytesPerPixel(CompositeRule{}), 25u);
    EXPECT_EQ(compositeBytesPerPixel(ray), 33u);
    Framebuffer copy(5, 3);
    unpackPixels(ray, bytes, 7, copy, 4);
    for (size_t i = 4; i < 11; ++i) {
        EXPECT_EQ(copy.depth[i], fb.depth[i]);
        EXPECT_EQ(copy.hitInvW[i], fb.hitInvW[i]);
        EXPECT_EQ(copy.color[i], fb.color[i]);
        EXPECT_EQ(copy.primId[i], fb.primId[i]);
        EXPECT_EQ(copy.overflow[i], fb.overflow[i]);
    }
    EXPECT_EQ(copy.primId[3], -1);
    EXPECT_THROW(packedPlanes(ray, bytes, 6), InputError);
    EXPECT_THROW(packPixels(ray, fb, 10, 16, bytes), InputError);
}

// A run of `n` pixels of which those `covered` says are covered, with values that tell pixels
// apart in every plane (and hitInvW).
Framebuffer patterned(size_t n, const std::function<bool(size_t)>& covered) {
    Framebuffer fb(int(n), 1, Vec3f(0.1f, 0.2f, 0.3f));
    fb.hitInvW.assign(n, 0.0);
    for (size_t i = 0; i < n; ++i)
        if (covered(i)) {
            fb.depth[i] = 0.001 * double(i % 997);
            fb.hitInvW[i] = 1.0 / double(i + 2);
            fb.color[i] = Vec3f(float(i), 0.5f, 0.25f);
            fb.primId[i] = int32_t(i % 5000);
            fb.overflow[i] = uint8_t(i % 3 == 0);
        }
    return fb;
}

void expectSamePlanes(const Framebuffer& a, const Framebuffer& b, const std::string& what) {
    EXPECT_EQ(a.depth, b.depth) << what;
    EXPECT_EQ(a.hitInvW, b.hitInvW) << what;
    EXPECT_TRUE(a.color == b.color) << what;
    EXPECT_EQ(a.primId, b.primId) << what;
    EXPECT_EQ(a.overflow, b.overflow) << what;
}

// Pack, then unpack into a cleared run: the covered pixels come back in every plane, the others
// stay cleared; the size is the mask's words and the covered pixels' bytes, for lengths around
// the mask's 64-pixel words and masks empty, full, alternating, in runs across words, random.
TEST(CompositeCovered, RoundTripsEveryPlaneForEveryMask) {
    std::mt19937 rng(5);
    const std::vector<std::pair<std::string, std::function<bool(size_t)>>> masks{
        {"empty", [](size_t) { return false; }},
        {"full", [](size_t) { return true; }},
        {"alternating", [](size_t i) { return i % 2 == 1; }},
        {"runs across words", [](size_t i) { return (i + 20) % 90 < 50; }},
        {"last pixel only", [](size_t i) { return i == 129 || i == 63 || i == 0; }},
        {"random", [&](size_t) { return rng() % 3 == 0; }}};
    for (const CompositeRule& rule :
         {CompositeRule{}, CompositeRule{CompositeRule::Kind::RayNearest}})
        for (size_t n : {size_t(0), size_t(1), size_t(63), size_t(64), size_t(65), size_t(130)})
            for (const auto& [name, covered] : masks) {
                const std::string what = name + ", " + std::to_string(n) + " pixels";
                const bool ray = rule.kind == CompositeRule::Kind::RayNearest;
                Framebuffer fb = patterned(n, covered);
                if (!ray)
                    fb.hitInvW.clear();
                CompositeBuffer bytes;
                const size_t c = packCovered(rule, planesOf(std::as_const(fb), 0, n), bytes);
                EXPECT_EQ(c, countCovered(fb.primId)) << what;
                EXPECT_EQ(bytes.size(), (n + 63) / 64 * 8 + c * (ray ? 33 : 25)) << what;
                EXPECT_EQ(bytes.size(), coveredBytes(rule, n, c)) << what;
                const CoveredPixels view = coveredPlanes(rule, bytes.bytes(), n);
                EXPECT_EQ(view.covered, c) << what;
                Framebuffer back(int(n), 1, Vec3f(0.1f, 0.2f, 0.3f));
                if (ray)
                    back.hitInvW.assign(n, 0.0);
                unpackCovered(rule, view, planesOf(back, 0, n));
                expectSamePlanes(back, fb, what);
                // Composited into a cleared run, from either side, covered pixels win.
                Framebuffer merged(int(n), 1, Vec3f(0.1f, 0.2f, 0.3f));
                if (ray)
                    merged.hitInvW.assign(n, 0.0);
                compositeCovered(rule, planesOf(merged, 0, n), view, n % 2 == 0);
                expectSamePlanes(merged, fb, what + ", composited");
            }
}

TEST(CompositeCovered, EmptyAndFullMasks) {
    const CompositeRule rule;
    Framebuffer none(130, 1), all = patterned(130, [](size_t) { return true; });
    all.hitInvW.clear();
    CompositeBuffer bytes;
    EXPECT_EQ(packCovered(rule, planesOf(std::as_const(none), 0, 130), bytes), 0u);
    EXPECT_EQ(bytes.size(), 3 * 8u); // the mask alone
    // Nothing covered: compositing or unpacking it changes no byte.
    Framebuffer target = all;
    compositeCovered(rule, planesOf(target, 0, 130), coveredPlanes(rule, bytes.bytes(), 130), true);
    unpackCovered(rule, coveredPlanes(rule, bytes.bytes(), 130), planesOf(target, 0, 130));
    expectSamePlanes(target, all, "empty mask");
    // Everything covered: the dense bytes and the mask, unpacked as unpackPixels does.
    EXPECT_EQ(packCovered(rule, planesOf(std::as_const(all), 0, 130), bytes), 130u);
    EXPECT_EQ(bytes.size(), 3 * 8 + 130 * 25u);
    Framebuffer viaDense(130, 1), viaSparse(130, 1);
    std::vector<std::byte> dense;
    packPixels(rule, all, 0, 130, dense);
    unpackPixels(rule, dense, 130, viaDense, 0);
    unpackCovered(rule, coveredPlanes(rule, bytes.bytes(), 130), planesOf(viaSparse, 0, 130));
    expectSamePlanes(viaSparse, viaDense, "full mask");
    EXPECT_EQ(packCovered(rule, planesOf(std::as_const(all), 5, 5), bytes), 0u);
    EXPECT_EQ(bytes.size(), 0u); // an empty run: no mask word
}

TEST(CompositeCovered, MalformedBytesThrow) {
    const CompositeRule rule;
    Framebuffer fb = patterned(70, [](size_t i) { return i % 4 == 0; });
    fb.hitInvW.clear();
    CompositeBuffer bytes;
    packCovered(rule, planesOf(std::as_const(fb), 0, 70), bytes);
    const std::span<const std::byte> b = bytes.bytes();
    EXPECT_NO_THROW(coveredPlanes(rule, b, 70));
    EXPECT_THROW(coveredPlanes(rule, b.first(b.size() - 1), 70), InputError); // short
    EXPECT_THROW(coveredPlanes(rule, b.first(8), 70), InputError);            // no second word
    EXPECT_THROW(coveredPlanes(rule, b, 68), InputError); // pixel 68 is covered: past the run
    EXPECT_THROW(coveredPlanes({CompositeRule::Kind::RayNearest}, b, 70), InputError);
    Framebuffer shorter(60, 1);
    EXPECT_THROW(compositeCovered(rule, planesOf(shorter, 0, 60), coveredPlanes(rule, b, 70), true),
                 InputError);
    EXPECT_THROW(unpackCovered(rule, coveredPlanes(rule, b, 70), planesOf(shorter, 0, 60)),
                 InputError);
    EXPECT_THROW(
        packCovered({CompositeRule::Kind::RayNearest}, planesOf(std::as_const(fb), 0, 70), bytes),
        InputError); // no 1/w
    EXPECT_THROW(compositeCovered({CompositeRule::Kind::DepthTest, DepthCompare::NotEqual, true},
                                  planesOf(fb, 0, 70), coveredPlanes(rule, b, 70), true),
                 InputError);
}

// compositeCovered gives compositePixels' bytes for random pieces, every rule, either order.
TEST(CompositeCovered, MatchesTheDenseMerge) {
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> level(0, 3);
    auto piece = [&](size_t n) {
        Framebuffer fb(int(n), 1, Vec3f(0.5f));
        fb.hitInvW.assign(n, 0.0);
        for (size_t i = 0; i < n; ++i)
            if (rng() % 2) {
                fb.depth[i] = 0.25 * level(rng); // ties
                fb.hitInvW[i] = 0.5 * level(rng);
                fb.primId[i] = int32_t(rng() % 100);
                fb.color[i] = Vec3f(float(rng() % 7));
                fb.overflow[i] = uint8_t(rng() % 2);
            }
        return fb;
    };
    std::vector<CompositeRule> rules{{CompositeRule::Kind::RayNearest}};
    for (DepthCompare c : {DepthCompare::Less, DepthCompare::LessEqual, DepthCompare::Greater,
                           DepthCompare::Equal, DepthCompare::Always})
        for (bool write : {true, false})
            rules.push_back({CompositeRule::Kind::DepthTest, c, write});
    for (const CompositeRule& rule : rules)
        for (bool otherIsLater : {true, false}) {
            const Framebuffer mine = piece(1000), other = piece(1000);
            Framebuffer dense = mine, sparse = mine;
            compositePixels(rule, planesOf(dense, 0, 1000), planesOf(other, 0, 1000), otherIsLater);
            CompositeBuffer bytes;
            packCovered(rule, planesOf(other, 0, 1000), bytes);
            compositeCovered(rule, planesOf(sparse, 0, 1000),
                             coveredPlanes(rule, bytes.bytes(), 1000), otherIsLater);
            expectSamePlanes(sparse, dense, std::string(depthCompareName(rule.compare)));
        }
}

// The bytes each rank sends and receives are the model's: per message over n pixels with c
// covered, 8·⌈n/64⌉ + c·b, where a rank's piece covers a pixel when it or any piece merged into
// it so far did (computed here from the pieces' coverage alone).
TEST(CompositeCovered, BytesFollowTheCoverageModel) {
    const Mesh mesh = tieMesh(7, 40); // few triangles: pieces with much left uncovered
    const Render render = [](const Mesh& m, Framebuffer& fb) {
        ZBufferCounters c;
        renderZBuffer(m, fb, ZBufferSettings{}, defaultSurfaceShading(m), c);
    };
    const CompositeRule rule;
    const size_t pixels = size_t(kW) * size_t(kH);
    for (int ranks = 1; ranks <= 7; ++ranks) {
        const std::vector<Framebuffer> pieces = piecesOf(mesh, ranks, render);
        Traffic measured;
        compositeInProcess(pieces, rule, Transport::Sparse, &measured);
        std::vector<std::vector<bool>> covers;
        for (const Framebuffer& fb : pieces) {
            covers.emplace_back(pixels);
            for (size_t i = 0; i < pixels; ++i)
                covers.back()[i] = fb.primId[i] >= 0;
        }
        std::vector<size_t> sent(static_cast<size_t>(ranks)), received(sent);
        auto message = [&](int from, int to, size_t begin, size_t end) {
            const size_t c =
                size_t(std::count(covers[size_t(from)].begin() + ptrdiff_t(begin),
                                  covers[size_t(from)].begin() + ptrdiff_t(end), true));
            const size_t bytes = (end - begin + 63) / 64 * 8 + c * 25;
            sent[size_t(from)] += bytes;
            received[size_t(to)] += bytes;
        };
        auto merge = [&](int from, int into, size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i)
                if (covers[size_t(from)][i])
                    covers[size_t(into)][i] = true;
        };
        std::vector<CompositePlan> plans;
        for (int r = 0; r < ranks; ++r)
            plans.push_back(compositePlan(ranks, r, pixels));
        for (int r = 0; r < ranks; ++r)
            if (const int from = plans[size_t(r)].foldFrom; from >= 0) {
                message(from, r, 0, pixels);
                merge(from, r, 0, pixels);
            }
        for (size_t k = 0; k < plans[0].rounds.size(); ++k) {
            for (int r = 0; r < ranks; ++r)
                if (k < plans[size_t(r)].rounds.size()) {
                    const CompositeStep& s = plans[size_t(r)].rounds[k];
                    message(r, s.partner, s.sendBegin, s.sendEnd);
                }
            for (int r = 0; r < ranks; ++r)
                if (k < plans[size_t(r)].rounds.size()) {
                    const CompositeStep& s = plans[size_t(r)].rounds[k];
                    merge(s.partner, r, s.keepBegin, s.keepEnd);
                }
        }
        for (int r = 1; r < ranks; ++r)
            if (plans[size_t(r)].foldTo < 0)
                message(r, 0, plans[size_t(r)].finalBegin, plans[size_t(r)].finalEnd);
        EXPECT_EQ(measured.sent, sent) << ranks << " ranks";
        EXPECT_EQ(measured.received, received) << ranks << " ranks";
        // Under the dense bound: pixels·25 per rank at most (with the fold's and the masks').
        for (int r = 0; r < ranks; ++r)
            EXPECT_LE(sent[size_t(r)], pixels * 25 + 2 * ((pixels + 63) / 64 * 8)) << r;
    }
}

TEST(CompositeBufferTest, GrowsKeepsWhatFitsAndIsAligned) {
    CompositeBuffer b;
    EXPECT_EQ(b.size(), 0u);
    std::span<std::byte> s = b.resize(100);
    for (size_t i = 0; i < 100; ++i)
        s[i] = std::byte(i);
    const std::byte* storage = b.data();
    b.resize(10);
    b.resize(100); // within the storage: the same bytes, no new storage
    EXPECT_EQ(b.data(), storage);
    EXPECT_EQ(b.bytes()[99], std::byte(99));
    b.reserve(size_t(5) << 20); // reserve keeps the contents
    EXPECT_EQ(b.size(), 100u);
    EXPECT_EQ(b.bytes()[42], std::byte(42));
    EXPECT_EQ(reinterpret_cast<uintptr_t>(b.data()) % alignof(double), 0u);
    b.resize(size_t(6) << 20);
    EXPECT_EQ(b.size(), size_t(6) << 20);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(b.data()) % alignof(double), 0u);
}

TEST(CompositeBufferTest, CopyOnHugePagesCopiesEveryPlane) {
    Framebuffer fb = patterned(1000, [](size_t i) { return i % 7 != 0; });
    fb.triangle.assign(1000, 3);
    fb.gbufferSubpixelBits = 4;
    fb.gbufferPerspective = false;
    const Framebuffer copy = copyOnHugePages(fb);
    EXPECT_EQ(copy.width, fb.width);
    EXPECT_EQ(copy.height, fb.height);
    expectSamePlanes(copy, fb, "copy");
    EXPECT_EQ(copy.triangle, fb.triangle);
    EXPECT_EQ(copy.gbufferSubpixelBits, 4);
    EXPECT_FALSE(copy.gbufferPerspective);
}

// The schedule: partners agree on ranges, the final ranges tile the image, and each rank of
// the swap sends pixels·(1 − 1/P) in all.
TEST(CompositePlanTest, PartnersAgreeAndFinalRangesTileTheImage) {
    for (int ranks = 1; ranks <= 12; ++ranks)
        for (size_t pixels : {size_t(0), size_t(1), size_t(7), size_t(1920 * 1080)}) {
            std::vector<CompositePlan> plans;
            for (int r = 0; r < ranks; ++r)
                plans.push_back(compositePlan(ranks, r, pixels));
            std::vector<int> owner(pixels, 0);
            int p = 1;
            while (p * 2 <= ranks)
                p *= 2;
            for (int r = 0; r < ranks; ++r) {
                const CompositePlan& plan = plans[size_t(r)];
                if (plan.foldTo >= 0) {
                    EXPECT_EQ(plans[size_t(plan.foldTo)].foldFrom, r);
                    EXPECT_TRUE(plan.rounds.empty());
                    continue;
                }
                size_t sent = 0;
                for (size_t k = 0; k < plan.rounds.size(); ++k) {
                    const CompositeStep& s = plan.rounds[k];
                    const CompositeStep& t = plans[size_t(s.partner)].rounds.at(k);
                    EXPECT_EQ(t.partner, r);
                    EXPECT_EQ(t.partnerIsLater, !s.partnerIsLater);
                    EXPECT_EQ(t.sendBegin, s.keepBegin);
                    EXPECT_EQ(t.sendEnd, s.keepEnd);
                    sent += s.sendEnd - s.sendBegin;
                }
                EXPECT_EQ(plan.rounds.size(), size_t(std::countr_zero(unsigned(p))));
                // Halving: pixels − pixels/P, within one pixel per round of rounding.
                EXPECT_NEAR(double(sent), double(pixels) * (1.0 - 1.0 / p),
                            double(plan.rounds.size()));
                for (size_t i = plan.finalBegin; i < plan.finalEnd; ++i)
                    ++owner[i];
            }
            for (size_t i = 0; i < pixels; ++i)
                ASSERT_EQ(owner[i], 1) << ranks << " ranks, pixel " << i;
        }
    EXPECT_THROW(compositePlan(0, 0, 10), InputError);
    EXPECT_THROW(compositePlan(3, 3, 10), InputError);
}

} // namespace
} // namespace rf
