#include "apps/Commands.h"

#include "apps/Graphviz.h"
#include "apps/Compare.h"
#include "apps/Probes.h"
#include "apps/Report.h"
#include "core/engine/MemoryEstimate.h"
#include "core/io/TextFile.h"

#include <fcntl.h>
#include <stdio.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <algorithm>
#include <csignal>
#include <mutex>
#include <set>
#include <thread>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace rf::cli {

std::filesystem::path executableDir() {
    std::error_code ec;
    auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::current_path() : exe.parent_path();
}

PluginPath pluginPath(const PluginOptions& options) {
    return pluginSearchPath(executableDir(), options.pluginPaths);
}

PluginPath loadPlugins(Registry& registry, const PluginOptions& options) {
    PluginPath path = pluginPath(options);
    loadDefaultPlugins(registry, executableDir());
    for (auto& plugin : options.plugins)
        loadPluginArgument(registry, path, plugin);
    return path;
}

Graph loadGraphAndPlugins(Registry& registry, const std::string& file, const PluginOptions& options,
                          std::vector<Diagnostic>& diagnostics) {
    PluginPath path = loadPlugins(registry, options);
    Graph graph = loadGraph(file, diagnostics);
    loadGraphPlugins(registry, graph, path, diagnostics);
    registry.setAvailablePlugins(path.available());
    return graph;
}

PreparedGraph prepareGraph(Registry& registry, const GraphOptions& options) {
    std::vector<Diagnostic> diagnostics;
    PreparedGraph prepared{loadGraphAndPlugins(registry, options.graph, options, diagnostics), {}};
    for (auto& swap : options.swaps)
        applySwap(prepared.graph, registry, swap, diagnostics);
    for (auto& set : options.sets)
        applySet(prepared.graph, set, diagnostics);
    validateGraph(prepared.graph, registry, diagnostics);
    if (diagnostics.empty())
        prepared.plan =
            planGraph(prepared.graph, registry, options.probes, options.noPrune, diagnostics);
    throwIfAny(diagnostics);
    checkMemory(prepared.graph, registry, prepared.plan, options.maxMemory);
    return prepared;
}

void checkMemory(const Graph& graph, const Registry& registry, const Plan& plan,
                 const std::string& maxMemory) {
    double budget = defaultMemoryBudget();
    std::string from = "three quarters of the physical memory; --max-memory sets it";
    if (!maxMemory.empty()) {
        const std::optional<double> parsed = parseByteSize(maxMemory);
        if (!parsed)
            throw InputError("--max-memory " + maxMemory +
                             ": error: expected a size in bytes with an optional K, M, G or T "
                             "suffix, e.g. 512M or 2G");
        budget = *parsed;
        from = "--max-memory " + maxMemory;
    }
    checkMemoryBudget(graph, estimateMemory(graph, registry, plan), budget, from);
}

namespace {

// Every staging folder of this process and its target (kept after the folder is gone: the
// error that removed it is printed later).
// The staging folders that exist now, for the stop handler; and the lock it and commit()
// take, so a stop never removes a folder while it is being moved into place.
std::mutex& stagingLock() {
    static std::mutex lock;
    return lock;
}
std::set<std::string>& liveStaging() {
    static std::set<std::string> live;
    return live;
}

/// Staging folders of `target` left by runs that are gone (killed, crashed): removed, with a
/// note. A folder of a run still going (its process exists) is left alone.
void removeStaleStaging(const std::filesystem::path& target) {
    namespace fs = std::filesystem;
    const std::string prefix = "." + target.filename().string() + ".partial-";
    std::error_code ec;
    for (auto& entry : fs::directory_iterator(target.parent_path(), ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) != 0)
            continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos ||
            digits.size() > 9)
            continue;
        const pid_t pid = pid_t(std::stol(digits));
        if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH)
            continue;
        std::error_code removed;
        fs::remove_all(entry.path(), removed);
        if (!removed)
            std::cerr << "note: removed " << entry.path().string()
                      << ", the unfinished output of a run that stopped (process " << pid
                      << " is gone)\n";
    }
}

std::vector<std::pair<std::string, std::string>>& stagingNames() {
    static std::vector<std::pair<std::string, std::string>> names;
    return names;
}

} // namespace

std::string withTargetPaths(std::string message) {
    for (auto& [from, to] : stagingNames())
        for (size_t at = message.find(from); at != std::string::npos;
             at = message.find(from, at + to.size()))
            message.replace(at, from.size(), to);
    return message;
}

