// Replays every input the fuzzers found (tests/fuzz/regressions/<target>/) and the seed
// corpus (tests/fuzz/corpus/<target>/) through the fuzz targets' entry points: each must be
// accepted or refused with InputError, never crash or throw anything else, and get the verdict
// tests/fuzz/verdicts.txt gives it.
#include "tests/fuzz/FuzzTargets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> inputs(const std::string& target) {
    std::vector<fs::path> files;
    for (const char* kind : {"regressions", "corpus"}) {
        fs::path dir = fs::path(RF_SOURCE_DIR) / "tests/fuzz" / kind / target;
        if (!fs::is_directory(dir))
            continue;
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.is_regular_file() && entry.path().filename() != "README.md")
                files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::vector<uint8_t> bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const rf::Registry& builtInNodes() {
    static const rf::Registry registry = [] {
        rf::Registry r;
        rf::loadPlugin(r, fs::path(RF_BIN_DIR) / "rfplugin_nodes.so");
        return r;
    }();
    return registry;
}

} // namespace

/// tests/fuzz/verdicts.txt: per input, what the entry point must do with it ("accepted" or
/// "refused"; for mesh inputs one verdict per extension the bytes are read as).
std::map<std::string, std::string> expectedVerdicts() {
    std::map<std::string, std::string> verdicts;
    std::ifstream in(fs::path(RF_SOURCE_DIR) / "tests/fuzz/verdicts.txt");
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        const auto space = line.find(' ');
        verdicts[line.substr(0, space)] = space == std::string::npos ? "" : line.substr(space + 1);
    }
    return verdicts;
}

std::string key(const std::string& target, const fs::path& file) {
    return target + "/" + file.filename().string();
}

TEST(FuzzRegression, GraphInputsGetTheirExpectedVerdict) {
    auto files = inputs("graph");
    ASSERT_GE(files.size(), 10u) << "the graph seed corpus is missing";
    const auto verdicts = expectedVerdicts();
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        auto bytes = bytesOf(file);
        bool accepted = false;
        EXPECT_NO_THROW(accepted =
                            rf::fuzz::graphInput(bytes.data(), bytes.size(), builtInNodes()));
        auto it = verdicts.find(key("graph", file));
        if (it == verdicts.end())
            ADD_FAILURE() << "no verdict for " << key("graph", file)
                          << " in tests/fuzz/verdicts.txt; it is "
                          << (accepted ? "accepted" : "refused");
        else
            EXPECT_EQ(accepted ? "accepted" : "refused", it->second);
    }
}

TEST(FuzzRegression, MeshInputsGetTheirExpectedVerdictAsEveryFormat) {
    auto files = inputs("mesh");
    ASSERT_GE(files.size(), 5u) << "the mesh seed corpus is missing";
    const auto verdicts = expectedVerdicts();
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        auto bytes = bytesOf(file);
        std::string got;
        for (const auto& ext : rf::fuzz::meshExtensions()) {
            bool accepted = false;
            EXPECT_NO_THROW(accepted = rf::fuzz::meshInputAs(bytes.data(), bytes.size(), ext));
            got += (got.empty() ? "" : " ") + ext + (accepted ? " accepted" : " refused");
        }
        auto it = verdicts.find(key("mesh", file));
        if (it == verdicts.end())
            ADD_FAILURE() << "no verdict for " << key("mesh", file)
                          << " in tests/fuzz/verdicts.txt; it gives: " << got;
        else
            EXPECT_EQ(got, it->second);
    }
}

// The entry points really do refuse: a seed that is a valid mesh is read, garbage is not.
TEST(FuzzRegression, EntryPointsDistinguishGoodFromBad) {
    auto good = bytesOf(fs::path(RF_SOURCE_DIR) / "tests/data/meshes/tetra.off");
    auto file = rf::fuzz::scratchDir() / "check.off";
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(good.data()), std::streamsize(good.size()));
    EXPECT_EQ(rf::readMeshFile(file.string()).triangleCount(), 4u);
    const std::string garbage = "\x01\x02OFF\n9999999999 1\n";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << garbage;
    EXPECT_THROW(rf::readMeshFile(file.string()), rf::InputError);
}
