// Plugins by name: the plugin path, the names a graph gives (never a path), a file loaded once
// however often it is named, and the hint that names the plugin an unknown node type may be in.
#include "core/engine/Engine.h"
#include "core/engine/PluginPath.h"
#include "tests/ScopedEnv.h"
#include "tests/TempDirTest.h"
#include "tests/engine/FakeNodes.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace rf {
namespace {

namespace fs = std::filesystem;

const fs::path kExample = RF_BUILD_DIR "/plugins/rfplugin_example.so";

class PluginPathTest : public test::TempDirTest {
protected:
    /// A folder of this test holding a copy of the example plugin as rfplugin_NAME.so.
    fs::path folderWith(const std::string& folder, const std::string& name) {
        fs::path dir = tmp_ / folder;
        fs::create_directories(dir);
        fs::copy_file(kExample, dir / pluginFileName(name));
        return dir;
    }
    std::vector<std::string> messages(const std::vector<Diagnostic>& diagnostics) {
        std::vector<std::string> out;
        for (auto& d : diagnostics)
            out.push_back(d.str());
        return out;
    }
};

using test::ScopedEnv;

TEST(PluginNames, AreTheFileRfpluginNameSo) {
    EXPECT_EQ(pluginFileName("example"), "rfplugin_example.so");
    EXPECT_TRUE(isPluginFileName("rfplugin_example.so"));
    EXPECT_TRUE(isPluginFileName("rfplugin_my-nodes_2.so"));
    for (const char* file : {"rfplugin_.so", "example.so", "rfplugin_example.so.1",
                             "rfplugin_a.b.so", "librfplugin_x.so"})
        EXPECT_FALSE(isPluginFileName(file)) << file;
    EXPECT_EQ(pluginNameProblem("example"), "");
    EXPECT_NE(pluginNameProblem(""), "");
    EXPECT_NE(pluginNameProblem("a.so"), "");
    EXPECT_NE(pluginNameProblem("../x"), "");
}

TEST_F(PluginPathTest, FindsANameInTheFirstFolderThatHasIt) {
    fs::path first = folderWith("first", "alpha");
    fs::path second = folderWith("second", "alpha");
    folderWith("second", "beta");
    PluginPath path;
    path.add(first, "--plugin-path");
    path.add(second, "--plugin-path");
    path.add(first / ".", "again"); // the same folder once
    ASSERT_EQ(path.folders().size(), 2u);
    EXPECT_EQ(path.find("alpha"), first / "rfplugin_alpha.so");
    EXPECT_EQ(path.find("beta"), second / "rfplugin_beta.so");
    EXPECT_EQ(path.find("gamma"), std::nullopt);
    EXPECT_EQ(path.find("../second/rfplugin_beta"), std::nullopt); // names only
    auto available = path.available();
    ASSERT_EQ(available.size(), 2u);
    EXPECT_EQ(available.at("alpha"), first / "rfplugin_alpha.so");
}

TEST_F(PluginPathTest, ANameNotFoundListsEveryFolderSearchedInFull) {
    fs::path dir = folderWith("plugins", "example");
    PluginPath path;
    path.add(dir, "--plugin-path");
    path.add(tmp_ / "nowhere", "RASTERFLOW_PLUGIN_PATH");
    EXPECT_EQ(path.notFound("exampel"),
              "no plugin \"exampel\" (did you mean \"example\"?): rfplugin_exampel.so is not in "
              "any of " +
                  dir.string() + " (--plugin-path), " + (tmp_ / "nowhere").string() +
                  " (RASTERFLOW_PLUGIN_PATH, missing); add its folder with --plugin-path DIR or "
                  "RASTERFLOW_PLUGIN_PATH");
}

TEST_F(PluginPathTest, SearchPathIsOptionsThenEnvironmentThenDefaults) {
    fs::path option = folderWith("option", "a");
    fs::path env = folderWith("env", "b");
    ScopedEnv scoped("RASTERFLOW_PLUGIN_PATH", env.string() + "::" + tmp("missing"));
    PluginPath path = pluginSearchPath(tmp_ / "bin", {option.string()});
    std::vector<std::string> origins;
    std::vector<fs::path> dirs;
    for (auto& f : path.folders()) {
        origins.push_back(f.origin);
        dirs.push_back(f.dir);
    }
    EXPECT_EQ(origins, (std::vector<std::string>{"--plugin-path", "RASTERFLOW_PLUGIN_PATH",
                                                 "RASTERFLOW_PLUGIN_PATH", "next to the executable",
                                                 "the installed plugin folder"}));
    EXPECT_EQ(dirs[0], option);
    EXPECT_EQ(dirs[1], env);
    EXPECT_EQ(dirs[3], tmp_ / "bin");
    EXPECT_EQ(dirs[4], defaultPluginFolders(tmp_ / "bin").back());
    EXPECT_EQ(dirs[4], (tmp_ / "lib/rasterflow/plugins"));
}

TEST_F(PluginPathTest, APluginPathOptionMustBeAFolder) {
    try {
        pluginSearchPath(tmp_, {tmp("nope")});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--plugin-path " + tmp("nope") + ": error: " + tmp("nope") + " does not exist");
    }
    try {
        pluginSearchPath(tmp_, {kExample.string()});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "--plugin-path " + kExample.string() +
                                             ": error: " + kExample.string() +
                                             " is not a folder (--plugin-path takes folders; "
                                             "load a file with --plugin FILE)");
    }
}