StagingDir::StagingDir(const std::filesystem::path& target) {
    namespace fs = std::filesystem;
    target_ = fs::absolute(target).lexically_normal();
    if (!target_.has_filename()) // "out/" normalizes to "…/out/"
        target_ = target_.parent_path();
    auto cwd = fs::current_path().lexically_normal();
    auto rel = cwd.lexically_relative(target_);
    if (target_ == target_.root_path() || (!rel.empty() && *rel.begin() != ".."))
        throw InputError(target.string() + ": error: the output folder must not be the "
                                           "working folder or one of its parents");
    std::error_code ec;
    if (fs::exists(target_, ec)) {
        if (!fs::is_directory(target_, ec))
            throw InputError(target.string() + ": error: output path exists and is not a "
                                               "folder");
        if (!fs::is_empty(target_, ec) && !fs::exists(target_ / "stats.json", ec) &&
            !fs::exists(target_ / "compare.json", ec))
            throw InputError(target.string() +
                             ": error: output folder holds files that are "
                             "not a RasterFlow run (no stats.json); choose another -o DIR");
    }
    // The folder's parent must exist or be creatable, and take the staging folder.
    auto cannot = [&](const std::string& what, const fs::path& path, const std::error_code& e) {
        return InputError(target.string() + ": error: cannot " + what + " " + path.string() + ": " +
                          e.message() + "; choose another -o DIR");
    };
    fs::create_directories(target_.parent_path(), ec);
    if (ec)
        throw cannot("create the folder", target_.parent_path(), ec);
    removeStaleStaging(target_);
    staging_ = target_.parent_path() /
               ("." + target_.filename().string() + ".partial-" + std::to_string(::getpid()));
    // Known to the stop handler before it exists: a stop while it is being made removes it.
    std::lock_guard<std::mutex> guard(stagingLock());
    stagingNames().emplace_back(staging_.string(), target_.string());
    liveStaging().insert(staging_.string());
    fs::remove_all(staging_, ec);
    fs::create_directories(staging_, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove_all(staging_, ignored);
        liveStaging().erase(staging_.string());
        staging_.clear();
        throw cannot("write into the folder", target_.parent_path(), ec);
    }
}

StagingDir::~StagingDir() {
    std::error_code ec;
    std::lock_guard<std::mutex> guard(stagingLock());
    if (!committed_ && !staging_.empty())
        std::filesystem::remove_all(staging_, ec);
    liveStaging().erase(staging_.string());
}

void installStopHandler() {
    // SIGINT and SIGTERM are blocked in every thread (the workers inherit the mask) and taken
    // by one thread of their own, where removing folders is safe: it removes the unfinished
    // output and ends the process with 128 + the signal's number, as a shell reports it.
    sigset_t stops;
    sigemptyset(&stops);
    sigaddset(&stops, SIGINT);
    sigaddset(&stops, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &stops, nullptr) != 0)
        return;
    std::thread([stops] {
        int signal = 0;
        if (sigwait(&stops, &signal) != 0)
            return;
        std::lock_guard<std::mutex> guard(stagingLock());
        std::string removed;
        for (const std::string& folder : liveStaging()) {
            std::error_code ec;
            std::filesystem::remove_all(folder, ec);
            removed += " " + withTargetPaths(folder);
        }
        std::cerr << "\nrasterflow: stopped by " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
                  << (removed.empty() ? std::string()
                                      : "; the unfinished output was removed, the previous one "
                                        "kept:" + removed)
                  << std::endl;
        std::_Exit(128 + signal);
    }).detach();
}

void StagingDir::commit() {
    std::lock_guard<std::mutex> guard(stagingLock());
    liveStaging().erase(staging_.string());
    // The finished folder replaces the previous one in one step: moved in when there is none
    // (RENAME_NOREPLACE), else swapped with it (RENAME_EXCHANGE), the previous one then removed
    // from the staging name. Several runs committing to the same folder at once each get a
    // complete folder in place for a moment, and the last one stays: never a mix of two runs,
    // never "Directory not empty".
    std::error_code ec;
    for (int attempt = 0; attempt < 100; ++attempt) {
        if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(),
                        RENAME_NOREPLACE) == 0) {
            committed_ = true;
            return;
        }
        if (errno == EEXIST || errno == ENOTEMPTY) {
            if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(),
                            RENAME_EXCHANGE) == 0) {
                committed_ = true;
                std::filesystem::remove_all(staging_, ec);
                return;
            }
            if (errno == ENOENT)
                continue; // the previous folder went away in between: move in again
        }
        if (errno == EINVAL || errno == ENOSYS) {
            // A file system without atomic exchange: replace in two steps.
            std::filesystem::remove_all(target_, ec);
            if (::rename(staging_.c_str(), target_.c_str()) == 0) {
                committed_ = true;
                return;
            }
            if (errno == EEXIST || errno == ENOTEMPTY)
                continue; // another run moved its folder in between
        }
        break;
    }
    throw RunError(target_.string() + ": cannot move the finished output into place (from " +
                   staging_.string() + "): " + std::strerror(errno));
}

