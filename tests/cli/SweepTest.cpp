// run --sweep: one frame per value into one folder, each frame byte-identical to a separate
// run with that value set, the stages the param does not change reused; bad sweeps exit 2.
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace rf::test {
namespace {

namespace fs = std::filesystem;
using SweepTest = TempDirTest;

TEST_F(SweepTest, EachFrameIsTheRunWithThatValueAndUnchangedStagesRunOnce) {
    auto r = rasterflow({"run", "graphs/default.json", "--sweep", "camera.fovy_deg=30:60:10",
                         "-o", tmp("sweep")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_NE(r.out.find("(3 frames of camera.fovy_deg: frame_0000.png ... frame_0002.png, "
                         "stats.json)"),
              std::string::npos)
        << r.out;
    const std::vector<std::string> values = {"30", "40", "50"}; // STOP left out
    for (size_t k = 0; k < values.size(); ++k) {
        auto one = rasterflow({"run", "graphs/default.json", "--set",
                               "camera.fovy_deg=" + values[k], "-o", tmp("one" + values[k])});
        ASSERT_EQ(one.exitCode, 0) << describe(one);
        EXPECT_EQ(readText(tmp("sweep") + "/frame_000" + std::to_string(k) + ".png"),
                  readText(tmp("one" + values[k]) + "/image.png"))
            << "frame " << k;
    }
    EXPECT_FALSE(fs::exists(tmp("sweep") + "/frame_0003.png"));
    auto stats = nlohmann::json::parse(readText(tmp("sweep") + "/stats.json"));
    const auto& frames = stats["sweep"]["frames"];
    ASSERT_EQ(frames.size(), 3u);
    EXPECT_EQ(frames[1]["value"], 40.0);
    EXPECT_EQ(frames[0]["reused"], nlohmann::json::array());
    // The mesh and its model transform do not depend on the camera: computed once.
    for (int k : {1, 2}) {
        const auto& reused = frames[k]["reused"];
        EXPECT_NE(std::find(reused.begin(), reused.end(), "mesh"), reused.end());
        EXPECT_NE(std::find(reused.begin(), reused.end(), "model"), reused.end());
        EXPECT_EQ(std::find(reused.begin(), reused.end(), "visibility"), reused.end());
    }
}

TEST_F(SweepTest, AListOfValuesAndBadSweeps) {
    auto r = rasterflow({"run", "tests/cli/graphs/small.json", "--sweep",
                         "camera.width=32,48", "-o", tmp("list")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(fs::exists(tmp("list") + "/frame_0000.png"));
    EXPECT_TRUE(fs::exists(tmp("list") + "/frame_0001.png"));
    for (const std::string bad : {"camera.fovy_deg=30:60:-10", "camera.fovy_deg=30:x:10",
                                   "fovy_deg=30:60:10", "camera.fovy_deg=30:60:0"}) {
        auto b = rasterflow({"run", "tests/cli/graphs/small.json", "--sweep", bad, "-o",
                             tmp("bad")});
        EXPECT_EQ(b.exitCode, 2) << bad << "\n" << describe(b);
        EXPECT_NE(b.err.find("--sweep " + bad + ": error: "), std::string::npos) << b.err;
        EXPECT_FALSE(fs::exists(tmp("bad")));
    }
    // A value the param refuses is a located error before any frame is written.
    auto refused = rasterflow({"run", "tests/cli/graphs/small.json", "--sweep",
                               "camera.width=32,-5", "-o", tmp("refused")});
    EXPECT_EQ(refused.exitCode, 2) << describe(refused);
    EXPECT_FALSE(fs::exists(tmp("refused")));
}

} // namespace
} // namespace rf::test
