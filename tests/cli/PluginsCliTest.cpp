// Plugins on the command line: a graph that names its plugins, --plugin NAME and --plugin-path,
// RASTERFLOW_PLUGIN_PATH, paths in a graph refused, a file named twice loaded once, and the
// hint for a node type a plugin on the path may provide.
#include "core/io/Png.h"
#include "tests/ScopedEnv.h"
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rf::test::describe;
using rf::test::rasterflow;
using rf::test::readText;
using rf::test::ScopedEnv;

const std::string kTint = "tests/cli/graphs/tint.json";       // names "example", uses example.tint
const std::string kPlugins = RF_BUILD_DIR "/plugins";         // rfplugin_example.so
const std::string kTestPlugins = RF_BUILD_DIR "/testplugins"; // rfplugin_testfiles.so

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// The graph of tint.json with its "plugins" entry replaced (nullopt: no "plugins" key).
std::string tintGraph(const std::optional<std::string>& pluginsJson) {
    auto graph = nlohmann::ordered_json::parse(readText(fs::path(RF_SOURCE_DIR) / kTint));
    graph.erase("plugins");
    if (pluginsJson)
        graph["plugins"] = nlohmann::ordered_json::parse(*pluginsJson);
    return graph.dump(2);
}

class PluginsCliTest : public rf::test::TempDirTest {};

TEST_F(PluginsCliTest, AGraphNamesItsPluginAndRunsWithThePluginPath) {
    const std::string out = tmp("tint");
    auto r = rasterflow({"run", kTint, "--plugin-path", kPlugins, "-o", out, "-q"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(fs::is_regular_file(out + "/tinted.png"));
    auto stats = nlohmann::json::parse(readText(out + "/stats.json"));
    EXPECT_EQ(stats["nodes"]["tint"]["type"], "example.tint");
}

// Per-pixel work in a plugin (plugins/example/cel.json): example.cel shades the z-buffer's G-buffer
// in crisp bands, while shade.deferred beside it gives back exactly the picture of default.json,
// whose z-buffer shades Phong itself.
TEST_F(PluginsCliTest, TheCelPluginShadesTheGBufferInBands) {
    const std::string out = tmp("cel"), reference = tmp("default");
    auto r =
        rasterflow({"run", "plugins/example/cel.json", "--plugin-path", kPlugins, "-o", out, "-q"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    r = rasterflow({"run", "graphs/default.json", "-o", reference, "-q"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(readText(out + "/phong.png"), readText(reference + "/image.png"));
    const auto colours = [](const rf::Image& image) {
        std::set<uint32_t> seen;
        for (size_t i = 0; i + 3 < image.rgba.size(); i += 4)
            seen.insert(uint32_t(image.rgba[i]) << 16 | uint32_t(image.rgba[i + 1]) << 8 |
                        image.rgba[i + 2]);
        return seen.size();
    };
    const rf::Image cel = rf::readPng(out + "/cel.png");
    const rf::Image phong = rf::readPng(out + "/phong.png");
    // Two lights of three bands each (and none), a highlight or not, the background: at most
    // 4 · 4 · 2 · 2 + 1 flat tones; Phong's smooth gradients have thousands.
    EXPECT_LE(colours(cel), 65u);
    EXPECT_GT(colours(phong), 2000u);
    auto stats = nlohmann::json::parse(readText(out + "/stats.json"));
    EXPECT_EQ(stats["nodes"]["cel"]["counters"]["shaded_pixels"],
              stats["nodes"]["phong"]["counters"]["shaded_pixels"]);
    EXPECT_GT(stats["nodes"]["cel"]["counters"]["shaded_pixels"].get<double>(), 50000.0);
}

TEST_F(PluginsCliTest, ThePluginPathCanComeFromTheEnvironment) {
    ScopedEnv env("RASTERFLOW_PLUGIN_PATH", tmp("missing") + ":" + kPlugins);
    auto r = rasterflow({"validate", kTint});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
}

TEST_F(PluginsCliTest, APluginNotOnThePathIsRefusedNamingEveryFolderSearched) {
    ScopedEnv env("RASTERFLOW_PLUGIN_PATH", "");
    auto r = rasterflow({"validate", kTint});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    const std::string bin = fs::canonical(RF_BIN_DIR).string();
    EXPECT_TRUE(contains(r.err, kTint +
                                    ":4:15: error: no plugin \"example\": "
                                    "rfplugin_example.so is not in any of " +
                                    bin + " (next to the executable), "))
        << r.err;
    EXPECT_TRUE(contains(r.err, " (the installed plugin folder, missing); add its folder with "
                                "--plugin-path DIR or RASTERFLOW_PLUGIN_PATH\n"))
        << r.err;
    // Its node type is not reported as unknown a second time, as if misspelt.
    EXPECT_TRUE(contains(r.err, kTint + ":13:28: error: node \"tint\": node type \"example.tint\" "
                                        "is unknown while plugin \"example\", which the graph "
                                        "names, is not loaded (above)\n"))
        << r.err;
}

TEST_F(PluginsCliTest, APathInAGraphIsNeverLoaded) {
    // A real plugin where the path points: refused all the same, so its node stays unknown.
    fs::copy_file(kPlugins + "/rfplugin_example.so", tmp_ / "evil.so");
    fs::create_directories(tmp_ / "graphs");
    const std::string relative = writeFile("graphs/relative.json", tintGraph("[\"../evil.so\"]"));
    auto r = rasterflow({"validate", relative});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "error: plugin \"../evil.so\": a graph names its plugins and "
                                "never gives a path (this one is " +
                                    tmp("evil.so") +
                                    "); write its name (\"evil\" for "
                                    "rfplugin_evil.so)"))
        << r.err;
    EXPECT_TRUE(contains(r.err, "unknown node type \"example.tint\"")) << r.err;

    const std::string absolute = writeFile("absolute.json", tintGraph("[\"/tmp/x.so\"]"));
    auto a = rasterflow({"run", absolute, "-o", tmp("out")});
    EXPECT_EQ(a.exitCode, 2) << describe(a);
    EXPECT_TRUE(contains(a.err, "error: plugin \"/tmp/x.so\": a graph names its plugins and never "
                                "gives a path (this one is /tmp/x.so)"))
        << a.err;
    EXPECT_FALSE(fs::exists(tmp("out")));
}

TEST_F(PluginsCliTest, TheSameFileNamedSeveralWaysLoadsOnce) {
    auto r = rasterflow({"run", kTint, "--plugin", "example", "--plugin",
                         kPlugins + "/rfplugin_example.so", "--plugin-path", kPlugins,
                         "--plugin-path", kPlugins + "/../plugins", "-o", tmp("once"), "-q"});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
}

TEST_F(PluginsCliTest, AnUnknownTypeSuggestsThePluginOnThePath) {
    const std::string graph = writeFile("unnamed.json", tintGraph(std::nullopt));
    auto r = rasterflow({"validate", graph, "--plugin-path", kPlugins});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "error: node \"tint\": unknown node type \"example.tint\": plugin "
                                "\"example\" (" +
                                    kPlugins +
                                    "/rfplugin_example.so) is on the plugin path but not loaded "
                                    "and may provide it: add \"plugins\": [\"example\"] to the "
                                    "graph, or run with --plugin example\n"))
        << r.err;
    auto fixed = rasterflow({"validate", graph, "--plugin-path", kPlugins, "--plugin", "example"});
    EXPECT_EQ(fixed.exitCode, 0) << describe(fixed);
}

TEST_F(PluginsCliTest, NodesTakesPluginNames) {
    auto r = rasterflow({"nodes", "--plugin", "example", "--plugin-path", kPlugins});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.out, "\nexample.tint — ")) << r.out;
    auto missing = rasterflow({"nodes", "--plugin-path", tmp("nowhere")});
    EXPECT_EQ(missing.exitCode, 2) << describe(missing);
    EXPECT_EQ(missing.err, "--plugin-path " + tmp("nowhere") + ": error: " + tmp("nowhere") +
                               " does not exist\n");
    auto file = rasterflow({"nodes", "--plugin", "build/nosuch/rfplugin_x.so"});
    EXPECT_EQ(file.exitCode, 2) << describe(file);
    EXPECT_EQ(file.err, fs::absolute(fs::path(RF_SOURCE_DIR) / "build/nosuch/rfplugin_x.so")
                                .lexically_normal()
                                .string() +
                            ": error: plugin file does not exist\n");
}

