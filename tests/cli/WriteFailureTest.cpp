// Writes that fail: every file of run and compare cut in turn by RLIMIT_FSIZE, a full tmpfs,
// and several runs committing to the same folder at once. Each failure must exit non-zero,
// name the file and the system's reason, print no "wrote", and leave the previous output
// folder byte for byte as it was, with no staging folder left behind.
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace rf::test {
namespace {

namespace fs = std::filesystem;

const std::string kSmall = "tests/cli/graphs/small.json";

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// Every regular file under `dir`, by path relative to it, with its size and a hash of its
/// bytes (printable when two snapshots differ).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file()) {
            const std::string bytes = readText(entry.path());
            files[fs::relative(entry.path(), dir).generic_string()] =
                std::to_string(bytes.size()) + " bytes, hash " +
                std::to_string(std::hash<std::string>{}(bytes));
        }
    return files;
}

/// Names in `dir` that are not `keep` (e.g. a ".out.partial-PID" staging folder left behind).
std::vector<std::string> strays(const fs::path& dir, const std::string& keep) {
    std::vector<std::string> names;
    for (auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename() != keep)
            names.push_back(entry.path().filename().string());
    return names;
}

ProcessResult rasterflowLimited(const std::vector<std::string>& args, long long fileSizeLimit) {
    return runProcess(rasterflowExe(), args, RF_SOURCE_DIR, 120, fileSizeLimit);
}

/// The sizes of a good output's files, each with the files of that size.
std::map<uintmax_t, std::vector<std::string>> filesBySize(const fs::path& dir) {
    std::map<uintmax_t, std::vector<std::string>> sizes;
    for (auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file())
            sizes[entry.file_size()].push_back(fs::relative(entry.path(), dir).generic_string());
    return sizes;
}

class WriteFailureTest : public TempDirTest {
protected:
    /// Runs `args` (a run or compare writing into -o `target`) once to learn its files, then
    /// again at a per-file size limit just under each file's size in turn (so that file, the
    /// smallest cut, and every larger one cannot be written in full). Each cut run must fail
    /// naming a file of the output and "File too large", and leave the folder of a good
    /// earlier run byte-identical.
    void cutEachFile(std::vector<std::string> args, const std::string& outName) {
        const fs::path good = tmp_ / "good";
        auto withOut = [&](const fs::path& out) {
            auto a = args;
            a.push_back("-o");
            a.push_back(out.string());
            return a;
        };
        auto first = rasterflow(withOut(good));
        ASSERT_EQ(first.exitCode, 0) << describe(first);
        const auto sizes = filesBySize(good);
        ASSERT_GE(sizes.size(), 2u);

        const fs::path target = tmp_ / outName;
        auto previous = rasterflow(withOut(target));
        ASSERT_EQ(previous.exitCode, 0) << describe(previous);
        const auto before = snapshot(target);

        std::set<std::string> named;
        for (auto& [size, files] : sizes) {
            if (size == 0)
                continue;
            // stats.json and compare.json hold timings (and compare.json run counts), so their
            // size varies from run to run by tens of bytes: cut those well inside (a tenth).
            const long long limit =
                (long long)size - (size > 256 ? std::max<long long>(64, (long long)size / 10) : 1);
            auto r = rasterflowLimited(withOut(target), limit);
            SCOPED_TRACE("RLIMIT_FSIZE " + std::to_string(limit) + " (cuts " + files.front() +
                         ")");
            EXPECT_NE(r.exitCode, 0) << describe(r);
            EXPECT_EQ(r.signal, 0) << describe(r);
            EXPECT_FALSE(contains(r.out, "wrote") || contains(r.out, "Wrote")) << describe(r);
            EXPECT_TRUE(contains(r.err, "File too large")) << describe(r);
            // The message names a file that does not fit under the limit.
            bool namesOne = false;
            for (auto& [otherSize, others] : sizes)
                if (otherSize > uintmax_t(limit))
                    for (auto& f : others)
                        if (contains(r.err, fs::path(f).filename().string())) {
                            namesOne = true;
                            named.insert(f);
                        }
            EXPECT_TRUE(namesOne) << describe(r);
            EXPECT_EQ(snapshot(target), before) << "the previous output changed";
            EXPECT_EQ(strays(tmp_, outName), (std::vector<std::string>{"good"}))
                << "a staging folder was left behind";
        }
        // More than one file was the first to fail across the limits.
        EXPECT_GE(named.size(), 2u);
    }
};

