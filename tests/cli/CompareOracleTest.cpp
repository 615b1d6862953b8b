// The compare-vs-run oracle: every variant compare renders must be byte for byte what a separate
// `rasterflow run` with the same swaps and sets writes. compare shares the stages upstream of
// what a variant changes through the value cache; a cache key that leaves out something the
// computation read (a planner decision, say) shows up here as differing files.
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rf::test::describe;
using rf::test::rasterflow;

struct Sweep {
    std::string name;              ///< for the test name
    std::string graph;             ///< relative to the source folder
    std::vector<std::string> args; ///< compare arguments besides GRAPH, -o and --repeat
};

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// Every sweep of `make tradeoffs` (graphs/tradeoffs.txt), every graph in graphs/ against its
/// exact reference, and the planner case that once reused normals computed under a shortcut.
std::vector<Sweep> sweeps() {
    std::vector<Sweep> all;
    std::ifstream list(std::string(RF_SOURCE_DIR) + "/graphs/tradeoffs.txt");
    std::string line;
    while (std::getline(list, line)) {
        if (trim(line).empty() || trim(line)[0] == '#')
            continue;
        std::istringstream fields(line);
        std::string name, title, args;
        std::getline(fields, name, '|');
        std::getline(fields, title, '|');
        std::getline(fields, args);
        Sweep s{trim(name), "graphs/" + trim(name) + ".json", {}};
        std::istringstream words(args);
        for (std::string w; words >> w;)
            s.args.push_back(w);
        all.push_back(s);
    }
    for (auto& entry : fs::directory_iterator(std::string(RF_SOURCE_DIR) + "/graphs"))
        if (entry.path().extension() == ".json")
            all.push_back({"exact_" + entry.path().stem().string(),
                           "graphs/" + entry.path().filename().string(),
                           {}});
    const std::string light = R"([{"type":"point","position":[-4,4,5],"intensity":[1,0.62,0.35]}])";
    all.push_back({"ambient_then_lit",
                   "graphs/default.json",
                   {"--set", "lights.lights=[]," + light, "--set", "normals.weighting=plain",
                    "--reference", "1"}});
    all.push_back({"lit_then_ambient",
                   "graphs/default.json",
                   {"--set", "lights.lights=" + light + ",[]", "--set", "normals.weighting=plain",
                    "--reference", "1"}});
    return all;
}

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// Every file under `dir` but stats.json (timings differ), by path relative to `dir`.
std::map<std::string, std::string> outputFiles(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file() && entry.path().filename() != "stats.json")
            files[fs::relative(entry.path(), dir).string()] = bytesOf(entry.path());
    return files;
}

class CompareOracle : public ::testing::TestWithParam<Sweep> {};

TEST_P(CompareOracle, EveryVariantEqualsASeparateRun) {
    const Sweep& sweep = GetParam();
    const fs::path tmp = fs::path(RF_BUILD_DIR) / "compare-oracle-tmp" / sweep.name;
    fs::remove_all(tmp);
    std::vector<std::string> args{"compare", sweep.graph};
    args.insert(args.end(), sweep.args.begin(), sweep.args.end());
    args.insert(args.end(), {"--repeat", "1", "-o", (tmp / "compare").string()});
    auto r = rasterflow(args);
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json report = json::parse(bytesOf(tmp / "compare" / "compare.json"));
    ASSERT_FALSE(report["variants"].empty());
    size_t compared = 0;
    for (auto& variant : report["variants"]) {
        ASSERT_EQ(variant["status"], "ok") << variant.dump();
        std::vector<std::string> run{"run", sweep.graph, "-o",
                                     (tmp / ("run-" + variant["variant"].dump())).string()};
        for (auto& s : variant["swaps"])
            run.insert(run.end(), {"--swap", s.get<std::string>()});
        for (auto& s : variant["sets"])
            run.insert(run.end(), {"--set", s.get<std::string>()});
        auto single = rasterflow(run);
        ASSERT_EQ(single.exitCode, 0) << describe(single);
        // The variant's folder: variants/N-LABEL.
        fs::path folder;
        for (auto& entry : fs::directory_iterator(tmp / "compare" / "variants"))
            if (entry.path().filename().string().rfind(variant["variant"].dump() + "-", 0) == 0)
                folder = entry.path();
        ASSERT_FALSE(folder.empty()) << "no folder for variant " << variant["variant"];
        const auto fromCompare = outputFiles(folder);
        const auto fromRun = outputFiles(run[3]);
        ASSERT_FALSE(fromRun.empty());
        std::vector<std::string> names, runNames;
        for (auto& [name, bytes] : fromCompare)
            names.push_back(name);
        for (auto& [name, bytes] : fromRun)
            runNames.push_back(name);
        ASSERT_EQ(names, runNames) << "variant " << variant["label"];
        for (auto& [name, bytes] : fromRun) {
            EXPECT_TRUE(fromCompare.at(name) == bytes)
                << "variant " << variant["variant"] << " \"" << variant["label"].get<std::string>()
                << "\": " << name << " differs from `rasterflow run` with the same overrides";
            ++compared;
        }
    }
    EXPECT_GT(compared, 0u);
    if (!HasFailure())
        fs::remove_all(tmp);
}

INSTANTIATE_TEST_SUITE_P(GraphsAndSweeps, CompareOracle, ::testing::ValuesIn(sweeps()),
                         [](const ::testing::TestParamInfo<Sweep>& sweepInfo) {
                             std::string name;
                             for (char c : sweepInfo.param.name)
                                 name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                             return name;
                         });

} // namespace