TEST_F(PluginsCliTest, EveryVerbWithPluginTakesPluginPath) {
    for (const char* verb : {"run", "validate", "explain", "compare", "nodes", "inspect"}) {
        auto r = rasterflow({verb, "--help"});
        EXPECT_EQ(r.exitCode, 0) << verb << describe(r);
        EXPECT_TRUE(contains(r.out, "--plugin ")) << verb;
        EXPECT_TRUE(contains(r.out, "--plugin-path")) << verb;
    }
}

// --- validate: the files nodes will read -----------------------------------------------------

/// A graph of the testfiles.reader node (tests/plugins/FileParamPlugin.cpp) reading `path`.
std::string readerGraph(const std::string& params) {
    return R"({
  "format": "rasterflow/1",
  "plugins": ["testfiles"],
  "nodes": {
    "reader": {"type": "testfiles.reader", "params": )" +
           params + R"(}
  }
})";
}

TEST_F(PluginsCliTest, ValidateChecksThatInputFilesExistAndAreFiles) {
    const std::string graph = writeFile("reader.json", readerGraph(R"({"path": "data.bin"})"));
    auto missing = rasterflow({"validate", graph, "--plugin-path", kTestPlugins});
    EXPECT_EQ(missing.exitCode, 2) << describe(missing);
    EXPECT_EQ(missing.err, graph + ":5:63: error: node \"reader\": param \"path\": file " +
                               tmp("data.bin") + " does not exist\n");

    fs::create_directories(tmp_ / "data.bin");
    auto folder = rasterflow({"validate", graph, "--plugin-path", kTestPlugins});
    EXPECT_EQ(folder.exitCode, 2) << describe(folder);
    EXPECT_EQ(folder.err, graph + ":5:63: error: node \"reader\": param \"path\": file " +
                              tmp("data.bin") + " is a folder, not a file\n");

    fs::remove(tmp_ / "data.bin");
    writeFile("data.bin", "1234");
    auto ok = rasterflow({"validate", graph, "--plugin-path", kTestPlugins});
    EXPECT_EQ(ok.exitCode, 0) << describe(ok);
    auto run = rasterflow({"run", graph, "--plugin-path", kTestPlugins, "-o", tmp("out"), "-q"});
    EXPECT_EQ(run.exitCode, 0) << describe(run);

    // An override names the file to check; a param the node will not read names none.
    auto set = rasterflow(
        {"validate", graph, "--plugin-path", kTestPlugins, "--set", "reader.path=other.bin"});
    EXPECT_EQ(set.exitCode, 2) << describe(set);
    EXPECT_TRUE(contains(set.err, "param \"path\": file " + tmp("other.bin") + " does not exist"))
        << set.err;
    const std::string unread = writeFile("unread.json", readerGraph(R"({"from": "none"})"));
    auto none = rasterflow({"validate", unread, "--plugin-path", kTestPlugins});
    EXPECT_EQ(none.exitCode, 0) << describe(none);
}

} // namespace