Progress::Progress(bool enabled)
    : enabled_(enabled), terminal_(::isatty(2) == 1), start_(std::chrono::steady_clock::now()),
      lastLine_(start_) {}

Progress::~Progress() { clear(); }

void Progress::clear() {
    if (drawn_ && terminal_)
        std::cerr << "\r\033[K" << std::flush;
    drawn_ = false;
}

void Progress::update(const std::string& what, double fraction) {
    if (!enabled_)
        return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < 1.0)
        return;
    if (!terminal_ && std::chrono::duration<double>(now - lastLine_).count() < 2.0 && drawn_)
        return;
    lastLine_ = now;
    std::ostringstream line;
    line << "[" << std::setw(3) << int(std::lround(100.0 * fraction)) << " %] " << what << ", "
         << std::fixed << std::setprecision(1) << elapsed << " s";
    if (fraction > 0.05)
        line << ", about " << std::setprecision(0) << std::max(0.0, elapsed / fraction - elapsed)
             << " s left";
    if (terminal_)
        std::cerr << "\r" << line.str() << "\033[K" << std::flush;
    else
        std::cerr << "progress: " << line.str() << "\n";
    drawn_ = true;
}

std::vector<std::string> sweepValues(const std::string& sweep) {
    const auto eq = sweep.find('=');
    auto bad = [&](const std::string& why) {
        return InputError("--sweep " + sweep + ": error: " + why +
                          "; expected NODE.PARAM=START:STOP:STEP (STOP left out) or "
                          "NODE.PARAM=V1,V2,...");
    };
    if (eq == std::string::npos || sweep.substr(0, eq).find('.') == std::string::npos)
        throw bad("no NODE.PARAM=");
    const std::string range = sweep.substr(eq + 1);
    std::vector<std::string> values;
    if (std::count(range.begin(), range.end(), ':') == 2 && range.find(',') == std::string::npos) {
        double v[3];
        size_t from = 0;
        for (int k = 0; k < 3; ++k) {
            const size_t to = k < 2 ? range.find(':', from) : range.size();
            const std::string part = range.substr(from, to - from);
            size_t used = 0;
            try {
                v[k] = std::stod(part, &used);
            } catch (...) {
                used = 0;
            }
            if (part.empty() || used != part.size() || !std::isfinite(v[k]))
                throw bad("\"" + part + "\" is not a number");
            from = to + 1;
        }
        if (!(v[2] != 0) || (v[1] - v[0]) / v[2] <= 0)
            throw bad("the step does not lead from START towards STOP");
        const double count = std::ceil((v[1] - v[0]) / v[2] - 1e-9);
        if (count > 100000)
            throw bad("more than 100000 frames");
        for (int64_t k = 0; k < int64_t(count); ++k) {
            Json value = v[0] + double(k) * v[2];
            values.push_back(value.dump());
        }
    } else {
        for (auto& part : splitTopLevel(range))
            if (!part.empty())
                values.push_back(part);
    }
    if (values.empty())
        throw bad("no values");
    return values;
}

