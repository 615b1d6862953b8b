// The Mesa peer benchmark's scenes (bench/scenes) stay valid graphs with the settings the
// benchmark promises: 1920×1080, Gouraud shading, one point light, unorm24 depth.
#include "core/engine/Engine.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace rf {
namespace {

namespace fs = std::filesystem;

TEST(BenchScenes, ValidateWithTheBenchmarkSettings) {
    // Built only with the benchmarks (RASTERFLOW_BUILD_BENCH), which build this plugin.
    const fs::path benchPlugin = RF_BIN_DIR "/rfplugin_bench.so";
    Registry registry;
    loadPlugin(registry, RF_BIN_DIR "/rfplugin_nodes.so");
    loadPlugin(registry, benchPlugin);
    int scenes = 0;
    for (auto& entry : fs::directory_iterator(fs::path(RF_SOURCE_DIR) / "bench" / "scenes")) {
        if (entry.path().extension() != ".json")
            continue;
        SCOPED_TRACE(entry.path().string());
        ++scenes;
        std::vector<Diagnostic> diagnostics;
        const Graph graph = loadGraph(entry.path().string(), diagnostics);
        validateGraph(graph, registry, diagnostics);
        for (auto& d : diagnostics)
            ADD_FAILURE() << d.str();
        if (!diagnostics.empty())
            continue;
        auto params = [&](const std::string& id) {
            const int i = graph.findNode(id);
            EXPECT_GE(i, 0) << "no node " << id;
            const GraphNode& node = graph.nodes[size_t(std::max(i, 0))];
            return effectiveParams(node, *registry.find(node.type));
        };
        const Json camera = params("camera");
        EXPECT_EQ(camera["width"], 1920);
        EXPECT_EQ(camera["height"], 1080);
        EXPECT_EQ(params("lighting")["shading"], "gouraud");
        EXPECT_EQ(params("visibility")["depth_format"], "unorm24");
        const Json lights = params("lights")["lights"];
        ASSERT_EQ(lights.size(), 1u);
        EXPECT_EQ(lights[0]["type"], "point");
    }
    EXPECT_EQ(scenes, 5);
}

} // namespace
} // namespace rf
