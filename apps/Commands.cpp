#include "apps/Commands.h"

#include "apps/Graphviz.h"
#include "apps/Probes.h"
#include "apps/Report.h"
#include "core/engine/MemoryEstimate.h"
#include "core/io/TextFile.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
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
    staging_ = target_.parent_path() /
               ("." + target_.filename().string() + ".partial-" + std::to_string(::getpid()));
    fs::remove_all(staging_, ec);
    fs::create_directories(staging_, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove_all(staging_, ignored);
        staging_.clear();
        throw cannot("write into the folder", target_.parent_path(), ec);
    }
    stagingNames().emplace_back(staging_.string(), target_.string());
}

StagingDir::~StagingDir() {
    std::error_code ec;
    if (!committed_ && !staging_.empty())
        std::filesystem::remove_all(staging_, ec);
}

void StagingDir::commit() {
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

int runCommand(const RunOptions& options, std::ostream& out) {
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
    RunResult result = executeGraph(graph, registry, prepared.plan, exec);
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
    if (!options.quiet) {
        std::vector<std::string> names;
        for (auto& entry : std::filesystem::directory_iterator(outDir))
            names.push_back(entry.path().filename().string());
        std::sort(names.begin(), names.end());
        out << "wrote " << outDir.string() << "/ (";
        for (size_t i = 0; i < names.size(); ++i)
            out << (i ? ", " : "") << names[i];
        out << ") in " << std::fixed << std::setprecision(1) << result.wallMs << " ms\n";
    }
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
