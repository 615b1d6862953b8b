#include "apps/Graphviz.h"

#include "core/Error.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

extern char** environ;

namespace rf::cli {

void writeSvg(const std::string& dot, const std::filesystem::path& file) {
    // The file must be writable before dot runs: its own message would not say which option.
    if (std::FILE* probe = std::fopen(file.c_str(), "wb"))
        std::fclose(probe);
    else
        throw InputError(file.string() + ": error: cannot write the SVG file: " +
                         std::strerror(errno) + " (--svg FILE)");
    int in[2];
    if (::pipe(in) != 0)
        throw RunError(std::string("cannot run dot: pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, in[0], 0);
    posix_spawn_file_actions_addclose(&actions, in[1]);
    std::string fileArg = file.string();
    std::vector<char*> argv{const_cast<char*>("dot"), const_cast<char*>("-Tsvg"),
                            const_cast<char*>("-o"), fileArg.data(), nullptr};
    pid_t pid = 0;
    int spawned = posix_spawnp(&pid, "dot", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(in[0]);
    auto discard = [&file] { // no empty or half-written SVG left behind
        std::error_code ec;
        std::filesystem::remove(file, ec);
    };
    if (spawned != 0) {
        ::close(in[1]);
        discard();
        if (spawned == ENOENT)
            throw InputError(fileArg + ": error: writing SVG needs Graphviz's dot, which is not "
                                       "installed (apt-get install graphviz); --dot prints the "
                                       "DOT text for any other renderer");
        throw RunError(fileArg + ": cannot run dot: " + std::strerror(spawned));
    }
    // dot may exit before reading everything (a bad -o path): no SIGPIPE for that.
    struct sigaction ignore {
    }, previous{};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, &previous);
    for (size_t done = 0; done < dot.size();) {
        ssize_t n = ::write(in[1], dot.data() + done, dot.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        done += size_t(n);
    }
    ::close(in[1]);
    ::sigaction(SIGPIPE, &previous, nullptr);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        discard();
        throw RunError(fileArg + ": dot -Tsvg failed (" +
                       (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                          : "signal " + std::to_string(WTERMSIG(status))) +
                       ")");
    }
}

} // namespace rf::cli