TEST_F(WriteFailureTest, RunCutAtEveryFileSizeFailsAndKeepsThePreviousOutput) {
    // Probes add a text file, three PNGs and (with VTK) a .vti and run.pvd to image.png and
    // stats.json.
    cutEachFile({"run", kSmall, "--probe", "visibility.framebuffer"}, "out");
}

TEST_F(WriteFailureTest, CompareCutAtEveryFileSizeFailsAndKeepsThePreviousOutput) {
    cutEachFile({"compare", "graphs/tradeoff_depth.json", "--set",
                 "visibility.depth_format=unorm16,float32"},
                "c");
}

TEST_F(WriteFailureTest, RawFramebufferFileIsCheckedToo) {
    const fs::path target = tmp_ / "out";
    auto previous = rasterflow({"run", kSmall, "-o", target.string()});
    ASSERT_EQ(previous.exitCode, 0) << describe(previous);
    const auto before = snapshot(target);
    // image.png.raw holds 64·48 doubles and ints (36 KiB); every other file is < 8 KiB.
    auto r = rasterflowLimited({"run", kSmall, "-o", target.string(), "--set", "image.raw=true"},
                               16 * 1024);
    EXPECT_NE(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.err, "image.png.raw: cannot write file: File too large"))
        << describe(r);
    EXPECT_FALSE(contains(r.out, "wrote")) << describe(r);
    EXPECT_EQ(snapshot(target), before);
}

// A small tmpfs as the output's file system (needs root to mount; CI runs as root).
class FullDiskTest : public WriteFailureTest {
protected:
    void SetUp() override {
        WriteFailureTest::SetUp();
        if (::geteuid() != 0) {
            if (const char* ci = std::getenv("CI"); ci && std::string(ci) == "true")
                FAIL() << "the full-disk tests mount a tmpfs and need root under CI";
            GTEST_SKIP() << "not root: cannot mount a tmpfs";
        }
        mount_ = tmp_ / "disk";
        fs::create_directories(mount_);
        ASSERT_NO_FATAL_FAILURE(mountDisk("64k"));
    }
    void mountDisk(const std::string& size) {
        if (mounted_)
            ::umount2(mount_.c_str(), MNT_DETACH);
        mounted_ = false;
        ASSERT_EQ(::mount("tmpfs", mount_.c_str(), "tmpfs", 0, ("size=" + size).c_str()), 0)
            << "mount tmpfs: " << std::strerror(errno);
        mounted_ = true;
    }
    void TearDown() override {
        if (mounted_)
            ::umount2(mount_.c_str(), MNT_DETACH);
        WriteFailureTest::TearDown();
    }
    fs::path mount_;
    bool mounted_ = false;
};

TEST_F(FullDiskTest, RunOnAFullDiskFailsNamingTheFileAndKeepsThePreviousOutput) {
    const fs::path target = mount_ / "out";
    auto previous = rasterflow({"run", kSmall, "-o", target.string()});
    ASSERT_EQ(previous.exitCode, 0) << describe(previous);
    const auto before = snapshot(target);
    // The default graph's image (~95 KiB) does not fit in 64 KiB.
    auto r = rasterflow({"run", "graphs/default.json", "-o", target.string()});
    EXPECT_NE(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.err, "No space left on device")) << describe(r);
    EXPECT_TRUE(contains(r.err, "image.png")) << describe(r);
    EXPECT_FALSE(contains(r.out, "wrote")) << describe(r);
    EXPECT_EQ(snapshot(target), before);
    EXPECT_EQ(strays(mount_, "out"), std::vector<std::string>{});
}

