// Ctrl-C and SIGTERM during a run: a clean stop with a message, exit 128 + the signal, the
// unfinished staging folder removed and the previous output kept; and a staging folder left
// by a run that died is removed by the next run into the same folder.
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace rf::test {
namespace {

namespace fs = std::filesystem;

using StopTest = TempDirTest;

/// Names in `dir` that start with `prefix`.
std::vector<std::string> namesStartingWith(const fs::path& dir, const std::string& prefix) {
    std::vector<std::string> names;
    for (auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename().string().rfind(prefix, 0) == 0)
            names.push_back(entry.path().filename().string());
    return names;
}

TEST_F(StopTest, ASignalDuringARunRemovesTheUnfinishedOutputAndKeepsThePreviousOne) {
    const fs::path target = tmp_ / "out";
    auto first = rasterflow({"run", "graphs/default.json", "-o", target.string()});
    ASSERT_EQ(first.exitCode, 0) << describe(first);
    const std::string image = readText(target / "image.png");
    const std::string stats = readText(target / "stats.json");

    for (int signal : {SIGINT, SIGTERM}) {
        SCOPED_TRACE(signal == SIGINT ? "SIGINT" : "SIGTERM");
        const fs::path err = tmp_ / ("err" + std::to_string(signal));
        // A run of several seconds: a 1.3M-triangle sphere, each stage 40 times.
        const pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            if (::chdir(RF_SOURCE_DIR) != 0)
                ::_exit(126);
            const std::string out = target.string(), errFile = err.string();
            std::FILE* e = std::freopen(errFile.c_str(), "w", stderr);
            std::FILE* o = std::freopen("/dev/null", "w", stdout);
            (void)e;
            (void)o;
            const std::string exe = rasterflowExe();
            ::execl(exe.c_str(), exe.c_str(), "run", "graphs/default.json", "-o", out.c_str(),
                    "--set", "mesh.shape=icosphere", "--set", "mesh.level=8", "--repeat", "40",
                    static_cast<char*>(nullptr));
            ::_exit(127);
        }
        // Wait until the run is under way (its staging folder exists), then stop it.
        bool started = false;
        for (int i = 0; i < 600 && !started; ++i) {
            started = !namesStartingWith(tmp_, ".out.partial-").empty();
            if (!started)
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        EXPECT_TRUE(started);
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        ::kill(pid, signal);
        int status = 0;
        ASSERT_EQ(::waitpid(pid, &status, 0), pid);
        ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
        EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
        const std::string message = readText(err);
        EXPECT_NE(message.find(std::string("rasterflow: stopped by ") +
                               (signal == SIGINT ? "SIGINT" : "SIGTERM")),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("the previous one kept: " + target.string()), std::string::npos)
            << message;
        EXPECT_EQ(namesStartingWith(tmp_, ".out.partial-"), std::vector<std::string>{});
        EXPECT_EQ(readText(target / "image.png"), image);
        EXPECT_EQ(readText(target / "stats.json"), stats);
    }
}

TEST_F(StopTest, TheNextRunRemovesAStagingFolderLeftByARunThatDied) {
    // A process id that is gone: a child that has exited and been reaped.
    const pid_t gone = ::fork();
    ASSERT_GE(gone, 0);
    if (gone == 0)
        ::_exit(0);
    ASSERT_EQ(::waitpid(gone, nullptr, 0), gone);
    const fs::path stale = tmp_ / (".out.partial-" + std::to_string(gone));
    fs::create_directories(stale / "probes");
    writeFile(".out.partial-" + std::to_string(gone) + "/image.png", "half a PNG");
    // One of this very process (alive) is left alone.
    const fs::path alive = tmp_ / (".out.partial-" + std::to_string(::getpid()));
    fs::create_directories(alive);

    auto r = rasterflow({"run", "tests/cli/graphs/small.json", "-o", tmp("out")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_FALSE(fs::exists(stale));
    EXPECT_TRUE(fs::exists(alive));
    EXPECT_NE(r.err.find("note: removed " + stale.string() +
                         ", the unfinished output of a run that stopped (process " +
                         std::to_string(gone) + " is gone)"),
              std::string::npos)
        << r.err;
    fs::remove_all(alive);
}

} // namespace
} // namespace rf::test

namespace rf::test {
namespace {

/// `args` with "-o DIR" after them.
std::vector<std::string> withOutput(std::vector<std::string> args, const std::string& dir) {
    args.push_back("-o");
    args.push_back(dir);
    return args;
}

TEST_F(StopTest, ARunOfSecondsReportsProgressOnStderrAndAShortOneDoesNot) {
    const std::vector<std::string> slow = {"run",     "graphs/default.json",
                                           "--set",   "mesh.shape=icosphere",
                                           "--set",   "mesh.level=7",
                                           "--repeat", "25"};
    auto r = rasterflow(withOutput(slow, tmp("slow")));
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    // Not a terminal: plain lines, "progress: [ NN %] NODE (TYPE), T s, ...".
    const auto at = r.err.find("progress: [");
    ASSERT_NE(at, std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" %] ", at), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no redrawing when not a terminal";

    std::vector<std::string> quiet = withOutput(slow, tmp("quiet"));
    quiet.push_back("--quiet");
    auto q = rasterflow(quiet);
    ASSERT_EQ(q.exitCode, 0) << describe(q);
    EXPECT_EQ(q.err, "");
    EXPECT_EQ(q.out, "");

    auto fast = rasterflow({"run", "tests/cli/graphs/small.json", "-o", tmp("fast")});
    ASSERT_EQ(fast.exitCode, 0) << describe(fast);
    EXPECT_EQ(fast.err, "");
}

TEST_F(StopTest, ACompareOfSecondsReportsProgressOnStderrUnlessQuiet) {
    const std::vector<std::string> slow = {"compare",    "graphs/default.json",
                                           "--set",      "mesh.shape=icosphere",
                                           "--set",      "mesh.level=7",
                                           "--set",      "visibility.depth_format=unorm24,float32",
                                           "--repeat",   "8",
                                           "--max-runs", "8"};
    auto r = rasterflow(withOutput(slow, tmp("slow")));
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    const auto at = r.err.find("progress: [");
    ASSERT_NE(at, std::string::npos) << r.err;
    EXPECT_NE(r.err.find("variant ", at), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no redrawing when not a terminal";

    std::vector<std::string> quiet = withOutput(slow, tmp("quiet"));
    quiet.push_back("--quiet");
    auto q = rasterflow(quiet);
    ASSERT_EQ(q.exitCode, 0) << describe(q);
    EXPECT_EQ(q.err.find("progress:"), std::string::npos) << q.err;
    EXPECT_NE(q.out.find("depth_format=float32"), std::string::npos) << "the table still prints";
}

} // namespace
} // namespace rf::test
