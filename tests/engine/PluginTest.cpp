// The plugin loader: a third party's plugin loads and its node runs; broken ones are refused.
#include "core/engine/Engine.h"

#include <gtest/gtest.h>

namespace rf {
namespace {

std::string loadError(const std::string& file) {
    Registry registry;
    try {
        loadPlugin(registry, file);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(PluginTest, ExamplePluginLoadsAndItsNodeRuns) {
    Registry registry;
    loadPlugin(registry, RF_BUILD_DIR "/plugins/rfplugin_example.so");
    ASSERT_NE(registry.find("example.tint"), nullptr);
    EXPECT_EQ(registry.originOf("example.tint"), "plugin example (rfplugin_example.so)");

    // A producer node for the test: a 2×1 framebuffer of grey.
    NodeDecl source;
    source.type = "test.grey";
    source.outputs = {outPort("fb", "framebuffer", "grey")};
    source.execute = [](NodeContext& ctx) {
        ctx.setOutput("fb", std::make_shared<Framebuffer>(2, 1, Vec3f(0.5f)));
    };
    registry.add(source);
    std::vector<Diagnostic> diagnostics;
    Graph graph = parseGraph(parseLocatedJson(R"({"format": "rasterflow/1",
      "nodes": {"g": {"type": "test.grey"},
                "t": {"type": "example.tint", "params": {"tint": [1, 0.5, 0]}}},
      "links": [["g.fb", "t.framebuffer"]]})",
                                              "p.json"),
                             diagnostics);
    validateGraph(graph, registry, diagnostics);
    ASSERT_TRUE(diagnostics.empty());
    Plan plan = planGraph(graph, registry, {"t.framebuffer"}, false, diagnostics);
    RunResult result = executeGraph(graph, registry, plan, {});
    auto fb = std::dynamic_pointer_cast<const Framebuffer>(result.values.at("t.framebuffer"));
    ASSERT_TRUE(fb);
    EXPECT_EQ(fb->color[1], Vec3f(0.5f, 0.25f, 0.0f));
}

TEST(PluginTest, WrongAbiIsRefusedWithAMessage) {
    std::string file = RF_BUILD_DIR "/testplugins/BadAbiPlugin.so";
    EXPECT_EQ(loadError(file), file + ": error: plugin was built for plugin ABI version " +
                                   std::to_string(kPluginAbiVersion + 41) +
                                   ", this rasterflow needs version " +
                                   std::to_string(kPluginAbiVersion) + "; rebuild the plugin");
}

TEST(PluginTest, MissingOrForeignFilesAreRefused) {
    EXPECT_EQ(loadError("/nonexistent/x.so"),
              "/nonexistent/x.so: error: plugin file does not exist");
    std::string foreign = RF_BUILD_DIR "/testplugins/NotAPlugin.so";
    EXPECT_EQ(loadError(foreign),
              foreign + ": error: not a RasterFlow plugin (no rasterflow_plugin function)");
    std::string text = RF_SOURCE_DIR "/CMakeLists.txt";
    EXPECT_EQ(loadError(text).rfind(text + ": error: cannot load plugin: ", 0), 0u);
}

TEST(PluginTest, TheSameFileLoadedTwiceRegistersOnce) {
    Registry registry;
    loadPlugin(registry, RF_BUILD_DIR "/plugins/rfplugin_example.so");
    EXPECT_NO_THROW(loadPlugin(registry, RF_BUILD_DIR "/plugins/../plugins/rfplugin_example.so"));
    EXPECT_NE(registry.find("example.tint"), nullptr);
}

TEST(PluginTest, TypeRegisteredTwiceIsAnError) {
    Registry registry;
    loadPlugin(registry, RF_BUILD_DIR "/plugins/rfplugin_example.so");
    NodeDecl again;
    again.type = "example.tint";
    EXPECT_THROW(registry.add(again), InputError);
}

} // namespace
} // namespace rf