namespace {

/// --sweep: one frame per value into one folder, the stages that do not change computed once
/// (one value cache for all frames); each sink.image writes FILE_NNNN.png (frame_NNNN.png when
/// the graph has one image sink); stats.json is the last frame's with a "sweep" list.
int sweepCommand(const RunOptions& options, std::ostream& out) {
    const std::vector<std::string> values = sweepValues(options.sweep);
    const std::string assignment = options.sweep.substr(0, options.sweep.find('='));
    Registry registry;
    PreparedGraph first = prepareGraph(registry, options); // every error before any frame
    std::vector<std::string> imageSinks;
    for (auto& node : first.graph.nodes)
        if (node.type == "sink.image")
            imageSinks.push_back(node.id);
    std::filesystem::path outDir = options.outDir.empty()
                                       ? std::filesystem::path("out") / first.graph.name
                                       : std::filesystem::path(options.outDir);
    StagingDir staging(outDir);
    ValueCache cache;
    Progress progress(!options.quiet);
    Json frames = Json::array();
    Json lastStats;
    double wallMs = 0;
    std::vector<std::string> files;
    for (size_t k = 0; k < values.size(); ++k) {
        char number[32];
        std::snprintf(number, sizeof number, "%04zu", k);
        RunOptions frame = options;
        frame.sets.push_back(assignment + "=" + values[k]);
        for (auto& sink : imageSinks) {
            std::string stem = "frame";
            if (imageSinks.size() > 1) {
                const GraphNode& node = first.graph.nodes[size_t(first.graph.findNode(sink))];
                stem = node.params.contains("file")
                           ? std::filesystem::path(node.params["file"].get<std::string>())
                                 .replace_extension()
                                 .string()
                           : "image";
            }
            frame.sets.push_back(sink + ".file=\"" + stem + "_" + number + ".png\"");
        }
        PreparedGraph prepared = prepareGraph(registry, frame);
        ExecOptions exec;
        exec.threads = options.threads;
        exec.repeat = options.repeat;
        exec.outputDir = staging.path();
        exec.noPrune = options.noPrune;
        exec.cache = &cache;
        exec.progress = [&](size_t done, size_t total, const GraphNode& node) {
            progress.update("frame " + std::to_string(k + 1) + "/" +
                                std::to_string(values.size()) + ": " + node.id,
                            (double(k) + (total ? double(done) / double(total) : 0)) /
                                double(values.size()));
        };
        RunResult result = executeGraph(prepared.graph, registry, prepared.plan, exec);
        wallMs += result.wallMs;
        Json cached = Json::array();
        for (auto& run : result.nodes)
            if (run.cached)
                cached.push_back(run.id);
        Json written = Json::array();
        for (auto& sink : imageSinks) {
            const GraphNode& node = prepared.graph.nodes[size_t(prepared.graph.findNode(sink))];
            written.push_back(node.params["file"]);
            files.push_back(node.params["file"].get<std::string>());
        }
        frames.push_back({{"value", Json::parse(values[k], nullptr, false).is_discarded()
                                        ? Json(values[k])
                                        : Json::parse(values[k])},
                          {"files", written},
                          {"total_ms", result.totalMs},
                          {"reused", cached}});
        if (k + 1 == values.size()) {
            for (auto& probe : prepared.plan.probes)
                writeProbe(*result.values.at(probe.str()), probe.str(),
                           staging.path() / "probes");
            lastStats = statsJson(prepared.graph, prepared.plan, result);
        }
    }
    progress.clear();
    lastStats["sweep"] = {{"param", assignment}, {"frames", frames}};
    writeFileChecked(staging.path() / "stats.json",
                     lastStats.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
    if (options.report)
        writeRunReport(staging.path(), lastStats, &first.graph, &registry, nullptr,
                       options.commandLine);
    staging.commit();
    if (!options.quiet)
        out << "wrote " << outDir.string() << "/ (" << values.size() << " frames of " << assignment
            << ": " << (files.empty() ? "no image sink" : files.front())
            << (files.size() > 1 ? " ... " + files.back() : "") << ", stats.json"
            << (options.report ? ", report.html" : "") << ") in " << std::fixed
            << std::setprecision(1) << wallMs << " ms\n";
    return 0;
}

} // namespace

void printWrote(std::ostream& out, const std::filesystem::path& outDir, double ms,
                const std::string& tail) {
    std::vector<std::string> names;
    for (auto& entry : std::filesystem::directory_iterator(outDir))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    out << "wrote " << outDir.string() << "/ (";
    for (size_t i = 0; i < names.size(); ++i)
        out << (i ? ", " : "") << names[i];
    out << ") in " << std::fixed << std::setprecision(1) << ms << " ms" << tail << "\n";
}

int runCommand(const RunOptions& options, std::ostream& out) {
    if (!options.sweep.empty())
        return sweepCommand(options, out);
    Registry registry;
    PreparedGraph prepared = prepareGraph(registry, options);
    const Graph& graph = prepared.graph;

    std::filesystem::path outDir = options.outDir.empty()
                                       ? std::filesystem::path("out") / graph.name
                                       : std::filesystem::path(options.outDir);
    StagingDir staging(outDir);
    ExecOptions exec;
    exec.threads = options.threads;
    exec.repeat = options.repeat;
    exec.outputDir = staging.path();
    exec.noPrune = options.noPrune;
    exec.keepOnly.emplace(); // a value lives until its last reader ran: probes are kept
    for (auto& probe : prepared.plan.probes)
        exec.keepOnly->insert(probe.str());
    Progress progress(!options.quiet);
    exec.progress = [&](size_t done, size_t total, const GraphNode& node) {
        progress.update(node.id + " (" + node.type + ")", total ? double(done) / double(total) : 0);
    };
    RunResult result = executeGraph(graph, registry, prepared.plan, exec);
    progress.clear();
    for (auto& probe : prepared.plan.probes)
        writeProbe(*result.values.at(probe.str()), probe.str(), staging.path() / "probes");
    // The graph's file name comes from the command line and need not be UTF-8: replaced
    // (U+FFFD) rather than thrown on by dump().
    const Json stats = statsJson(graph, prepared.plan, result);
    writeFileChecked(staging.path() / "stats.json",
                     stats.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
    if (options.report)
        writeRunReport(staging.path(), stats, &graph, &registry, &result, options.commandLine);
    staging.commit();
    if (!options.quiet)
        printWrote(out, outDir, result.wallMs);
    return 0;
}

int validateCommand(const GraphOptions& options, std::ostream& out) {
    Registry registry;
    PreparedGraph prepared = prepareGraph(registry, options);
    std::vector<Diagnostic> diagnostics;
    checkInputFiles(prepared.graph, registry, diagnostics); // what running would read
    throwIfAny(diagnostics);
    out << options.graph << ": ok (" << prepared.graph.nodes.size() << " nodes, "
        << prepared.graph.links.size() << " links)\n";
    return 0;
}

int explainCommand(const ExplainOptions& options, std::ostream& out) {
    Registry registry;
    PreparedGraph prepared = prepareGraph(registry, options);
    const Graph& graph = prepared.graph;
    const Plan& plan = prepared.plan;
    if (!options.svg.empty())
        writeSvg(graph.dot(), options.svg);
    if (options.dot) {
        out << graph.dot();
        return 0;
    }

    auto types = resolveOutputTypes(graph, registry);
    out << graph.file << ": " << graph.nodes.size() << " nodes, " << graph.links.size()
        << " links\n\nruns, in this order:\n";
    int step = 0;
    for (int i : plan.order) {
        if (!plan.runs[size_t(i)])
            continue;
        const GraphNode& node = graph.nodes[size_t(i)];
        out << "  " << std::setw(2) << ++step << ". " << node.id << " (" << node.type << ")";
        std::string outs;
        for (auto& [port, type] : types)
            if (port.rfind(node.id + ".", 0) == 0)
                outs += (outs.empty() ? "" : ", ") + port.substr(node.id.size() + 1) + ": " +
                        type.str();
        if (!outs.empty())
            out << " -> " << outs;
        out << "  [" << plan.reasons[size_t(i)] << "]\n";
        for (auto& note : node.swapNotes)
            out << "      note: " << note << "\n";
    }
    bool header = false;
    for (size_t i = 0; i < graph.nodes.size(); ++i) {
        if (plan.runs[i])
            continue;
        if (!header)
            out << "\ndoes not run:\n";
        header = true;
        out << "  " << graph.nodes[i].id << " (" << graph.nodes[i].type << "): " << plan.reasons[i]
            << "\n";
    }
    if (!options.staticOnly) {
        // The data-dependent rules decide while the graph runs: run it where nothing is kept.
        auto scratch = std::filesystem::temp_directory_path() /
                       ("rasterflow-explain-" + std::to_string(::getpid()));
        std::filesystem::create_directories(scratch);
        ExecOptions exec;
        exec.outputDir = scratch;
        exec.noPrune = options.noPrune;
        RunResult result;
        try {
            result = executeGraph(graph, registry, plan, exec);
        } catch (...) {
            std::filesystem::remove_all(scratch);
            throw;
        }
        std::filesystem::remove_all(scratch);
        out << "\ndecisions while running (the picture is the same with --no-prune):\n";
        bool any = false;
        for (auto& run : result.nodes) {
            if (!run.shortcut.empty()) {
                out << "  " << run.id << " (" << run.type << "): " << run.shortcut << "\n";
                any = true;
            }
            for (auto& note : run.notes) {
                out << "  " << run.id << " (" << run.type << "): " << note << "\n";
                any = true;
            }
        }
        if (!any)
            out << "  none: every stage that runs does its full work\n";
        header = false;
        for (auto& run : result.nodes)
            for (auto& [port, box] : run.bounds) {
                if (!header)
                    out << "\nbounding boxes (x, y, z of each geometry output, in its space):\n";
                header = true;
                out << "  " << run.id << "." << port << " @" << box["space"].get<std::string>()
                    << ": ";
                if (box["min"].is_null())
                    out << "empty\n";
                else
                    out << "[" << box["min"][0].get<double>() << ", " << box["min"][1].get<double>()
                        << ", " << box["min"][2].get<double>() << "] - ["
                        << box["max"][0].get<double>() << ", " << box["max"][1].get<double>()
                        << ", " << box["max"][2].get<double>() << "]\n";
            }
    }
    out << "\nmemory: " << estimateMemory(graph, registry, plan).describe()
        << " estimated before running; the budget is "
        << bytesText(options.maxMemory.empty() ? defaultMemoryBudget()
                                               : parseByteSize(options.maxMemory).value_or(0))
        << "\n";
    if (!plan.probes.empty()) {
        out << "\nprobes:\n";
        for (auto& p : plan.probes)
            out << "  " << p.str() << "\n";
    }
    return 0;
}

namespace {

Json declJson(const NodeDecl& decl, const Registry& registry) {
    auto ports = [](const std::vector<PortDecl>& list) {
        Json out = Json::array();
        for (auto& p : list) {
            Json port = {{"name", p.name},
                         {"type", p.type.str()},
                         {"kind", payloadName(p.type.kind)},
                         {"optional", p.optional},
                         {"repeatable", p.repeatable},
                         {"doc", p.doc}};
            if (p.type.isGeometry())
                port["space"] = spaceName(p.type.space);
            if (!p.spaceFrom.empty())
                port["space_from"] = p.spaceFrom;
            if (!p.spaceParam.empty())
                port["space_param"] = p.spaceParam;
            out.push_back(port);
        }
        return out;
    };
    Json params = Json::array();
    for (auto& p : decl.params) {
        Json param = {
            {"name", p.name}, {"type", p.typeName()}, {"default", p.defaultValue}, {"doc", p.doc}};
        if (p.type == ParamType::Choice)
            param["choices"] = p.choices;
        else if (!p.rangeText().empty())
            param["range"] = p.rangeText();
        if (!p.readWhenDoc.empty())
            param["read_when"] = p.readWhenDoc;
        params.push_back(param);
    }
    return {{"type", decl.type},
            {"doc", decl.brief},
            {"sink", decl.sink},
            {"plugin", registry.originOf(decl.type)},
            {"inputs", ports(decl.inputs)},
            {"outputs", ports(decl.outputs)},
            {"params", params}};
}

} // namespace

int nodesCommand(const PluginOptions& plugins, bool json, std::ostream& out) {
    Registry registry;
    loadPlugins(registry, plugins);
    if (json) {
        Json all = Json::array();
        for (auto* decl : registry.all())
            all.push_back(declJson(*decl, registry));
        out << Json{{"format", kGraphFormat}, {"nodes", all}}.dump(2) << "\n";
        return 0;
    }
    for (auto* decl : registry.all()) {
        out << decl->type << " — " << decl->brief << "\n";
        for (auto& p : decl->inputs)
            out << "    in   " << std::left << std::setw(12) << p.name << std::setw(16)
                << p.type.str() << p.doc << (p.optional ? " (optional)" : "")
                << (p.repeatable ? " (repeatable)" : "") << "\n";
        for (auto& p : decl->outputs)
            out << "    out  " << std::left << std::setw(12) << p.name << std::setw(16)
                << p.type.str() << p.doc << "\n";
        for (auto& p : decl->params) {
            std::string range = p.rangeText();
            out << "    param " << std::left << std::setw(16) << p.name
                << (p.name.size() >= 16 ? " " : "") << p.typeName()
                << (range.empty() ? "" : " " + range) << ", default " << p.defaultValue.dump()
                << ": " << p.doc
                << (p.readWhenDoc.empty() ? "" : " (read when " + p.readWhenDoc + ")") << "\n";
        }
        out << "\n";
    }
    return 0;
}

} // namespace rf::cli
