#include "core/engine/PluginPath.h"

#include "core/engine/Suggest.h"

#include <cctype>
#include <cstdlib>

#ifndef RASTERFLOW_PLUGIN_DIR_FROM_BIN
#define RASTERFLOW_PLUGIN_DIR_FROM_BIN "../lib/rasterflow/plugins"
#endif

namespace rf {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kPrefix = "rfplugin_";
constexpr std::string_view kSuffix = ".so";

fs::path absoluteNormal(const fs::path& p) {
    std::error_code ec;
    fs::path out = fs::absolute(p, ec).lexically_normal();
    if (!out.has_filename() && out != out.root_path()) // "dir/" normalizes to "dir/"
        out = out.parent_path();
    return out;
}

} // namespace

std::string pluginFileName(const std::string& name) {
    return std::string(kPrefix) + name + std::string(kSuffix);
}

std::string pluginNameProblem(const std::string& name) {
    if (name.empty())
        return "a plugin name must not be empty";
    for (char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
            return "a plugin name uses only letters, digits, _ and -";
    return "";
}

bool isPluginFileName(const std::string& fileName) {
    if (fileName.size() <= kPrefix.size() + kSuffix.size() || fileName.rfind(kPrefix, 0) != 0 ||
        fileName.compare(fileName.size() - kSuffix.size(), kSuffix.size(), kSuffix) != 0)
        return false;
    return pluginNameProblem(fileName.substr(kPrefix.size(), fileName.size() - kPrefix.size() -
                                                                 kSuffix.size())) == "";
}

std::vector<fs::path> defaultPluginFolders(const fs::path& exeDir) {
    std::vector<fs::path> dirs{absoluteNormal(exeDir)};
    fs::path installed = absoluteNormal(exeDir / RASTERFLOW_PLUGIN_DIR_FROM_BIN);
    if (installed != dirs.front())
        dirs.push_back(installed);
    return dirs;
}

void PluginPath::add(const fs::path& dir, std::string origin) {
    fs::path full = absoluteNormal(dir);
    for (auto& f : folders_)
        if (f.dir == full)
            return;
    folders_.push_back({full, std::move(origin)});
}

std::optional<fs::path> PluginPath::find(const std::string& name) const {
    if (!pluginNameProblem(name).empty())
        return std::nullopt;
    for (auto& f : folders_) {
        std::error_code ec;
        fs::path file = f.dir / pluginFileName(name);
        if (fs::is_regular_file(file, ec))
            return file;
    }
    return std::nullopt;
}

std::map<std::string, fs::path> PluginPath::available() const {
    std::map<std::string, fs::path> plugins;
    for (auto& f : folders_) {
        std::error_code ec;
        if (!fs::is_directory(f.dir, ec))
            continue;
        for (auto& entry : fs::directory_iterator(f.dir, ec)) {
            std::string fileName = entry.path().filename().string();
            if (!isPluginFileName(fileName) || !entry.is_regular_file(ec))
                continue;
            std::string name =
                fileName.substr(kPrefix.size(), fileName.size() - kPrefix.size() - kSuffix.size());
            plugins.emplace(name, entry.path()); // the first folder wins, as in find()
        }
    }
    return plugins;
}

std::string PluginPath::notFound(const std::string& name) const {
    std::string searched;
    for (auto& f : folders_) {
        std::error_code ec;
        searched += (searched.empty() ? "" : ", ") + f.dir.string() + " (" + f.origin +
                    (fs::is_directory(f.dir, ec) ? "" : ", missing") + ")";
    }
    std::vector<std::string> names;
    for (auto& [n, file] : available())
        names.push_back(n);
    return "no plugin \"" + name + "\"" + didYouMean(name, names) + ": " + pluginFileName(name) +
           " is not in any of " + searched +
           "; add its folder with --plugin-path DIR or RASTERFLOW_PLUGIN_PATH";
}

PluginPath pluginSearchPath(const fs::path& exeDir,
                            const std::vector<std::string>& pluginPathOptions) {
    PluginPath path;
    for (auto& dir : pluginPathOptions) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec))
            throw InputError(std::vector<Diagnostic>{
                {{"--plugin-path " + dir, 0, 0},
                 absoluteNormal(dir).string() +
                     (fs::exists(dir, ec) ? " is not a folder (--plugin-path takes folders; "
                                            "load a file with --plugin FILE)"
                                          : " does not exist")}});
        path.add(dir, "--plugin-path");
    }
    if (const char* env = std::getenv("RASTERFLOW_PLUGIN_PATH")) {
        const std::string list = env;
        size_t start = 0;
        while (start <= list.size()) {
            size_t end = list.find(':', start);
            if (end == std::string::npos)
                end = list.size();
            if (end > start) {
                fs::path dir = list.substr(start, end - start);
                std::error_code ec;
                if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
                    throw InputError(std::vector<Diagnostic>{
                        {{"RASTERFLOW_PLUGIN_PATH", 0, 0},
                         absoluteNormal(dir).string() +
                             " is a file; the variable lists folders to look plugin names up "
                             "in (load a file with --plugin FILE)"}});
                path.add(dir, "RASTERFLOW_PLUGIN_PATH"); // a missing folder is skipped, as in PATH
            }
            start = end + 1;
        }
    }
    auto defaults = defaultPluginFolders(exeDir);
    for (size_t i = 0; i < defaults.size(); ++i)
        path.add(defaults[i], i == 0 ? "next to the executable" : "the installed plugin folder");
    return path;
}

void loadPluginArgument(Registry& registry, const PluginPath& path, const std::string& arg) {
    const bool isFile = arg.find('/') != std::string::npos ||
                        (arg.size() > kSuffix.size() &&
                         arg.compare(arg.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0);
    if (isFile) {
        loadPlugin(registry, arg);
        return;
    }
    const SourceLoc where{"--plugin " + arg, 0, 0};
    if (std::string problem = pluginNameProblem(arg); !problem.empty())
        throw InputError(std::vector<Diagnostic>{
            {where, problem + " (or give a file: a path with a '/' or ending in .so)"}});
    auto file = path.find(arg);
    if (!file)
        throw InputError(std::vector<Diagnostic>{{where, path.notFound(arg)}});
    loadPlugin(registry, *file);
}

void loadGraphPlugins(Registry& registry, const Graph& graph, const PluginPath& path,
                      std::vector<Diagnostic>& diagnostics) {
    for (auto& plugin : graph.plugins) {
        auto file = path.find(plugin.name);
        if (!file) {
            diagnostics.push_back({plugin.loc, path.notFound(plugin.name)});
            registry.markNotLoaded(plugin.name);
            continue;
        }
        try {
            loadPlugin(registry, *file);
        } catch (const InputError& e) {
            // The loader's diagnostic is located at the file; here it is the graph's entry.
            std::string reason = e.diagnostics().empty()
                                     ? std::string(e.what())
                                     : file->string() + ": " + e.diagnostics().front().message;
            diagnostics.push_back({plugin.loc, "plugin \"" + plugin.name + "\": " + reason});
            registry.markNotLoaded(plugin.name);
        }
    }
}

} // namespace rf
