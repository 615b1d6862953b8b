// Runs the rasterflow executable as a child process and captures what it prints.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rf::test {

/// What a finished child process printed and how it ended.
struct ProcessResult {
    int exitCode = -1; ///< exit status, or -1 when killed by a signal (see signal)
    int signal = 0;
    bool timedOut = false;
    std::string out; ///< everything written to stdout
    std::string err; ///< everything written to stderr
};

/// Runs `program args...` in folder `cwd`, stdin from /dev/null, stdout and stderr captured
/// separately. A child still running after `timeoutSeconds` is killed (timedOut = true).
/// `fileSizeLimit` ≥ 0 sets the child's RLIMIT_FSIZE (bytes per file; the child keeps the
/// default SIGXFSZ action, so a program that does not ignore it dies by that signal);
/// `addressSpaceLimit` ≥ 0 its RLIMIT_AS (ulimit -v, in bytes).
inline ProcessResult runProcess(const std::string& program, const std::vector<std::string>& args,
                                const std::filesystem::path& cwd, int timeoutSeconds = 120,
                                long long fileSizeLimit = -1, long long addressSpaceLimit = -1) {
    int outPipe[2], errPipe[2];
    // Close-on-exec, so children started at the same time from other threads do not hold
    // each other's pipes open.
    if (::pipe2(outPipe, O_CLOEXEC) != 0 || ::pipe2(errPipe, O_CLOEXEC) != 0)
        throw std::runtime_error("pipe() failed");
    std::vector<std::string> argvStrings{program};
    argvStrings.insert(argvStrings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argvStrings)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    std::string cwdString = cwd.string();

    pid_t pid = ::fork();
    if (pid < 0)
        throw std::runtime_error("fork() failed");
    if (pid == 0) {
        // Child: only async-signal-safe calls until exec.
        int devNull = ::open("/dev/null", O_RDONLY);
        if (devNull >= 0)
            ::dup2(devNull, 0);
        ::dup2(outPipe[1], 1);
        ::dup2(errPipe[1], 2);
        ::close(outPipe[0]);
        ::close(outPipe[1]);
        ::close(errPipe[0]);
        ::close(errPipe[1]);
        if (::chdir(cwdString.c_str()) != 0)
            ::_exit(126);
        if (fileSizeLimit >= 0) {
            rlimit limit{rlim_t(fileSizeLimit), rlim_t(fileSizeLimit)};
            if (::setrlimit(RLIMIT_FSIZE, &limit) != 0)
                ::_exit(125);
        }
        if (addressSpaceLimit >= 0) {
            rlimit limit{rlim_t(addressSpaceLimit), rlim_t(addressSpaceLimit)};
            if (::setrlimit(RLIMIT_AS, &limit) != 0)
                ::_exit(125);
        }
        ::execv(program.c_str(), argv.data());
        ::_exit(127);
    }
    ::close(outPipe[1]);
    ::close(errPipe[1]);

    ProcessResult result;
    pollfd fds[2] = {{outPipe[0], POLLIN, 0}, {errPipe[0], POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    int open = 2;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(timeoutSeconds);
    while (open > 0) {
        auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                        deadline - std::chrono::steady_clock::now())
                        .count();
        if (left <= 0) {
            result.timedOut = true;
            ::kill(pid, SIGKILL);
            break;
        }
        int ready = ::poll(fds, 2, int(left));
        if (ready < 0 && errno == EINTR)
            continue;
        if (ready < 0)
            break;
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            char buffer[4096];
            ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[i]->append(buffer, size_t(n));
            } else if (n == 0 || errno != EINTR) {
                ::close(fds[i].fd);
                fds[i].fd = -1;
                --open;
            }
        }
    }
    for (auto& fd : fds)
        if (fd.fd >= 0)
            ::close(fd.fd);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status))
        result.exitCode = WEXITSTATUS(status);
    else if (WIFSIGNALED(status))
        result.signal = WTERMSIG(status);
    return result;
}

/// The rasterflow executable of this build.
inline std::string rasterflowExe() { return std::string(RF_BIN_DIR) + "/rasterflow"; }

/// Runs `rasterflow args...` from the repository root.
inline ProcessResult rasterflow(const std::vector<std::string>& args) {
    return runProcess(rasterflowExe(), args, RF_SOURCE_DIR);
}

inline std::string readText(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot read " + file.string());
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// "exit 2, signal 0, stdout: ..., stderr: ..." for failure messages.
inline std::string describe(const ProcessResult& r) {
    return "exit " + std::to_string(r.exitCode) +
           (r.signal ? ", signal " + std::to_string(r.signal) : std::string()) +
           (r.timedOut ? ", timed out" : "") + "\n--- stdout ---\n" + r.out + "--- stderr ---\n" +
           r.err;
}

} // namespace rf::test
