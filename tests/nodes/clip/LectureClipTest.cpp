// The lecture's 2-D clipping example through the nodes: the points C, D, E, G survive point
// clipping; the segments are cut where hand computation puts them, by both line clippers.
#include "core/engine/Engine.h"

#include <gtest/gtest.h>

#include <map>

#include <unistd.h>

namespace rf {
namespace {

class LectureClip : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so");
        result_ = run("float64");
        result32_ = run("float32");
    }
    static void TearDownTestSuite() {
        std::error_code ec;
        std::filesystem::remove_all(outputDir(), ec);
    }
    // The graph's sinks write here. ctest runs each test in a process of its own, each
    // running the suite's set-up, in parallel: a folder per process.
    static std::filesystem::path outputDir() {
        return std::filesystem::path(RF_BUILD_DIR) / "lecture-clip-test" /
               std::to_string(::getpid());
    }
    static RunResult run(const std::string& precision) {
        std::vector<Diagnostic> diagnostics;
        Graph graph = loadGraph(RF_SOURCE_DIR "/graphs/clip2d_lecture.json", diagnostics);
        for (const char* node : {"clip_cs", "clip_lb"})
            applySet(graph, std::string(node) + ".precision=" + precision, diagnostics);
        validateGraph(graph, registry_, diagnostics);
        Plan plan =
            planGraph(graph, registry_, {"point_clip.points", "clip_cs.lines", "clip_lb.lines"},
                      false, diagnostics);
        EXPECT_TRUE(diagnostics.empty());
        ExecOptions exec;
        exec.outputDir = outputDir();
        std::filesystem::create_directories(exec.outputDir);
        return executeGraph(graph, registry_, plan, exec);
    }
    static Registry registry_;
    static RunResult result_;   ///< the clippers in float64
    static RunResult result32_; ///< in float32
};
Registry LectureClip::registry_;
RunResult LectureClip::result_;
RunResult LectureClip::result32_;

TEST_F(LectureClip, PointClippingKeepsCDEG) {
    auto points = std::dynamic_pointer_cast<const Points>(result_.values.at("point_clip.points"));
    ASSERT_TRUE(points);
    // Endpoints in order A, B, C, ... L have ids 0..11: C, D, E, G are 2, 3, 4, 6.
    EXPECT_EQ(points->ids, (std::vector<uint32_t>{2, 3, 4, 6}));
}

TEST_F(LectureClip, SegmentsAreCutWhereTheLineMeetsTheWindow) {
    // Window l = 160, r = 480, b = 120, t = 360. Hand-computed cut points:
    //   AB: A(80, 260) B(330, 420), m = 0.64: enters x = 160 at y = 311.2, leaves y = 360 at
    //       x = 80 + 100/0.64 = 236.25;
    //   CD inside; EF: m = 0.4, leaves x = 480 at y = 348; GH: m = −1, leaves y = 120 at x = 460;
    //   IJ: enters y = 120 at x = 250 + 60·310/160 = 366.25, leaves x = 480 at
    //       y = 60 + 230·160/310; KL: trivially rejected.
    const std::map<std::string, std::array<double, 4>> expected{
        {"AB", {160, 311.2, 236.25, 360}},
        {"CD", {220, 180, 300, 240}},
        {"EF", {360, 300, 480, 348}},
        {"GH", {420, 160, 460, 120}},
        {"IJ", {366.25, 120, 480, 60 + 230.0 * 160.0 / 310.0}}};
    // float64: exact to 1e-9; float32: within 2 ulps of float at 512 (2·2^-14 ≈ 1.2e-4),
    // since every cut coordinate is rounded through float.
    for (auto [result, tolerance] : {std::pair{&result_, 1e-9}, std::pair{&result32_, 1.2e-4}})
        for (const char* port : {"clip_cs.lines", "clip_lb.lines"}) {
            auto lines = std::dynamic_pointer_cast<const Lines>(result->values.at(port));
            ASSERT_TRUE(lines);
            ASSERT_EQ(lines->segmentCount(), expected.size()) << port;
            for (size_t s = 0; s < lines->segmentCount(); ++s) {
                auto& e = expected.at(lines->labels[s]);
                const Vec4& p0 = lines->points[2 * s];
                const Vec4& p1 = lines->points[2 * s + 1];
                EXPECT_NEAR(p0.x, e[0], tolerance) << port << " " << lines->labels[s];
                EXPECT_NEAR(p0.y, e[1], tolerance) << port << " " << lines->labels[s];
                EXPECT_NEAR(p1.x, e[2], tolerance) << port << " " << lines->labels[s];
                EXPECT_NEAR(p1.y, e[3], tolerance) << port << " " << lines->labels[s];
            }
        }
}

TEST_F(LectureClip, CountersMatchTheLecturesCases) {
    for (const char* node : {"clip_cs", "clip_lb"}) {
        const NodeRun* run = nullptr;
        for (auto& r : result_.nodes)
            if (r.id == node)
                run = &r;
        ASSERT_TRUE(run);
        EXPECT_EQ(run->counters.at("primitives_in"), 6);
        EXPECT_EQ(run->counters.at("trivially_accepted"), 1); // CD
        EXPECT_EQ(run->counters.at("trivially_rejected"), 1); // KL
        EXPECT_EQ(run->counters.at("clipped"), 4);            // AB, EF, GH, IJ
        EXPECT_EQ(run->counters.at("primitives_out"), 5);
    }
}

} // namespace
} // namespace rf
