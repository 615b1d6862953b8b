// Every broken graph in tests/graphs/bad/ is refused by `rasterflow validate` with exit code 2,
// nothing on stdout and exactly the messages in NAME.expected on stderr.
//
// To rewrite the .expected files after a deliberate change of a message, run
//   RF_UPDATE_EXPECTED=1 build/bin/rasterflow_tests --gtest_filter='*BadGraphs*'
// and review the diff: every message must still name FILE:LINE:COL, the node, the param or
// link, what was expected and what was found.
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rf::test::describe;
using rf::test::rasterflow;
using rf::test::readText;

const fs::path kBadDir = "tests/graphs/bad"; // relative to RF_SOURCE_DIR, as users type it

fs::path sourcePath(const fs::path& relative) { return fs::path(RF_SOURCE_DIR) / relative; }

/// The case names (file stems) of every NAME.json in tests/graphs/bad/, sorted.
std::vector<std::string> badGraphNames() {
    std::vector<std::string> names;
    std::error_code ec;
    for (auto& entry : fs::directory_iterator(sourcePath(kBadDir), ec))
        if (entry.is_regular_file() && entry.path().extension() == ".json")
            names.push_back(entry.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

/// A gtest-safe test name: letters, digits and _ only.
std::string testName(const std::string& stem) {
    std::string out;
    for (char c : stem)
        out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out;
}

class BadGraphs : public ::testing::TestWithParam<std::string> {};

TEST_P(BadGraphs, ValidateRefusesWithTheExpectedMessages) {
    const std::string name = GetParam();
    const fs::path graph = kBadDir / (name + ".json");
    const fs::path expectedFile = sourcePath(kBadDir / (name + ".expected"));

    auto result = rasterflow({"validate", graph.string()});

    if (std::getenv("RF_UPDATE_EXPECTED")) {
        std::ofstream(expectedFile, std::ios::binary) << result.err;
        GTEST_SKIP() << "rewrote " << expectedFile;
    }
    ASSERT_TRUE(fs::exists(expectedFile)) << expectedFile << " is missing";
    const std::string expected = readText(expectedFile);

    EXPECT_EQ(result.exitCode, 2) << describe(result);
    EXPECT_EQ(result.out, "") << describe(result);
    EXPECT_EQ(result.err, expected) << "stderr of rasterflow validate " << graph.string();
    // Every line is one located diagnostic of this file.
    EXPECT_FALSE(result.err.empty());
    EXPECT_EQ(result.err.back(), '\n');
    std::istringstream lines(result.err);
    for (std::string line; std::getline(lines, line);) {
        EXPECT_EQ(line.rfind(graph.string() + ":", 0), 0u) << "not located: " << line;
        EXPECT_NE(line.find(": error: "), std::string::npos) << "no error tag: " << line;
    }
}

INSTANTIATE_TEST_SUITE_P(Folder, BadGraphs, ::testing::ValuesIn(badGraphNames()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                             return testName(param.param);
                         });

TEST(BadGraphsFolder, HasAtLeastTwentyCases) { EXPECT_GE(badGraphNames().size(), 20u); }

TEST(BadGraphsFolder, EveryExpectedFileHasItsGraph) {
    std::error_code ec;
    for (auto& entry : fs::directory_iterator(sourcePath(kBadDir), ec)) {
        auto path = entry.path();
        if (path.extension() == ".expected") {
            auto graph = path;
            graph.replace_extension(".json");
            EXPECT_TRUE(fs::exists(graph)) << path << " has no graph beside it";
        } else {
            EXPECT_EQ(path.extension(), ".json") << path << ": only NAME.json + NAME.expected";
        }
    }
    EXPECT_FALSE(ec) << ec.message();
}

} // namespace
