// The one temp-folder fixture of the suite: a fresh, empty folder per test under the build
// folder (test-tmp/SUITE/TEST), removed when the test passes and kept for a look when it fails.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace rf::test {

class TempDirTest : public ::testing::Test {
protected:
    void SetUp() override {
        auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = info->name();
        for (char& c : name)
            if (c == '/')
                c = '_'; // parameterised tests: "Case/0"
        tmp_ = std::filesystem::path(RF_BUILD_DIR) / "test-tmp" / info->test_suite_name() / name;
        std::filesystem::remove_all(tmp_);
        std::filesystem::create_directories(tmp_);
    }
    void TearDown() override {
        std::error_code ec;
        if (!HasFailure() && !tmp_.empty()) // empty: SetUp skipped before making it
            std::filesystem::remove_all(tmp_, ec);
    }
    /// An absolute path inside this test's folder.
    std::string tmp(const std::string& name) const { return (tmp_ / name).string(); }
    /// Writes `bytes` to a file of this test's folder and returns its path.
    std::string writeFile(const std::string& name, const std::string& bytes) const {
        std::ofstream out(tmp_ / name, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        return tmp(name);
    }

    std::filesystem::path tmp_;
};

} // namespace rf::test
