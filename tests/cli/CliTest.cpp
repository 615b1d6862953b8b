// End-to-end tests of the rasterflow command line: the executable is run as a child process
// from the repository root, and its exit code, stdout, stderr and output folder are checked.
#include "core/engine/Registry.h"
#include "core/io/Png.h"
#include "tests/Requires.h"
#include "tests/cli/RunProcess.h"
#include "tests/TempDirTest.h"

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rf::test::describe;
using rf::test::ProcessResult;
using rf::test::rasterflow;
using rf::test::readText;

// Graphs of this suite, relative to the repository root (the child's working folder).
const std::string kSmall = "tests/cli/graphs/small.json";              // 8 nodes, all run
const std::string kPruned = "tests/cli/graphs/pruned.json";            // + spare, camera2 unread
const std::string kMissingMesh = "tests/cli/graphs/missing_mesh.json"; // fails at run time

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

class CliTest : public rf::test::TempDirTest {
protected:
    /// Names in this test's folder (hidden ones included), sorted.
    std::vector<std::string> tmpEntries() const {
        std::vector<std::string> names;
        for (auto& e : fs::directory_iterator(tmp_))
            names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
};

json readJson(const fs::path& file) { return json::parse(readText(file)); }

/// The "type — brief" header lines of `rasterflow nodes`.
std::set<std::string> typesInTextListing(const std::string& text) {
    std::set<std::string> types;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);)
        if (!line.empty() && line[0] != ' ')
            types.insert(line.substr(0, line.find(' ')));
    return types;
}

// --- nodes -------------------------------------------------------------------------------

TEST_F(CliTest, NodesJsonDescribesEveryNodeType) {
    auto r = rasterflow({"nodes", "--json"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.err, "");
    json doc;
    ASSERT_NO_THROW(doc = json::parse(r.out)) << r.out;
    ASSERT_TRUE(doc.is_object());
    EXPECT_EQ(doc.at("format"), "rasterflow/1");
    const json& nodes = doc.at("nodes");
    ASSERT_TRUE(nodes.is_array());

    std::set<std::string> types;
    for (auto& node : nodes) {
        const std::string type = node.at("type");
        SCOPED_TRACE(type);
        EXPECT_TRUE(types.insert(type).second) << "listed twice";
        EXPECT_FALSE(node.at("doc").get<std::string>().empty());
        EXPECT_TRUE(node.at("sink").is_boolean());
        for (const char* side : {"inputs", "outputs"}) {
            for (auto& port : node.at(side)) {
                SCOPED_TRACE(std::string(side) + " " + port.value("name", "?"));
                EXPECT_FALSE(port.at("name").get<std::string>().empty());
                const std::string portType = port.at("type");
                EXPECT_FALSE(port.at("doc").get<std::string>().empty());
                EXPECT_TRUE(port.at("optional").is_boolean());
                EXPECT_TRUE(port.at("repeatable").is_boolean());
                // Geometry ports carry their space, and the type string says the same.
                auto at = portType.find('@');
                if (at != std::string::npos) {
                    ASSERT_TRUE(port.contains("space")) << portType;
                    EXPECT_EQ(port.at("space"), portType.substr(at + 1));
                    EXPECT_EQ(port.at("kind"), portType.substr(0, at));
                } else {
                    EXPECT_FALSE(port.contains("space")) << portType;
                }
            }
        }
        // A node that is not a sink produces something.
        if (!node.at("sink").get<bool>()) {
            EXPECT_FALSE(node.at("outputs").empty());
        }
        std::set<std::string> paramNames;
        for (auto& param : node.at("params")) {
            const std::string name = param.at("name");
            SCOPED_TRACE("param " + name);
            EXPECT_TRUE(paramNames.insert(name).second) << "declared twice";
            EXPECT_FALSE(param.at("type").get<std::string>().empty());
            EXPECT_TRUE(param.contains("default"));
            EXPECT_FALSE(param.at("doc").get<std::string>().empty());
            if (param.contains("choices")) {
                auto choices = param.at("choices").get<std::vector<std::string>>();
                EXPECT_FALSE(choices.empty());
                EXPECT_NE(std::find(choices.begin(), choices.end(),
                                    param.at("default").get<std::string>()),
                          choices.end())
                    << "the default is not one of the choices";
            }
        }
    }

    // The built-in catalogue, with the spaces of the pipeline's main path.
    for (const char* type :
         {"source.mesh", "transform.model", "scene.merge", "geometry.normals", "scene.camera",
          "scene.lights", "shade.lighting", "transform.view", "transform.projection",
          "transform.viewport", "visibility.zbuffer", "sink.image"})
        EXPECT_TRUE(types.count(type)) << type << " missing from nodes --json";
    auto find = [&](const std::string& type) {
        for (auto& n : nodes)
            if (n.at("type") == type)
                return n;
        return json();
    };
    auto portType = [&](const std::string& type, const char* side, const std::string& port) {
        const json node = find(type);
        for (auto& p : node.at(side))
            if (p.at("name") == port)
                return p.at("type").get<std::string>();
        return std::string("(none)");
    };
    // The space of source.mesh's output is the one its param "space" names (object unless
    // told).
    EXPECT_EQ(portType("source.mesh", "outputs", "mesh"), "mesh@any");
    EXPECT_EQ(find("source.mesh").at("outputs").at(0).at("space_param"), "space");
    EXPECT_EQ(portType("transform.model", "inputs", "mesh"), "mesh@object");
    EXPECT_EQ(portType("transform.model", "outputs", "mesh"), "mesh@world");
    EXPECT_EQ(portType("transform.view", "outputs", "mesh"), "mesh@camera");
    EXPECT_EQ(portType("transform.projection", "inputs", "mesh"), "mesh@camera");
    EXPECT_EQ(portType("transform.projection", "outputs", "mesh"), "mesh@clip");
    EXPECT_EQ(portType("transform.viewport", "outputs", "mesh"), "mesh@screen");
    EXPECT_EQ(portType("visibility.zbuffer", "inputs", "mesh"), "mesh@screen");
    EXPECT_EQ(portType("visibility.zbuffer", "outputs", "framebuffer"), "framebuffer");
    EXPECT_TRUE(find("sink.image").at("sink").get<bool>());
    // Defaults are the declared values, e.g. the camera's 640 × 480.
    const json camera = find("scene.camera");
    for (auto& p : camera.at("params")) {
        if (p.at("name") == "width") {
            EXPECT_EQ(p.at("default"), 640);
        }
        if (p.at("name") == "height") {
            EXPECT_EQ(p.at("default"), 480);
        }
    }

    // The text listing names the same types.
    auto text = rasterflow({"nodes"});
    ASSERT_EQ(text.exitCode, 0) << describe(text);
    EXPECT_EQ(typesInTextListing(text.out), types);
}

// --- validate ----------------------------------------------------------------------------

TEST_F(CliTest, ValidateAcceptsAGoodGraph) {
    auto r = rasterflow({"validate", kSmall});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.out, kSmall + ": ok (8 nodes, 10 links)\n");
    EXPECT_EQ(r.err, "");
}

