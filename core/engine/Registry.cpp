#include "core/engine/Registry.h"

#include "core/engine/PluginPath.h"

#include <dlfcn.h>

#include <algorithm>
#include <fstream>

namespace rf {

namespace {

/// "plugin example (/full/path/rfplugin_example.so)", or the origin alone when built in.
std::string originWithFile(const std::string& origin, const std::filesystem::path& file) {
    if (file.empty())
        return origin;
    auto open = origin.find(" (");
    return (open == std::string::npos ? origin : origin.substr(0, open)) + " (" + file.string() +
           ")";
}

} // namespace

void Registry::add(NodeDecl decl) {
    auto type = decl.type;
    if (decls_.count(type))
        throw InputError("node type \"" + type + "\" is registered twice: by " +
                         originWithFile(origins_[type], originFiles_[type]) + " and by " +
                         originWithFile(origin_, originFile_));
    origins_[type] = origin_;
    originFiles_[type] = originFile_;
    decls_.emplace(type, std::move(decl));
}

const NodeDecl* Registry::find(const std::string& type) const {
    auto it = decls_.find(type);
    return it == decls_.end() ? nullptr : &it->second;
}

std::vector<const NodeDecl*> Registry::all() const {
    std::vector<const NodeDecl*> out;
    for (auto& [name, decl] : decls_)
        out.push_back(&decl);
    return out;
}

std::string Registry::originOf(const std::string& type) const {
    auto it = origins_.find(type);
    return it == origins_.end() ? "" : it->second;
}

std::string Registry::closest(const std::string& type) const {
    std::vector<std::string> names;
    for (auto& [name, decl] : decls_)
        names.push_back(name);
    return closestMatch(type, names, 3);
}

std::string Registry::pluginHint(const std::string& type) const {
    auto dot = type.find('.');
    if (dot == std::string::npos || find(type))
        return "";
    auto it = available_.find(type.substr(0, dot));
    std::error_code ec;
    if (it == available_.end() || isLoaded(std::filesystem::canonical(it->second, ec)))
        return "";
    const std::string& name = it->first;
    return "plugin \"" + name + "\" (" + it->second.string() +
           ") is on the plugin path but not loaded and may provide it: add \"plugins\": [\"" +
           name + "\"] to the graph, or run with --plugin " + name;
}

void loadPlugin(Registry& registry, const std::filesystem::path& file) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path full = fs::absolute(file, ec).lexically_normal();
    const std::string name = full.string();
    auto refused = [&](const std::string& reason) {
        return InputError(std::vector<Diagnostic>{{{name, 0, 0}, reason}});
    };
    if (!fs::exists(full, ec))
        throw refused("plugin file does not exist");
    if (!std::ifstream(full).good())
        throw refused("plugin file cannot be read");
    const fs::path canonical = fs::canonical(full, ec);
    if (!ec && registry.isLoaded(canonical))
        return; // the same file named twice (--plugin, the graph, a folder) loads once
    void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
        throw refused(std::string("cannot load plugin: ") + dlerror());
    using EntryFn = const PluginInfo* (*)();
    auto entry = reinterpret_cast<EntryFn>(dlsym(handle, "rasterflow_plugin"));
    if (!entry) {
        dlclose(handle);
        throw refused("not a RasterFlow plugin (no rasterflow_plugin function)");
    }
    const PluginInfo* info = entry();
    if (!info || info->abiVersion != kPluginAbiVersion) {
        int abi = info ? info->abiVersion : -1;
        dlclose(handle);
        throw refused("plugin was built for plugin ABI version " + std::to_string(abi) +
                      ", this rasterflow needs version " + std::to_string(kPluginAbiVersion) +
                      "; rebuild the plugin");
    }
    // The handle stays open: the registry holds functions that live in the library.
    registry.setOrigin("plugin " + std::string(info->name ? info->name : "?") + " (" +
                           full.filename().string() + ")",
                       full);
    try {
        info->registerNodes(registry);
    } catch (...) {
        registry.setOrigin("built in");
        throw;
    }
    registry.setOrigin("built in");
    registry.markLoaded(ec ? full : canonical);
}

void loadPluginFolder(Registry& registry, const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        return;
    std::vector<std::filesystem::path> files;
    for (auto& entry : std::filesystem::directory_iterator(dir, ec))
        if (isPluginFileName(entry.path().filename().string()))
            files.push_back(entry.path());
    std::sort(files.begin(), files.end()); // load order does not depend on the file system
    for (auto& f : files)
        loadPlugin(registry, f);
}

void loadDefaultPlugins(Registry& registry, const std::filesystem::path& exeDir) {
    for (auto& dir : defaultPluginFolders(exeDir))
        loadPluginFolder(registry, dir);
}

} // namespace rf
