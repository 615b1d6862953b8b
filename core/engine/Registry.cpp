#include "core/engine/Registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

namespace rf {

void Registry::add(NodeDecl decl) {
    auto type = decl.type;
    if (decls_.count(type))
        throw InputError("node type \"" + type + "\" is registered twice: by " + origins_[type] +
                         " and by " + origin_);
    origins_[type] = origin_;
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

void loadPlugin(Registry& registry, const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        throw InputError(name + ": error: plugin file does not exist");
    if (!std::ifstream(file).good())
        throw InputError(name + ": error: plugin file cannot be read");
    void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
        throw InputError(name + ": error: cannot load plugin: " + dlerror());
    using EntryFn = const PluginInfo* (*)();
    auto entry = reinterpret_cast<EntryFn>(dlsym(handle, "rasterflow_plugin"));
    if (!entry) {
        dlclose(handle);
        throw InputError(name + ": error: not a RasterFlow plugin (no rasterflow_plugin function)");
    }
    const PluginInfo* info = entry();
    if (!info || info->abiVersion != kPluginAbiVersion) {
        int abi = info ? info->abiVersion : -1;
        dlclose(handle);
        throw InputError(name + ": error: plugin was built for plugin ABI version " +
                         std::to_string(abi) + ", this rasterflow needs version " +
                         std::to_string(kPluginAbiVersion) + "; rebuild the plugin");
    }
    // The handle stays open: the registry holds functions that live in the library.
    registry.setOrigin("plugin " + std::string(info->name ? info->name : "?") + " (" +
                       file.filename().string() + ")");
    info->registerNodes(registry);
    registry.setOrigin("built in");
}

namespace {
void loadFolder(Registry& registry, const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        return;
    std::vector<std::filesystem::path> files;
    for (auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        auto filename = entry.path().filename().string();
        if (filename.rfind("rfplugin_", 0) == 0 && entry.path().extension() == ".so")
            files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end()); // load order does not depend on the file system
    for (auto& f : files)
        loadPlugin(registry, f);
}
} // namespace

void loadDefaultPlugins(Registry& registry, const std::filesystem::path& exeDir) {
    loadFolder(registry, exeDir);
    if (const char* env = std::getenv("RASTERFLOW_PLUGIN_PATH")) {
        std::string paths = env;
        size_t start = 0;
        while (start <= paths.size()) {
            size_t end = paths.find(':', start);
            if (end == std::string::npos)
                end = paths.size();
            if (end > start) {
                std::filesystem::path p = paths.substr(start, end - start);
                if (p.extension() == ".so")
                    loadPlugin(registry, p);
                else
                    loadFolder(registry, p);
            }
            start = end + 1;
        }
    }
}

} // namespace rf
