// Every graph in graphs/ renders exactly its golden images (tests/golden/GRAPH/FILE.png), with
// 1 thread and with 3: the CPU pipeline is deterministic, so the tolerance is zero.
#include "core/io/Png.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace rf {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> graphNames() {
    std::vector<std::string> names;
    for (auto& entry : fs::directory_iterator(fs::path(RF_SOURCE_DIR) / "graphs"))
        if (entry.path().extension() == ".json")
            names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

fs::path runGraph(const std::string& name, int threads) {
    fs::path out = fs::path(RF_BUILD_DIR) / "golden-out" / (name + "-t" + std::to_string(threads));
    std::string command = std::string("cd ") + RF_SOURCE_DIR + " && " + RF_BIN_DIR +
                          "/rasterflow run -q graphs/" + name + ".json --threads " +
                          std::to_string(threads) + " -o " + out.string();
    int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << command;
    return out;
}

std::string readBytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// Differing pixels in red over a dimmed copy of the expected image.
Image diffImage(const Image& expected, const Image& actual, size_t& differing) {
    Image diff = expected;
    differing = 0;
    for (size_t i = 0; i + 3 < diff.rgba.size(); i += 4) {
        bool same = std::equal(&expected.rgba[i], &expected.rgba[i] + 4, &actual.rgba[i]);
        differing += !same;
        for (int c = 0; c < 3; ++c)
            diff.rgba[i + size_t(c)] =
                same ? uint8_t(expected.rgba[i + size_t(c)] / 4) : (c == 0 ? 255 : 0);
    }
    return diff;
}

class GoldenTest : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenTest, MatchesGoldenImagesForEveryThreadCount) {
    const std::string name = GetParam();
    fs::path goldenDir = fs::path(RF_SOURCE_DIR) / "tests" / "golden" / name;
    fs::path one = runGraph(name, 1);
    fs::path three = runGraph(name, 3);
    size_t compared = 0;
    for (auto& entry : fs::directory_iterator(one)) {
        if (entry.path().extension() != ".png")
            continue;
        auto file = entry.path().filename();
        // Byte-identical output whatever the thread count.
        EXPECT_EQ(readBytes(one / file), readBytes(three / file)) << name << "/" << file;
        fs::path golden = goldenDir / file;
        ASSERT_TRUE(fs::exists(golden))
            << "no golden image " << golden << " (scripts/update-goldens.sh writes it)";
        Image expected = readPng(golden), actual = readPng(one / file);
        ASSERT_EQ(expected.width, actual.width) << file;
        ASSERT_EQ(expected.height, actual.height) << file;
        if (expected.rgba != actual.rgba) {
            size_t differing = 0;
            Image diff = diffImage(expected, actual, differing);
            fs::path diffFile = one / (file.stem().string() + ".diff.png");
            writePng(diffFile, diff);
            ADD_FAILURE() << name << "/" << file.string() << ": " << differing
                          << " pixels differ from the golden image; diff: " << diffFile;
        }
        ++compared;
    }
    EXPECT_GT(compared, 0u) << name << " wrote no PNG";
    // Every golden image is still produced: one the graph no longer writes is an orphan.
    std::error_code noFolder; // reported above: no golden image
    for (auto& entry : fs::directory_iterator(goldenDir, noFolder))
        EXPECT_TRUE(fs::exists(one / entry.path().filename()))
            << "golden image " << entry.path() << " is not produced by graphs/" << name
            << ".json any more (remove it, or fix the graph)";
}

TEST(GoldenFolders, EveryGoldenFolderHasItsGraph) {
    const fs::path root = fs::path(RF_SOURCE_DIR) / "tests" / "golden";
    const auto names = graphNames();
    for (auto& entry : fs::directory_iterator(root)) {
        if (!entry.is_directory())
            continue;
        EXPECT_NE(std::find(names.begin(), names.end(), entry.path().filename().string()),
                  names.end())
            << entry.path() << " has no graph graphs/" << entry.path().filename().string()
            << ".json: an orphaned golden folder";
    }
}

INSTANTIATE_TEST_SUITE_P(Graphs, GoldenTest, ::testing::ValuesIn(graphNames()),
                         [](const auto& graph) { return graph.param; });

} // namespace
} // namespace rf
