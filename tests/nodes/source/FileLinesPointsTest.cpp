// source.lines and source.points reading a file (`file`): an OBJ polyline's segments and an
// OBJ's or PLY's points, exactly, in the space `space` names; `file` and the explicit list
// exclude each other.
#include "core/engine/Engine.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rf {
namespace {

using json = nlohmann::ordered_json;

class FileLinesPoints : public test::TempDirTest {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    /// A graph of one node `type` with `params`; its output `port`, or null with the
    /// validator's messages in `diagnostics`.
    ValuePtr source(const std::string& type, const json& params, const std::string& port,
                    std::vector<Diagnostic>& diagnostics) {
        const json graph{{"format", "rasterflow/1"},
                         {"nodes", {{"src", {{"type", type}, {"params", params}}}}},
                         {"links", json::array()}};
        Graph g = loadGraph(writeFile("g.json", graph.dump(1)), diagnostics);
        validateGraph(g, registry_, diagnostics);
        if (!diagnostics.empty())
            return nullptr;
        Plan plan = planGraph(g, registry_, {"src." + port}, false, diagnostics);
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        return executeGraph(g, registry_, plan, exec).values.at("src." + port);
    }

    static Registry registry_;
};
Registry FileLinesPoints::registry_;

TEST_F(FileLinesPoints, ObjPolylineOfFourVerticesIsThreeSegments) {
    writeFile("polyline.obj",
              "v 0.1 0.2 0.3\nv 10 20 0.5\nv -1e-3 4 2\nv 0x1p-3 0 1e3\nl 1 2 3 4\n");
    std::vector<Diagnostic> diagnostics;
    auto lines = std::dynamic_pointer_cast<const Lines>(
        source("source.lines", {{"file", "polyline.obj"}, {"space", "world"}, {"color", {1, 0, 0}}},
               "lines", diagnostics));
    ASSERT_TRUE(lines) << (diagnostics.empty() ? "" : diagnostics[0].str());
    EXPECT_EQ(lines->space, Space::World);
    ASSERT_EQ(lines->segmentCount(), 3u);
    const std::vector<Vec4> expected{{0.1, 0.2, 0.3, 1}, {10, 20, 0.5, 1},  {10, 20, 0.5, 1},
                                     {-0.001, 4, 2, 1},  {-0.001, 4, 2, 1}, {0.125, 0, 1000, 1}};
    EXPECT_EQ(lines->points, expected);
    EXPECT_EQ(lines->colors, (std::vector<Vec3>(3, Vec3(1, 0, 0))));
    EXPECT_EQ(lines->ids, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(FileLinesPoints, PointsFromAPlyPointCloudAndObjPointElements) {
    writeFile("cloud.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\n"
                           "property double y\nproperty double z\nproperty uchar red\n"
                           "property uchar green\nproperty uchar blue\nend_header\n"
                           "0.1 0.2 0.3 255 0 0\n4 5 6 0 0 255\n");
    std::vector<Diagnostic> diagnostics;
    auto cloud = std::dynamic_pointer_cast<const Points>(
        source("source.points", {{"file", "cloud.ply"}}, "points", diagnostics));
    ASSERT_TRUE(cloud);
    EXPECT_EQ(cloud->space, Space::Screen); // the node's default space
    EXPECT_EQ(cloud->positions, (std::vector<Vec4>{{0.1, 0.2, 0.3, 1}, {4, 5, 6, 1}}));
    EXPECT_EQ(cloud->colors, (std::vector<Vec3>{{1, 0, 0}, {0, 0, 1}}));

    writeFile("p.obj", "v 1 0 0\nv 0 1 0\nv 0 0 1\np 2 3\n");
    auto picked = std::dynamic_pointer_cast<const Points>(
        source("source.points", {{"file", "p.obj"}, {"color", {0, 1, 0}}}, "points", diagnostics));
    ASSERT_TRUE(picked);
    EXPECT_EQ(picked->positions, (std::vector<Vec4>{{0, 1, 0, 1}, {0, 0, 1, 1}}));
    EXPECT_EQ(picked->colors, (std::vector<Vec3>(2, Vec3(0, 1, 0))));
}

TEST_F(FileLinesPoints, TheExplicitListIsNotReadWithAFile) {
    std::vector<Diagnostic> diagnostics;
    source("source.lines",
           {{"file", "x.obj"}, {"segments", json::array({{{"from", {0, 0}}, {"to", {1, 1}}}})}},
           "lines", diagnostics);
    ASSERT_EQ(diagnostics.size(), 1u);
    EXPECT_NE(diagnostics[0].str().find("param \"segments\" is not read: only read when file is "
                                        "empty"),
              std::string::npos)
        << diagnostics[0].str();
    diagnostics.clear();
    source("source.points", {{"file", "x.obj"}, {"points", json::array({{{"at", {0, 0}}}})}},
           "points", diagnostics);
    ASSERT_EQ(diagnostics.size(), 1u);
    EXPECT_NE(diagnostics[0].str().find("param \"points\" is not read"), std::string::npos);
}

TEST_F(FileLinesPoints, ExplicitSegmentsStillWork) {
    std::vector<Diagnostic> diagnostics;
    auto lines = std::dynamic_pointer_cast<const Lines>(
        source("source.lines",
               {{"segments", json::array({{{"from", {0, 0}}, {"to", {1, 1}}, {"label", "AB"}}})}},
               "lines", diagnostics));
    ASSERT_TRUE(lines);
    EXPECT_EQ(lines->labels, (std::vector<std::string>{"AB"}));
}

} // namespace
} // namespace rf
