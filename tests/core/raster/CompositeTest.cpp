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

// The pieces of `ranks` consecutive shares, composited as compositePlan says, gathered.
Framebuffer compositeInProcess(const Mesh& mesh, int ranks, const CompositeRule& rule,
                               const Render& render) {
    std::vector<Framebuffer> fb;
    std::vector<CompositePlan> plans;
    for (int r = 0; r < ranks; ++r) {
        const auto [begin, end] = faceShare(mesh.triangleCount(), ranks, r);
        fb.emplace_back(kW, kH, Vec3f(0.1f, 0.2f, 0.3f));
        render(sliceFaces(mesh, begin, end), fb.back());
        plans.push_back(compositePlan(ranks, r, size_t(kW) * size_t(kH)));
    }
    const size_t pixels = size_t(kW) * size_t(kH);
    std::vector<std::byte> bytes;
    for (int r = 0; r < ranks; ++r)
        if (plans[size_t(r)].foldFrom >= 0) {
            packPixels(rule, fb[size_t(plans[size_t(r)].foldFrom)], 0, pixels, bytes);
            compositePixels(rule, planesOf(fb[size_t(r)], 0, pixels),
                            packedPlanes(rule, bytes, pixels), true);
        }
    for (size_t round = 0;; ++round) {
        std::vector<std::vector<std::byte>> sent{size_t(ranks)};
        bool any = false;
        for (int r = 0; r < ranks; ++r)
            if (round < plans[size_t(r)].rounds.size()) {
                const CompositeStep& s = plans[size_t(r)].rounds[round];
                packPixels(rule, fb[size_t(r)], s.sendBegin, s.sendEnd, sent[size_t(r)]);
                any = true;
            }
        if (!any)
            break;
        for (int r = 0; r < ranks; ++r)
            if (round < plans[size_t(r)].rounds.size()) {
                const CompositeStep& s = plans[size_t(r)].rounds[round];
                const size_t n = s.keepEnd - s.keepBegin;
                compositePixels(rule, planesOf(fb[size_t(r)], s.keepBegin, s.keepEnd),
                                packedPlanes(rule, sent[size_t(s.partner)], n), s.partnerIsLater);
            }
    }
    Framebuffer out = fb[0];
    for (int r = 1; r < ranks; ++r) {
        const CompositePlan& p = plans[size_t(r)];
        packPixels(rule, fb[size_t(r)], p.finalBegin, p.finalEnd, bytes);
        unpackPixels(rule, bytes, p.finalEnd - p.finalBegin, out, p.finalBegin);
    }
    return out;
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
        expectSameBytes(compositeInProcess(mesh, ranks, rule, render), whole,
                        std::to_string(ranks) + " ranks");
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
        expectSameBytes(compositeInProcess(mesh, ranks, rule, render), whole,
                        std::to_string(ranks) + " ranks");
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
        expectSameBytes(compositeInProcess(mesh, ranks, rule, render), whole,
                        std::to_string(ranks) + " ranks");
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