TEST_F(PluginPathTest, TheEnvironmentVariableListsFoldersNotFiles) {
    ScopedEnv scoped("RASTERFLOW_PLUGIN_PATH", kExample.string());
    try {
        pluginSearchPath(tmp_, {});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "RASTERFLOW_PLUGIN_PATH: error: " + kExample.string() +
                                             " is a file; the variable lists folders to look "
                                             "plugin names up in (load a file with --plugin FILE)");
    }
}

TEST_F(PluginPathTest, TheSameFileLoadsOnceHoweverItIsNamed) {
    fs::path dir = folderWith("plugins", "example");
    fs::create_symlink(dir / "rfplugin_example.so", tmp_ / "link.so");
    Registry registry;
    loadPlugin(registry, dir / "rfplugin_example.so");
    loadPlugin(registry, dir / "." / "rfplugin_example.so");
    loadPlugin(registry, tmp_ / "link.so");
    PluginPath path;
    path.add(dir, "--plugin-path");
    loadPluginArgument(registry, path, "example");
    std::vector<Diagnostic> diagnostics;
    Graph graph = test::graphFromText(
        R"({"format": "rasterflow/1", "plugins": ["example", "example"], "nodes": {}})",
        diagnostics);
    loadGraphPlugins(registry, graph, path, diagnostics);
    EXPECT_TRUE(diagnostics.empty()) << messages(diagnostics).front();
    EXPECT_NE(registry.find("example.tint"), nullptr);
}

TEST_F(PluginPathTest, TwoFilesRegisteringOneTypeAreRefusedNamingBothInFull) {
    fs::path a = folderWith("a", "example") / "rfplugin_example.so";
    fs::path b = folderWith("b", "example") / "rfplugin_example.so";
    Registry registry;
    loadPlugin(registry, a);
    try {
        loadPlugin(registry, b);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "node type \"example.tint\" is registered twice: by plugin example (" +
                      a.string() + ") and by plugin example (" + b.string() + ")");
    }
}

TEST_F(PluginPathTest, APluginArgumentIsAFileWithASlashOrSoElseAName) {
    PluginPath path;
    path.add(folderWith("plugins", "example"), "--plugin-path");
    Registry byName;
    loadPluginArgument(byName, path, "example");
    EXPECT_NE(byName.find("example.tint"), nullptr);
    Registry byFile;
    loadPluginArgument(byFile, path, kExample.string());
    EXPECT_NE(byFile.find("example.tint"), nullptr);
    Registry missing;
    try {
        loadPluginArgument(missing, path, "nosuch");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "--plugin nosuch: error: " + path.notFound("nosuch"));
    }
    try {
        loadPluginArgument(missing, path, "no such");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--plugin no such: error: a plugin name uses only letters, digits, _ and - "
                  "(or give a file: a path with a '/' or ending in .so)");
    }
}