TEST_F(FullDiskTest, StatsJsonOnAFullDiskFailsTheRun) {
    const fs::path target = mount_ / "out";
    auto previous = rasterflow({"run", kSmall, "-o", target.string()});
    ASSERT_EQ(previous.exitCode, 0) << describe(previous);
    const auto before = snapshot(target);
    // tmpfs counts whole pages: leave one free, so the image (455 bytes) fits and stats.json
    // (about 5 KiB, two pages) does not.
    const uintmax_t page = 4096;
    const uintmax_t available = fs::space(mount_).available;
    ASSERT_GE(available, 3 * page);
    {
        std::string filler(size_t(available - page), 'x');
        std::FILE* f = std::fopen((mount_ / "filler").c_str(), "wb");
        ASSERT_NE(f, nullptr);
        ASSERT_EQ(std::fwrite(filler.data(), 1, filler.size(), f), filler.size());
        ASSERT_EQ(std::fclose(f), 0);
    }
    ASSERT_EQ(fs::space(mount_).available, page);
    auto r = rasterflow({"run", kSmall, "-o", target.string()});
    EXPECT_NE(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.err, "No space left on device")) << describe(r);
    EXPECT_TRUE(contains(r.err, (target / "stats.json").string() +
                                    ": cannot write file: No space left on device"))
        << describe(r);
    EXPECT_FALSE(contains(r.out, "wrote")) << describe(r);
    EXPECT_EQ(snapshot(target), before);
}

TEST_F(FullDiskTest, CompareOnAFullDiskFailsAndKeepsThePreviousOutput) {
    // Two variants' images, diffs and compare.json take about 48 KiB; five about twice that.
    ASSERT_NO_FATAL_FAILURE(mountDisk("128k"));
    const fs::path target = mount_ / "c";
    std::vector<std::string> args = {"compare", "graphs/tradeoff_depth.json", "--set",
                                     "visibility.depth_format=unorm16", "-o", target.string()};
    auto previous = rasterflow(args);
    ASSERT_EQ(previous.exitCode, 0) << describe(previous);
    const auto before = snapshot(target);
    args[3] = "visibility.depth_format=unorm16,float32,unorm24,float32_reversed";
    auto r = rasterflow(args);
    EXPECT_NE(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.err, "No space left on device")) << describe(r);
    // The file is named as it would be in the output folder, not by the staging folder.
    EXPECT_TRUE(contains(r.err, target.string() + "/")) << describe(r);
    EXPECT_FALSE(contains(r.err, ".partial")) << describe(r);
    EXPECT_FALSE(contains(r.out, "Wrote")) << describe(r);
    EXPECT_EQ(snapshot(target), before);
    EXPECT_EQ(strays(mount_, "c"), std::vector<std::string>{});
}

TEST_F(WriteFailureTest, ParallelRunsIntoOneFolderLeaveOneCompleteOutput) {
    // Eight runs at once, each at its own viewport width, into the same -o: each completes
    // (exit 0), and the folder afterwards is one run's output whole: its image has the width
    // its stats.json ran with.
    const fs::path target = tmp_ / "out";
    std::vector<ProcessResult> results(8);
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] {
            results[size_t(i)] = rasterflow({"run", kSmall, "-o", target.string(), "--set",
                                             "camera.width=" + std::to_string(40 + 8 * i)});
        });
    for (auto& t : threads)
        t.join();
    for (auto& r : results) {
        EXPECT_EQ(r.exitCode, 0) << describe(r);
        EXPECT_TRUE(contains(r.out, "wrote " + target.string() + "/")) << describe(r);
    }
    const auto stats = nlohmann::json::parse(readText(target / "stats.json"));
    const double pixels = stats["nodes"]["image"]["counters"]["pixels"].get<double>();
    const std::string png = readText(target / "image.png");
    ASSERT_GE(png.size(), 24u);
    auto be32 = [&](size_t at) {
        return (uint32_t(uint8_t(png[at])) << 24) | (uint32_t(uint8_t(png[at + 1])) << 16) |
               (uint32_t(uint8_t(png[at + 2])) << 8) | uint32_t(uint8_t(png[at + 3]));
    };
    const uint32_t width = be32(16), height = be32(20);
    EXPECT_EQ(double(width) * height, pixels);
    EXPECT_EQ(height, 48u);
    EXPECT_EQ(strays(tmp_, "out"), std::vector<std::string>{});
}

} // namespace
} // namespace rf::test