TEST_F(CliTest, ValidateAcceptsTheDefaultGraph) {
    auto r = rasterflow({"validate", "graphs/default.json"});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.err, "");
}

TEST_F(CliTest, ABrokenTextureIsABadInputNamingTheFileOnce) {
    const std::string broken = tmp("broken.png");
    std::ofstream(broken) << "not a PNG";
    auto r = rasterflow({"run", "graphs/tradeoff_texture_filter.json", "--set",
                         "texture.file=\"" + broken + "\"", "-o", tmp("out")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("node \"texture\" (shade.texture): " + broken + ": not a PNG file"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find(broken + ": " + broken), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp("out")));
}

TEST_F(CliTest, ValidateRefusesAParamTheNodeWillNotRead) {
    // graphs/default.json's mesh is a torus: the cube's and grid's edge is not read.
    auto r = rasterflow({"validate", "graphs/default.json", "--set", "mesh.size=5"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.err, "--set mesh.size=5: error: node \"mesh\": param \"size\" is not read: only "
                     "read when shape is \"cube\" or \"grid\" (shape is \"torus\")\n");
    // Switching the shape on the command line leaves the file's torus params out, with a note.
    r = rasterflow({"run", "graphs/default.json", "--set", "mesh.shape=cube", "-o", tmp("cube")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    auto stats = json::parse(rf::test::readText(tmp("cube") + "/stats.json"));
    EXPECT_EQ(stats["nodes"]["mesh"]["notes"][0],
              "param \"radii\" left out: only read when shape is \"torus\" (shape is \"cube\")");
}

TEST_F(CliTest, AnUnknownVerbGetsASuggestion) {
    auto r = rasterflow({"rn", "graphs/default.json"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.err.rfind("error: unknown verb \"rn\" (did you mean \"run\"?); the verbs are ", 0),
              0u)
        << r.err;
}

TEST_F(CliTest, ValidateMissingGraphFileExits2) {
    auto r = rasterflow({"validate", "tests/cli/graphs/no-such-graph.json"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "tests/cli/graphs/no-such-graph.json: error: cannot open file\n");
}

TEST_F(CliTest, ValidateAFolderExits2) {
    auto r = rasterflow({"validate", "tests/cli/graphs"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "tests/cli/graphs: error: is a folder, not a graph file\n");
}

TEST_F(CliTest, ValidateRefusesAMissingMeshFileWithItsFullPath) {
    auto r = rasterflow({"validate", kMissingMesh});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, kMissingMesh + ":5:79: error: node \"mesh\": param \"path\": file " +
                         (fs::path(RF_SOURCE_DIR) / "tests/cli/graphs/no-such-mesh.obj").string() +
                         " does not exist\n");
}

/// A graph reading the mesh file `path` (relative to the graph), for the validate tests.
std::string meshFileGraph(const std::string& path) {
    return R"({"format": "rasterflow/1", "nodes": {
  "mesh": {"type": "source.mesh", "params": {"shape": "file", "path": ")" +
           path + R"("}},
  "model": {"type": "transform.model"}, "camera": {"type": "scene.camera"},
  "view": {"type": "transform.view"}, "projection": {"type": "transform.projection"},
  "viewport": {"type": "transform.viewport"}, "visibility": {"type": "visibility.zbuffer"},
  "image": {"type": "sink.image"}},
 "links": [["mesh.mesh", "model.mesh"], ["model.mesh", "view.mesh"], ["camera.camera", "view.camera"],
  ["view.mesh", "projection.mesh"], ["camera.camera", "projection.camera"],
  ["projection.mesh", "viewport.mesh"], ["camera.camera", "viewport.camera"],
  ["viewport.mesh", "visibility.mesh"], ["camera.camera", "visibility.camera"],
  ["visibility.framebuffer", "image.image"]]})";
}

TEST_F(CliTest, ValidateChecksMeshFilesWithoutReadingTheirTriangles) {
    // A folder where the file should be.
    fs::create_directories(tmp_ / "folder.obj");
    const std::string folder = writeFile("folder.json", meshFileGraph("folder.obj"));
    auto f = rasterflow({"validate", folder});
    EXPECT_EQ(f.exitCode, 2) << describe(f);
    EXPECT_EQ(f.err, folder + ":2:71: error: node \"mesh\": param \"path\": file " +
                         tmp("folder.obj") + " is a folder, not a file\n");

    // A file that exists but is not a mesh: validate does not parse it (no node runs), run does.
    writeFile("garbage.obj", "this is not an OBJ file\n");
    const std::string garbage = writeFile("garbage.json", meshFileGraph("garbage.obj"));
    auto v = rasterflow({"validate", garbage});
    EXPECT_EQ(v.exitCode, 0) << describe(v);
    EXPECT_EQ(v.err, "");
    auto r = rasterflow({"run", garbage, "-o", tmp("out")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_FALSE(fs::exists(tmp("out")));

    // A file without read permission (root reads anything: checked for other users).
    if (::geteuid() != 0) {
        writeFile("locked.obj", "v 0 0 0\n");
        fs::permissions(tmp_ / "locked.obj", fs::perms::none);
        const std::string locked = writeFile("locked.json", meshFileGraph("locked.obj"));
        auto l = rasterflow({"validate", locked});
        fs::permissions(tmp_ / "locked.obj", fs::perms::owner_all);
        EXPECT_EQ(l.exitCode, 2) << describe(l);
        EXPECT_EQ(l.err, locked + ":2:71: error: node \"mesh\": param \"path\": file " +
                             tmp("locked.obj") + " cannot be read: Permission denied\n");
    }
}

// --- run ---------------------------------------------------------------------------------

// The lecture's decimal depth example (graphs/depth_decimal.json): with three digits face B,
// drawn second, covers A over their whole 48 × 32 overlap although A is nearer; with five
// digits every fragment of B there fails the test.
TEST_F(CliTest, DecimalDepthInvertsVisibilityAtThreeDigitsNotFive) {
    const std::string out = tmp("decimal");
    auto r = rasterflow({"run", "graphs/depth_decimal.json", "-o", out, "-q"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    const json nodes = readJson(out + "/stats.json").at("nodes");
    const json three = nodes.at("three_digits").at("counters");
    const json five = nodes.at("five_digits").at("counters");
    const double overlap = 48 * 32;
    EXPECT_EQ(three.at("overdraw").get<double>(), overlap);
    EXPECT_EQ(three.at("depth_passed").get<double>(), three.at("depth_tests").get<double>());
    EXPECT_EQ(five.at("overdraw").get<double>(), 0.0);
    EXPECT_EQ(five.at("depth_tests").get<double>() - five.at("depth_passed").get<double>(),
              overlap);
}

TEST_F(CliTest, RunWritesSinkOutputsAndStats) {
    const std::string out = tmp("small");
    auto r = rasterflow({"run", kSmall, "-o", out});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(contains(r.out, "wrote " + out + "/")) << r.out;
    EXPECT_TRUE(fs::is_regular_file(out + "/image.png"));
    EXPECT_GT(fs::file_size(out + "/image.png"), 0u);
    // Nothing but the output folder is left behind (no staging folder).
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{"small"});

    json stats = readJson(out + "/stats.json");
    EXPECT_EQ(stats.at("graph"), kSmall);
    EXPECT_EQ(stats.at("threads"), 1);
    const json& nodes = stats.at("nodes");
    EXPECT_EQ(nodes.size(), 8u);
    for (auto& [id, node] : nodes.items()) {
        SCOPED_TRACE(id);
        EXPECT_EQ(node.at("ran"), true);
        EXPECT_TRUE(node.contains("why"));
        EXPECT_FALSE(node.contains("pruned"));
        EXPECT_GE(node.at("ms").get<double>(), 0.0);
    }
    EXPECT_EQ(nodes.at("visibility").at("type"), "visibility.zbuffer");
    EXPECT_EQ(nodes.at("image").at("why"), "sink");
    // The order respects every link of the graph.
    auto order = stats.at("order").get<std::vector<std::string>>();
    ASSERT_EQ(order.size(), 8u);
    auto pos = [&](const std::string& id) {
        return std::find(order.begin(), order.end(), id) - order.begin();
    };
    json graph = readJson(fs::path(RF_SOURCE_DIR) / kSmall);
    for (auto& link : graph.at("links")) {
        std::string from = link[0], to = link[1];
        EXPECT_LT(pos(from.substr(0, from.find('.'))), pos(to.substr(0, to.find('.'))))
            << from << " -> " << to;
    }
}

TEST_F(CliTest, RunQuietPrintsNothing) {
    auto r = rasterflow({"run", kSmall, "-q", "-o", tmp("quiet")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(fs::is_regular_file(tmp("quiet") + "/stats.json"));
}

TEST_F(CliTest, RunMarksUnreadNodesAsPruned) {
    const std::string out = tmp("pruned");
    auto r = rasterflow({"run", kPruned, "-o", out});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json stats = readJson(out + "/stats.json");
    const json& nodes = stats.at("nodes");
    ASSERT_EQ(nodes.size(), 10u);
    for (const char* id : {"spare", "camera2"}) {
        SCOPED_TRACE(id);
        const json& node = nodes.at(id);
        EXPECT_EQ(node.at("ran"), false);
        ASSERT_TRUE(node.contains("pruned"));
        EXPECT_EQ(node.at("pruned"), "not needed: no sink or probe reads its outputs");
        EXPECT_FALSE(node.contains("ms"));
        EXPECT_FALSE(node.contains("why"));
    }
    EXPECT_EQ(nodes.at("spare").at("type"), "geometry.normals");
    auto order = stats.at("order").get<std::vector<std::string>>();
    EXPECT_EQ(order.size(), 8u);
    EXPECT_EQ(std::count(order.begin(), order.end(), "spare"), 0);
    EXPECT_EQ(nodes.at("model").at("ran"), true);
}

TEST_F(CliTest, RunNoPruneRunsEveryNode) {
    const std::string out = tmp("all");
    auto r = rasterflow({"run", kPruned, "--no-prune", "-o", out});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json stats = readJson(out + "/stats.json");
    for (auto& [id, node] : stats.at("nodes").items()) {
        SCOPED_TRACE(id);
        EXPECT_EQ(node.at("ran"), true);
    }
    EXPECT_EQ(stats.at("nodes").at("camera2").at("why"), "--no-prune");
    EXPECT_EQ(stats.at("order").size(), 10u);
}

TEST_F(CliTest, RunPrunedAndUnprunedImagesAreIdentical) {
    ASSERT_EQ(rasterflow({"run", kPruned, "-o", tmp("a")}).exitCode, 0);
    ASSERT_EQ(rasterflow({"run", kPruned, "--no-prune", "-o", tmp("b")}).exitCode, 0);
    EXPECT_EQ(readText(tmp("a") + "/image.png"), readText(tmp("b") + "/image.png"));
}

TEST_F(CliTest, RunTimeInputErrorExits2AndLeavesNoOutputFolder) {
    const std::string out = tmp("failed");
    auto r = rasterflow({"run", kMissingMesh, "-o", out});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    // Names the graph location, the node, its type and the file it could not read.
    EXPECT_EQ(r.err, kMissingMesh + ":5:5: error: node \"mesh\" (source.mesh): "
                                    "tests/cli/graphs/no-such-mesh.obj: file not found\n");
    // No output folder and no half-written staging folder.
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{});
}

TEST_F(CliTest, FailingRunKeepsAnExistingOutputFolder) {
    const std::string out = tmp("previous");
    fs::create_directories(out);
    std::ofstream(out + "/keep.txt") << "from an earlier run\n";
    auto r = rasterflow({"run", kMissingMesh, "-o", out});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(readText(out + "/keep.txt"), "from an earlier run\n");
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{"previous"});
}

TEST_F(CliTest, FailingRunWithTrailingSlashKeepsAnExistingOutputFolder) {
    const std::string out = tmp("previous");
    fs::create_directories(out);
    std::ofstream(out + "/keep.txt") << "mine\n";
    auto r = rasterflow({"run", kMissingMesh, "-o", out + "/"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(readText(out + "/keep.txt"), "mine\n");
    // A folder of someone else's files is never replaced, even by a run that succeeds.
    auto refused = rasterflow({"run", kSmall, "-o", out + "/"});
    EXPECT_EQ(refused.exitCode, 2) << describe(refused);
    EXPECT_NE(refused.err.find("not a RasterFlow run"), std::string::npos) << describe(refused);
    EXPECT_EQ(readText(out + "/keep.txt"), "mine\n");
    // A trailing slash names the same folder; an earlier run's output is replaced.
    const std::string fresh = tmp("fresh");
    auto ok = rasterflow({"run", kSmall, "-o", fresh + "/"});
    EXPECT_EQ(ok.exitCode, 0) << describe(ok);
    EXPECT_TRUE(fs::is_regular_file(fresh + "/stats.json"));
    auto again = rasterflow({"run", kSmall, "-o", fresh + "/"});
    EXPECT_EQ(again.exitCode, 0) << describe(again);
    EXPECT_EQ(tmpEntries(), (std::vector<std::string>{"fresh", "previous"}));
}

TEST_F(CliTest, RunIntoTheCurrentFolderDoesNotDeleteIt) {
    std::ofstream(tmp("precious.txt")) << "do not delete\n";
    auto r =
        rf::test::runProcess(rf::test::rasterflowExe(),
                             {"run", std::string(RF_SOURCE_DIR) + "/" + kSmall, "-o", "."}, tmp_);
    EXPECT_EQ(readText(tmp("precious.txt")), "do not delete\n");
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("must not be the working folder"), std::string::npos) << describe(r);
}

// --- --set, --swap, --probe ----------------------------------------------------------------

TEST_F(CliTest, SetOverridesAParam) {
    const std::string out = tmp("set");
    auto r = rasterflow({"run", kSmall, "-o", out, "--set", "camera.width=32", "--set",
                         "visibility.depth_format=unorm16"}); // a bare word is a string
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json stats = readJson(out + "/stats.json");
    EXPECT_EQ(stats.at("nodes").at("visibility").at("ran"), true);
}

TEST_F(CliTest, ImageCompressionChangesTheFileNotThePixels) {
    const std::string stored = tmp("stored"), smallest = tmp("smallest");
    auto a = rasterflow({"run", kSmall, "-o", stored, "--set", "image.compression=0"});
    auto b = rasterflow({"run", kSmall, "-o", smallest, "--set", "image.compression=9"});
    ASSERT_EQ(a.exitCode, 0) << describe(a);
    ASSERT_EQ(b.exitCode, 0) << describe(b);
    EXPECT_EQ(rf::readPng(stored + "/image.png").rgba, rf::readPng(smallest + "/image.png").rgba);
    EXPECT_LT(fs::file_size(smallest + "/image.png"), fs::file_size(stored + "/image.png"));
    auto bad = rasterflow({"run", kSmall, "-o", tmp("bad"), "--set", "image.compression=10"});
    EXPECT_EQ(bad.exitCode, 2) << describe(bad);
    EXPECT_EQ(bad.err, "--set image.compression=10: error: node \"image\": param \"compression\": "
                       "expected integer >= 0 and <= 9, got 10\n");
}

TEST_F(CliTest, SetWithABadValueExits2NamingTheOption) {
    struct Case {
        std::string set, message;
    };
    for (const Case& c : std::vector<Case>{
             {"camera.width=0", "node \"camera\": param \"width\": expected integer >= 1, got 0"},
             {"camera.fovy_deg=\"wide\"",
              "node \"camera\": param \"fovy_deg\": expected number > 0 and < 180, got \"wide\""},
             {"camera.width=[1,", "value [1, is not valid JSON"},
             {"nosuch.width=3", "no node \"nosuch\" in the graph"},
             {"camera.widht=3",
              "node \"camera\": unknown param \"widht\" for scene.camera (did you mean "
              "\"width\"?)"},
             {"camera", "expected NODE.PARAM=JSON"},
         }) {
        SCOPED_TRACE(c.set);
        auto r = rasterflow({"run", kSmall, "-o", tmp("set"), "--set", c.set});
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        EXPECT_EQ(r.out, "");
        EXPECT_EQ(r.err, "--set " + c.set + ": error: " + c.message + "\n");
        EXPECT_FALSE(fs::exists(tmp("set")));
    }
}

TEST_F(CliTest, SwapToAnUnknownTypeExits2) {
    auto r =
        rasterflow({"run", kSmall, "-o", tmp("swap"), "--swap", "visibility=visibility.zbuffr"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "--swap visibility=visibility.zbuffr: error: unknown node type "
                     "\"visibility.zbuffr\" (did you mean \"visibility.zbuffer\"?)\n");
    EXPECT_FALSE(fs::exists(tmp("swap")));

    auto noNode = rasterflow({"validate", kSmall, "--swap", "nosuch=visibility.zbuffer"});
    EXPECT_EQ(noNode.exitCode, 2) << describe(noNode);
    EXPECT_EQ(noNode.err,
              "--swap nosuch=visibility.zbuffer: error: no node \"nosuch\" in the graph\n");

    auto malformed = rasterflow({"validate", kSmall, "--swap", "visibility"});
    EXPECT_EQ(malformed.exitCode, 2) << describe(malformed);
    EXPECT_EQ(malformed.err, "--swap visibility: error: expected NODE=TYPE\n");
}

TEST_F(CliTest, SwapToATypeWhosePortsDoNotFitExits2) {
    auto r = rasterflow({"validate", kSmall, "--swap", "view=transform.projection"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    // view.mesh now gives mesh@clip, which projection.mesh (mesh@camera) does not take.
    EXPECT_TRUE(contains(r.err, "type mismatch")) << r.err;
}

TEST_F(CliTest, ProbeWritesThePortValue) {
    const std::string out = tmp("probe");
    auto r = rasterflow({"run", kPruned, "-o", out, "--probe", "viewport.mesh", "--probe",
                         "visibility.framebuffer", "--probe", "spare.mesh"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    const fs::path probes = fs::path(out) / "probes";
    std::set<std::string> files;
    for (auto& e : fs::directory_iterator(probes))
        files.insert(e.path().filename().string());
    for (const char* file :
         {"viewport.mesh.txt", "visibility.framebuffer.txt", "visibility.framebuffer.color.png",
          "visibility.framebuffer.depth.png", "visibility.framebuffer.id.png", "spare.mesh.txt"})
        EXPECT_TRUE(files.count(file)) << file << " not written";
    EXPECT_TRUE(contains(readText(probes / "viewport.mesh.txt"), "mesh@screen"));
    // Probing a node that nothing else reads makes it run.
    json stats = readJson(out + "/stats.json");
    EXPECT_EQ(stats.at("nodes").at("spare").at("ran"), true);
    EXPECT_EQ(stats.at("nodes").at("spare").at("why"), "probed (spare.mesh)");
    EXPECT_EQ(stats.at("nodes").at("camera2").at("ran"), false);
}

TEST_F(CliTest, ProbeOfAnUnknownPortExits2BeforeAnythingRuns) {
    const std::string out = tmp("probe");
    auto r = rasterflow({"run", kSmall, "-o", out, "--probe", "nosuch.port"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "--probe nosuch.port: error: no node \"nosuch\" in the graph\n");
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{}); // not even a staging folder

    auto port = rasterflow({"run", kSmall, "-o", out, "--probe", "camera.nosuch"});
    EXPECT_EQ(port.exitCode, 2) << describe(port);
    EXPECT_EQ(port.err, "--probe camera.nosuch: error: node \"camera\" (scene.camera) has no "
                        "port \"nosuch\"; outputs: camera\n");
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{});

    auto malformed = rasterflow({"run", kSmall, "-o", out, "--probe", "camera"});
    EXPECT_EQ(malformed.exitCode, 2) << describe(malformed);
    EXPECT_EQ(malformed.err, "--probe camera: error: expected NODE.PORT\n");
}

// --- command line ------------------------------------------------------------------------

TEST_F(CliTest, BadCommandLinesExit2) {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"run", kSmall, "--threads", "0"},
             {"run", kSmall, "--threads", "many"},
             {"run", kSmall, "--repeat", "0"},
             {"run", kSmall, "--frobnicate"},
             {"run"},
             {"validate"},
             {"frobnicate"},
             {},
         }) {
        std::string line;
        for (auto& a : args)
            line += " " + a;
        SCOPED_TRACE("rasterflow" + line);
        auto r = rasterflow(args);
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        EXPECT_FALSE(r.err.empty());
    }
    auto threads = rasterflow({"run", kSmall, "--threads", "0", "-o", tmp("t")});
    EXPECT_TRUE(contains(threads.err, "--threads")) << threads.err;
    auto unknown = rasterflow({"run", kSmall, "--frobnicate", "-o", tmp("t")});
    EXPECT_TRUE(contains(unknown.err, "--frobnicate")) << unknown.err;
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{});
}

TEST_F(CliTest, VersionPrintsTheProjectVersion) {
    auto r = rasterflow({"--version"});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.out, std::string("rasterflow ") + RF_PROJECT_VERSION + " (plugin ABI " +
                         std::to_string(rf::kPluginAbiVersion) + ")\n");
    EXPECT_EQ(r.err, "");
}

TEST_F(CliTest, AnUnknownVerbListsEveryVerb) {
    auto r = rasterflow({"frobnicate"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.err, "error: unknown verb \"frobnicate\"; the verbs are run, validate, explain, "
                     "nodes, compare, view, inspect, report\n(rasterflow --help)\n");
}

TEST_F(CliTest, AnOutputFolderThatCannotBeMadeExits2WithAPlainMessage) {
    // Below a regular file: no folder can be made there, whoever runs the test.
    writeFile("file.txt", "not a folder");
    const std::string out = tmp("file.txt") + "/out";
    auto r = rasterflow({"run", kSmall, "-o", out});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.err, out + ": error: cannot create the folder " + tmp("file.txt") +
                         ": Not a directory; choose another -o DIR\n");
    EXPECT_EQ(tmpEntries(), std::vector<std::string>{"file.txt"});

    // A folder without write permission (root may write anywhere: checked for other users).
    if (::geteuid() != 0) {
        fs::create_directories(tmp_ / "locked");
        fs::permissions(tmp_ / "locked", fs::perms::owner_read | fs::perms::owner_exec);
        auto locked = rasterflow({"run", kSmall, "-o", tmp("locked") + "/out"});
        fs::permissions(tmp_ / "locked", fs::perms::owner_all);
        EXPECT_EQ(locked.exitCode, 2) << describe(locked);
        EXPECT_EQ(locked.err, tmp("locked") + "/out: error: cannot write into the folder " +
                                  tmp("locked") + ": Permission denied; choose another -o DIR\n");
    }
}

TEST_F(CliTest, HelpExits0AndPrintsUsage) {
    auto run = rasterflow({"run", "--help"});
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    EXPECT_TRUE(contains(run.out, "Usage: rasterflow run")) << run.out;
    for (const char* option :
         {"GRAPH", "--set", "--swap", "--probe", "--threads", "--no-prune", "-o,--output"})
        EXPECT_TRUE(contains(run.out, option)) << option;

    auto validate = rasterflow({"validate", "--help"});
    EXPECT_EQ(validate.exitCode, 0) << describe(validate);
    EXPECT_TRUE(contains(validate.out, "Usage: rasterflow validate")) << validate.out;
    EXPECT_TRUE(contains(validate.out, "GRAPH"));

    auto top = rasterflow({"--help"});
    EXPECT_EQ(top.exitCode, 0) << describe(top);
    for (const char* verb : {"run", "validate", "explain", "nodes"})
        EXPECT_TRUE(contains(top.out, verb)) << verb;
}

// --- explain -----------------------------------------------------------------------------

TEST_F(CliTest, ExplainListsTheOrderAndWhatDoesNotRun) {
    auto r = rasterflow({"explain", kPruned});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.err, "");
    const std::string& text = r.out;
    EXPECT_EQ(text.rfind(kPruned + ": 10 nodes, 11 links\n", 0), 0u) << text;

    auto runsAt = text.find("runs, in this order:\n");
    auto notAt = text.find("\ndoes not run:\n");
    ASSERT_NE(runsAt, std::string::npos) << text;
    ASSERT_NE(notAt, std::string::npos) << text;
    ASSERT_LT(runsAt, notAt);

    // "   N. id (type) -> port: type  [reason]", numbered from 1, in link order.
    std::vector<std::string> order;
    std::istringstream runs(text.substr(runsAt, notAt - runsAt));
    std::string line;
    std::getline(runs, line);
    while (std::getline(runs, line) && !line.empty()) {
        std::istringstream fields(line);
        std::string number, id, type;
        fields >> number >> id >> type;
        EXPECT_EQ(number, std::to_string(order.size() + 1) + ".") << line;
        EXPECT_NE(line.find("  ["), std::string::npos) << "no reason: " << line;
        order.push_back(id);
    }
    // Sources first (their data is known to the planner before it is used), then link order.
    EXPECT_EQ(order, (std::vector<std::string>{"mesh", "camera", "model", "view", "projection",
                                               "viewport", "visibility", "image"}));
    EXPECT_TRUE(contains(text, "   1. mesh (source.mesh) -> mesh: mesh@object  [feeds "
                               "model.mesh]\n"))
        << text;
    EXPECT_TRUE(contains(text, ". image (sink.image)  [sink]\n")) << text;
    EXPECT_TRUE(contains(text, "\ndoes not run:\n"
                               "  spare (geometry.normals): not needed: no sink or probe reads "
                               "its outputs\n"
                               "  camera2 (scene.camera): not needed: no sink or probe reads "
                               "its outputs\n"))
        << text;
}

TEST_F(CliTest, ExplainShowsProbesAndNoPrune) {
    auto probed = rasterflow({"explain", kPruned, "--probe", "spare.mesh"});
    ASSERT_EQ(probed.exitCode, 0) << describe(probed);
    EXPECT_TRUE(contains(probed.out, "spare (geometry.normals) -> mesh: mesh@world  [probed "
                                     "(spare.mesh)]"))
        << probed.out;
    EXPECT_TRUE(contains(probed.out, "\nprobes:\n  spare.mesh\n")) << probed.out;

    auto all = rasterflow({"explain", kPruned, "--no-prune"});
    ASSERT_EQ(all.exitCode, 0) << describe(all);
    EXPECT_FALSE(contains(all.out, "does not run")) << all.out;
    EXPECT_TRUE(contains(all.out, "camera2 (scene.camera) -> camera: camera  [--no-prune]"))
        << all.out;
}

TEST_F(CliTest, ExplainReportsEachGeometryOutputsBoundingBoxInItsSpace) {
    auto r = rasterflow({"explain", kSmall});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    auto at = r.out.find("\nbounding boxes (x, y, z of each geometry output, in its space):\n");
    ASSERT_NE(at, std::string::npos) << r.out;
    // The procedural cube spans [-1, 1] on every axis.
    EXPECT_TRUE(contains(r.out, "  mesh.mesh @object: [-1, -1, -1] - [1, 1, 1]\n")) << r.out;
    auto box = [&](const std::string& label) {
        auto from = r.out.find("  " + label + ": [", at);
        EXPECT_NE(from, std::string::npos) << label << "\n" << r.out;
        std::array<double, 6> v{};
        if (from == std::string::npos)
            return v;
        std::string line = r.out.substr(from, r.out.find('\n', from) - from);
        for (char& c : line)
            if (c == '[' || c == ']' || c == ',')
                c = ' ';
        std::istringstream fields(line.substr(line.find(':') + 1));
        std::string dash;
        fields >> v[0] >> v[1] >> v[2] >> dash >> v[3] >> v[4] >> v[5];
        EXPECT_EQ(dash, "-") << line;
        return v;
    };
    // A rotated cube's box is wider than the cube and centred; the default camera looks
    // down -z from (0, 0, 5), so camera space is world space moved by -5 in z.
    auto world = box("model.mesh @world");
    auto camera = box("view.mesh @camera");
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_GT(world[size_t(axis) + 3], 1.0);
        EXPECT_NEAR(world[size_t(axis)], -world[size_t(axis) + 3], 1e-5);
    }
    for (int k : {0, 1, 3, 4})
        EXPECT_NEAR(camera[size_t(k)], world[size_t(k)], 1e-5);
    EXPECT_NEAR(camera[2], world[2] - 5.0, 1e-5);
    EXPECT_NEAR(camera[5], world[5] - 5.0, 1e-5);
    // The memory estimate, after the run's findings.
    EXPECT_NE(r.out.find("\nmemory: about ", at), std::string::npos) << r.out;
    // Screen space lies inside the 64x48 viewport.
    auto screen = box("viewport.mesh @screen");
    EXPECT_GE(screen[0], 0.0);
    EXPECT_LE(screen[3], 64.0);
    EXPECT_GE(screen[1], 0.0);
    EXPECT_LE(screen[4], 48.0);
}

TEST_F(CliTest, ExplainOfABadGraphExits2) {
    auto r = rasterflow({"explain", "tests/graphs/bad/cycle.json"});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, readText(fs::path(RF_SOURCE_DIR) / "tests/graphs/bad/cycle.expected"));
}

bool haveDot() { return std::system("command -v dot > /dev/null 2>&1") == 0; }

TEST_F(CliTest, ExplainSvgDrawsEveryGraphWithGraphviz) {
    RF_REQUIRE(haveDot(), "Graphviz's dot not found: install graphviz (scripts/install-deps.sh)");
    for (auto& entry : fs::directory_iterator(fs::path(RF_SOURCE_DIR) / "graphs")) {
        if (entry.path().extension() != ".json")
            continue;
        SCOPED_TRACE(entry.path().string());
        const std::string svg = tmp(entry.path().stem().string() + ".svg");
        auto r = rasterflow({"explain", entry.path().string(), "--static", "--svg", svg});
        ASSERT_EQ(r.exitCode, 0) << describe(r);
        EXPECT_TRUE(contains(readText(svg), "<svg")) << svg;
    }
    // A graph file name that needs escaping in DOT.
    const std::string odd =
        writeFile("we\"ird\\name.json", readText(fs::path(RF_SOURCE_DIR) / kSmall));
    auto dot = rasterflow({"explain", odd, "--dot"});
    ASSERT_EQ(dot.exitCode, 0) << describe(dot);
    EXPECT_EQ(dot.out.rfind("digraph \"we\\\"ird\\\\name\" {", 0), 0u) << dot.out;
    auto svg = rasterflow({"explain", odd, "--dot", "--svg", tmp("odd.svg")});
    EXPECT_EQ(svg.exitCode, 0) << describe(svg);
    EXPECT_EQ(svg.out, dot.out);
    EXPECT_TRUE(contains(readText(tmp("odd.svg")), "<svg"));
}

TEST_F(CliTest, ExplainSvgWithoutGraphvizSaysWhatToInstall) {
    const char* path = std::getenv("PATH");
    const std::string saved = path ? path : "";
    ::setenv("PATH", tmp("empty").c_str(), 1); // the child finds no dot
    auto r = rasterflow({"explain", kSmall, "--static", "--svg", tmp("x.svg")});
    ::setenv("PATH", saved.c_str(), 1);
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.err, tmp("x.svg") + ": error: writing SVG needs Graphviz's dot, which is not "
                                    "installed (apt-get install graphviz); --dot prints the DOT "
                                    "text for any other renderer\n");
    EXPECT_FALSE(fs::exists(tmp("x.svg")));
}

TEST_F(CliTest, ExplainSvgIntoAFolderThatCannotBeWrittenExits2BeforeRunning) {
    const std::string svg = tmp("no-such-folder") + "/graph.svg";
    auto r = rasterflow({"explain", kSmall, "--svg", svg});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, svg + ": error: cannot write the SVG file: No such file or directory "
                           "(--svg FILE)\n");
}

TEST_F(CliTest, ExplainDotIsAGraphvizDigraph) {
    auto r = rasterflow({"explain", kSmall, "--dot"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_EQ(r.out.rfind("digraph \"small\" {", 0), 0u) << r.out;
    EXPECT_TRUE(contains(r.out, "\"mesh\" -> \"model\" [label=\"mesh -> mesh\"];")) << r.out;
    EXPECT_EQ(r.out.substr(r.out.size() - 2), "}\n");
}

} // namespace
