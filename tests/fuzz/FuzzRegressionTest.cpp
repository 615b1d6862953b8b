// Replays every input the fuzzers found (tests/fuzz/regressions/<target>/) and the seed
// corpus (tests/fuzz/corpus/<target>/) through the fuzz targets' entry points: each must be
// accepted or refused with InputError, never crash or throw anything else.
#include "tests/fuzz/FuzzTargets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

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

TEST(FuzzRegression, GraphInputsAreAcceptedOrRefusedWithInputError) {
    auto files = inputs("graph");
    ASSERT_GE(files.size(), 10u) << "the graph seed corpus is missing";
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        auto bytes = bytesOf(file);
        EXPECT_NO_THROW(rf::fuzz::graphInput(bytes.data(), bytes.size(), builtInNodes()));
    }
}

TEST(FuzzRegression, MeshInputsAreAcceptedOrRefusedWithInputError) {
    auto files = inputs("mesh");
    ASSERT_GE(files.size(), 5u) << "the mesh seed corpus is missing";
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        auto bytes = bytesOf(file);
        EXPECT_NO_THROW(rf::fuzz::meshInput(bytes.data(), bytes.size()));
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