TEST_F(PluginPathTest, AGraphNamesPluginsAndNeverGivesAPath) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = test::graphFromText(R"({"format": "rasterflow/1",
      "plugins": ["example", "../evil.so", "/tmp/x.so", "sub/rfplugin_y.so", "rfplugin_z.so",
                  "a b", "..", 7],
      "nodes": {}})",
                                      diagnostics);
    ASSERT_EQ(graph.plugins.size(), 1u);
    EXPECT_EQ(graph.plugins[0].name, "example");
    EXPECT_EQ(graph.plugins[0].loc.str(), "test.json:2:19");
    const std::string tail =
        " and put its folder on the plugin path (--plugin-path DIR or RASTERFLOW_PLUGIN_PATH)";
    const fs::path cwd = fs::current_path();
    EXPECT_EQ(messages(diagnostics),
              (std::vector<std::string>{
                  "test.json:2:30: error: plugin \"../evil.so\": a graph names its plugins and "
                  "never gives a path (this one is " +
                      (cwd.parent_path() / "evil.so").string() +
                      "); write its name (\"evil\" for rfplugin_evil.so)" + tail,
                  "test.json:2:44: error: plugin \"/tmp/x.so\": a graph names its plugins and "
                  "never gives a path (this one is /tmp/x.so); write its name (\"x\" for "
                  "rfplugin_x.so)" +
                      tail,
                  "test.json:2:57: error: plugin \"sub/rfplugin_y.so\": a graph names its "
                  "plugins and never gives a path (this one is " +
                      (cwd / "sub/rfplugin_y.so").string() +
                      "); write its name (\"y\" for rfplugin_y.so)" + tail,
                  "test.json:2:78: error: plugin \"rfplugin_z.so\": a graph names its plugins "
                  "and never gives a file name; write its name (\"z\" for rfplugin_z.so)" +
                      tail,
                  "test.json:3:19: error: plugin \"a b\": a plugin name uses only letters, "
                  "digits, _ and -",
                  "test.json:3:26: error: plugin \"..\": a graph names its plugins and never "
                  "gives a path (this one is " +
                      cwd.parent_path().string() + "); write its name" + tail,
                  "test.json:3:32: error: plugin 8: expected a plugin name (a string), got a "
                  "number"}));
}

TEST_F(PluginPathTest, PluginsMustBeAnArray) {
    std::vector<Diagnostic> diagnostics;
    test::graphFromText(R"({"format": "rasterflow/1", "plugins": "example", "nodes": {}})",
                        diagnostics);
    EXPECT_EQ(messages(diagnostics),
              std::vector<std::string>{"test.json:1:39: error: \"plugins\" must be an array of "
                                       "plugin names, got a string"});
}

TEST_F(PluginPathTest, AGraphsPluginNotFoundOrBrokenIsAnErrorAtItsName) {
    fs::path dir = tmp_ / "plugins";
    fs::create_directories(dir);
    fs::copy_file(RF_BUILD_DIR "/testplugins/NotAPlugin.so", dir / "rfplugin_broken.so");
    PluginPath path;
    path.add(dir, "--plugin-path");
    std::vector<Diagnostic> diagnostics;
    Graph graph = test::graphFromText(R"({"format": "rasterflow/1",
      "plugins": ["nosuch", "broken"], "nodes": {}})",
                                      diagnostics);
    Registry registry;
    loadGraphPlugins(registry, graph, path, diagnostics);
    EXPECT_EQ(
        messages(diagnostics),
        (std::vector<std::string>{
            "test.json:2:19: error: " + path.notFound("nosuch"),
            "test.json:2:29: error: plugin \"broken\": " + (dir / "rfplugin_broken.so").string() +
                ": not a RasterFlow plugin (no rasterflow_plugin function)"}));
}

TEST_F(PluginPathTest, AnUnknownTypeNamesThePluginOnThePathThatMayProvideIt) {
    fs::path dir = folderWith("plugins", "example");
    PluginPath path;
    path.add(dir, "--plugin-path");
    Registry registry;
    test::registerFakeNodes(registry);
    registry.setAvailablePlugins(path.available());
    const std::string graph = R"({"format": "rasterflow/1",
      "nodes": {"t": {"type": "example.tint"}, "u": {"type": "other.node"}}})";
    EXPECT_EQ(test::problems(registry, graph),
              (std::vector<std::string>{
                  "test.json:2:31: error: node \"t\": unknown node type \"example.tint\": plugin "
                  "\"example\" (" +
                      (dir / "rfplugin_example.so").string() +
                      ") is on the plugin path but not loaded and may provide it: add "
                      "\"plugins\": [\"example\"] to the graph, or run with --plugin example",
                  "test.json:2:62: error: node \"u\": unknown node type \"other.node\" "
                  "(rasterflow nodes lists them)"}));
    // Once loaded, a misspelt type of that plugin gets the usual "did you mean".
    loadPlugin(registry, dir / "rfplugin_example.so");
    EXPECT_EQ(test::problems(registry, R"({"format": "rasterflow/1",
      "nodes": {"t": {"type": "example.tnit"}}})"),
              std::vector<std::string>{"test.json:2:31: error: node \"t\": unknown node type "
                                       "\"example.tnit\" (did you mean \"example.tint\"?)"});
}

TEST(GraphPlugins, AreWrittenInTheCanonicalForm) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = test::graphFromText(
        R"({"format": "rasterflow/1", "plugins": ["example"], "nodes": {}})", diagnostics);
    Registry registry;
    EXPECT_EQ(graph.canonical(registry)["plugins"], Json::array({"example"}));
    Graph none = test::graphFromText(R"({"format": "rasterflow/1", "nodes": {}})", diagnostics);
    EXPECT_FALSE(none.canonical(registry).contains("plugins"));
}

} // namespace
} // namespace rf
