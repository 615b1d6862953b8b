// The work limits of the object-precision visibility stages from the command line:
// visibility.bsp estimates its tree before building it and refuses above max_estimated_seconds
// (bad input, exit code 2, naming the node, the estimate and the override) or warns above a
// sixth of it; visibility.painter warns before an overlap analysis that will stop at its cap.
#include "tests/cli/RunProcess.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rf::test::describe;
using rf::test::rasterflow;

using VisibilityLimits = rf::test::TempDirTest;

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// visibility.bsp estimates its tree before building it: above max_estimated_seconds it refuses
// as bad input naming the node, the estimate and the override; above a sixth of it, it warns on
// stderr (and in the node's notes) and runs.
TEST_F(VisibilityLimits, BspRefusesATreeEstimatedAboveItsLimitAndWarnsBelowIt) {
    const std::vector<std::string> bsp = {"run", "graphs/tradeoff_visibility.json", "--swap",
                                          "visibility=visibility.bsp"};
    auto args = bsp;
    args.insert(args.end(), {"--set", "sphere.level=6", "--set",
                             "visibility.max_estimated_seconds=5", "-o", tmp("refused")});
    auto r = rasterflow(args);
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.err.rfind("graphs/tradeoff_visibility.json:146:5: error: node \"visibility\" "
                          "(visibility.bsp): a BSP tree over 71634 triangles would take about ",
                          0),
              0u)
        << r.err;
    EXPECT_TRUE(contains(r.err, "a chain as a convex mesh gives), more than "
                                "max_estimated_seconds = 5; raise max_estimated_seconds (0: no "
                                "limit) or use visibility.zbuffer or visibility.raycast\n"))
        << r.err;
    EXPECT_FALSE(fs::exists(tmp("refused")));

    // Level 5: about 2 s estimated, a sixth of 6 s is 1 s.
    args = bsp;
    args.insert(args.end(), {"--set", "sphere.level=5", "--set",
                             "visibility.max_estimated_seconds=6", "-o", tmp("warned")});
    r = rasterflow(args);
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.err.rfind("warning: node \"visibility\" (visibility.bsp): a BSP tree over 19926 "
                          "triangles would take about ",
                          0),
              0u)
        << r.err;
    EXPECT_TRUE(contains(r.err, "; building it\n")) << r.err;
    auto stats = json::parse(rf::test::readText(tmp("warned") + "/stats.json"));
    const json& node = stats["nodes"]["visibility"];
    EXPECT_TRUE(contains(node["notes"][0].get<std::string>(), "; building it")) << node.dump();
    EXPECT_GT(node["counters"]["estimated_s"].get<double>(), 1.0) << node.dump();
    EXPECT_GT(node["counters"]["plane_tests"].get<double>(), 1e7) << node.dump();
}

// visibility.painter's work is bounded by its analysis cap; it says before the analysis when
// the estimate of its pair tests is over the cap (its counts will be partial) and runs.
TEST_F(VisibilityLimits, PainterWarnsWhenItsAnalysisWillStopAtTheCap) {
    auto r = rasterflow({"run", "graphs/tradeoff_visibility.json", "--swap",
                         "visibility=visibility.painter", "--set", "visibility.max_pair_tests=10",
                         "-o", tmp("capped")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.err.rfind("warning: node \"visibility\" (visibility.painter): the overlap "
                          "analysis of ",
                          0),
              0u)
        << r.err;
    EXPECT_TRUE(contains(r.err, "more than max_pair_tests = 10: it will stop there")) << r.err;
    auto stats = json::parse(rf::test::readText(tmp("capped") + "/stats.json"));
    const json& counters = stats["nodes"]["visibility"]["counters"];
    EXPECT_EQ(counters["analysis_capped"], 1.0) << counters.dump();
    EXPECT_GT(counters["candidate_pairs"].get<double>(), 40.0) << counters.dump();
    // Under the cap: no warning.
    r = rasterflow({"run", "graphs/tradeoff_visibility.json", "--swap",
                    "visibility=visibility.painter", "-o", tmp("full")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_FALSE(contains(r.err, "warning:")) << r.err;
}

} // namespace
