// Intel Embree 3 (visibility.embree) against the textbook ray caster (visibility.raycast): on a
// sphere they name the same triangle on at least 99.99 % of pixels, for every Embree build
// quality, single rays and packets, with and without culling; where they agree the pixel's bytes
// are the same; bad input is refused as the other visibility methods refuse it; the node runs
// from the command line and reports its counters.
#include "plugins/embree/EmbreeRaycast.h"

#include "core/Error.h"
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"
#include "tests/core/visibility/VisibilityScenes.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>

namespace rf {
namespace {

using namespace rf::testing;

struct Agreement {
    int pixels = 0, mismatches = 0, agreeingWithOtherBytes = 0;
};

Agreement compare(const Framebuffer& a, const Framebuffer& b) {
    Agreement r;
    for (size_t i = 0; i < a.primId.size(); ++i) {
        ++r.pixels;
        if (a.primId[i] != b.primId[i]) {
            ++r.mismatches;
            continue;
        }
        r.agreeingWithOtherBytes += std::memcmp(&a.depth[i], &b.depth[i], sizeof(double)) != 0 ||
                                    std::memcmp(&a.color[i], &b.color[i], sizeof(Vec3f)) != 0 ||
                                    a.overflow[i] != b.overflow[i];
    }
    return r;
}

TEST(EmbreeAgreement, SphereIdsAgreeWithRaycastOnNearlyEveryPixel) {
    const int W = 640, H = 480;
    const Mesh m = perspectiveScreenMesh(makeIcosphere(5, 1.0), Vec3(0.15, -0.05, 0), 3.2, W, H);
    for (bool cull : {false, true}) {
        Framebuffer ref(W, H);
        RaycastSettings rs;
        rs.cullBackFaces = cull;
        RaycastCounters rc;
        renderRaycast(m, ref, rs, defaultFragmentShader(m), rc);
        ASSERT_GT(rc.hits, uint64_t(W * H / 4)); // the sphere fills a good part of the frame
        for (EmbreeQuality q : {EmbreeQuality::Low, EmbreeQuality::Medium, EmbreeQuality::High})
            for (bool packets : {false, true}) {
                Framebuffer fb(W, H);
                EmbreeSettings es;
                es.cullBackFaces = cull;
                es.quality = q;
                es.packets = packets;
                es.threads = 2;
                EmbreeCounters ec;
                renderEmbree(m, fb, es, defaultFragmentShader(m), ec);
                const Agreement a = compare(ref, fb);
                const std::string what = "cull " + std::to_string(cull) + ", quality " +
                                         std::to_string(int(q)) + ", packets " +
                                         std::to_string(packets);
                // ≥ 99.99 %: the rest are centres within float rounding of an edge.
                EXPECT_LE(a.mismatches * 10000, a.pixels) << what << ": " << a.mismatches;
                EXPECT_EQ(a.agreeingWithOtherBytes, 0) << what;
                EXPECT_EQ(ec.rays, uint64_t(W * H)) << what;
                EXPECT_EQ(ec.inScene + ec.culled + ec.degenerate, ec.trianglesIn) << what;
                EXPECT_EQ(ec.culled, rc.culled) << what;
            }
    }
}

TEST(EmbreeAgreement, BadInputIsRefusedLikeRaycast) {
    Mesh m = screenMesh();
    addTriangle(m, {0, 0, 0.5, 1}, {10, 0, INFINITY, 1}, {0, 10, 0.5, 1}, 0);
    Framebuffer fb(16, 16);
    EmbreeCounters c;
    const FragmentShader shade = defaultFragmentShader(m);
    EXPECT_THROW(renderEmbree(m, fb, {}, shade, c), InputError);
    m.positions[1].z = 0.5;
    m.positions[0].w = -1.0;
    EXPECT_THROW(renderEmbree(m, fb, {}, shade, c), InputError);
    m.positions[0].w = 1.0;
    EmbreeSettings s;
    s.threads = -1;
    EXPECT_THROW(renderEmbree(m, fb, s, shade, c), InputError);
    m.faceIds.push_back(3);
    EXPECT_THROW(renderEmbree(m, fb, {}, shade, c), InputError);
}

TEST(EmbreeAgreement, AnEmptySceneDrawsNothing) {
    Mesh m = screenMesh();
    addTriangle(m, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, {5, 5, 0.5, 1}, 0);
    Framebuffer fb(16, 16);
    EmbreeCounters c;
    renderEmbree(m, fb, {}, defaultFragmentShader(m), c);
    EXPECT_EQ(c.degenerate, 1u);
    EXPECT_EQ(c.hits, 0u);
    EXPECT_TRUE(sameBytes(fb, Framebuffer(16, 16)));
}

using EmbreeCli = rf::test::TempDirTest;

// compare puts the two ray casters side by side: the plugin loads by default and the node
// reports its counters.
TEST_F(EmbreeCli, CompareSwapsTheTextbookRayCasterForEmbree) {
    auto r = rf::test::rasterflow({"compare", "graphs/tradeoff_visibility.json", "--swap",
                                   "visibility=visibility.raycast,visibility.embree", "--repeat",
                                   "1", "-o", tmp("ab")});
    ASSERT_EQ(r.exitCode, 0) << rf::test::describe(r);
    std::ifstream in(tmp("ab") + "/compare.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    // Variants: the exact reference, then the two swaps; each is measured against the reference.
    double raycast = -1, embree = -1;
    for (const nlohmann::json& v : j["variants"]) {
        const std::string label = v["label"];
        if (label == "visibility=visibility.raycast" || label == "visibility=visibility.embree") {
            EXPECT_EQ(v["status"], "ok") << v.dump();
            (label == "visibility=visibility.raycast" ? raycast : embree) =
                v["sinks"]["image"]["id_mismatch_percent"].get<double>();
        }
    }
    ASSERT_GE(raycast, 0.0) << j.dump();
    ASSERT_GE(embree, 0.0) << j.dump();
    EXPECT_LE(embree, raycast + 0.01); // within 0.01 % of the pixels of the textbook's ids

    auto run = rf::test::rasterflow({"run", "graphs/tradeoff_visibility.json", "--swap",
                                     "visibility=visibility.embree", "-o", tmp("run")});
    ASSERT_EQ(run.exitCode, 0) << rf::test::describe(run);
    std::ifstream st(tmp("run") + "/stats.json");
    const nlohmann::json stats = nlohmann::json::parse(st);
    const nlohmann::json& counters = stats["nodes"]["visibility"]["counters"];
    EXPECT_GT(counters["in_scene"].get<double>(), 0.0) << counters.dump();
    EXPECT_GT(counters["hits"].get<double>(), 0.0) << counters.dump();
    EXPECT_TRUE(counters.contains("build_ms") && counters.contains("trace_ms") &&
                counters.contains("rays_per_s"))
        << counters.dump();
}

} // namespace
} // namespace rf
