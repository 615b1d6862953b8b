// The registry of node types, filled by plugins, and the plugin loader.
#pragma once

#include "core/engine/Node.h"
#include "core/engine/Suggest.h"

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace rf {

/// Bumped whenever NodeDecl, NodeContext or the value types change layout.
constexpr int kPluginAbiVersion = 8;

class Registry {
public:
    /// Adds a node type; a type registered twice is an InputError naming both origins.
    void add(NodeDecl decl);
    const NodeDecl* find(const std::string& type) const;
    /// Every node type, sorted by name.
    std::vector<const NodeDecl*> all() const;
    /// The closest registered type name, for "did you mean" hints ("" when none is close).
    std::string closest(const std::string& type) const;
    /// Which plugin file registered a type.
    std::string originOf(const std::string& type) const;

    /// The plugin currently registering and its file's full path (set by the loader).
    void setOrigin(std::string origin, std::filesystem::path file = {}) {
        origin_ = std::move(origin);
        originFile_ = std::move(file);
    }

    /// Whether a plugin file (by canonical path) is loaded; the loader records each it loads.
    bool isLoaded(const std::filesystem::path& canonicalFile) const {
        return loaded_.count(canonicalFile.string()) > 0;
    }
    void markLoaded(const std::filesystem::path& canonicalFile) {
        loaded_.insert(canonicalFile.string());
    }

    /// Plugins found on the plugin path that are not loaded, by name (rfplugin_NAME.so), for
    /// the hint on an unknown node type.
    void setAvailablePlugins(std::map<std::string, std::filesystem::path> plugins) {
        available_ = std::move(plugins);
    }
    /// For a type no loaded plugin registers: which plugin on the plugin path may provide it
    /// (the one whose name is the type's prefix, "example" for "example.tint"), as a hint
    /// naming its file and how to load it; "" when none. Plugins are matched by file name and
    /// never loaded for the hint: loading a library runs its code.
    std::string pluginHint(const std::string& type) const;

    /// A plugin a graph names that could not be loaded (already reported at its name): the
    /// graph's types with its name as prefix are then not reported as unknown a second time.
    void markNotLoaded(const std::string& name) { notLoaded_.insert(name); }
    bool notLoaded(const std::string& name) const { return notLoaded_.count(name) > 0; }

private:
    std::map<std::string, NodeDecl> decls_;
    std::map<std::string, std::string> origins_;
    std::map<std::string, std::filesystem::path> originFiles_;
    std::string origin_ = "built in";
    std::filesystem::path originFile_;
    std::set<std::string> loaded_;
    std::map<std::string, std::filesystem::path> available_;
    std::set<std::string> notLoaded_;
};

/// What a plugin's one exported function, `rasterflow_plugin`, returns.
struct PluginInfo {
    int abiVersion;
    const char* name;
    void (*registerNodes)(Registry&);
};

/// Loads one plugin file, once: a file already loaded into `registry` (the same canonical
/// path) is skipped. Missing, unreadable, not a plugin, or built for another ABI: InputError
/// with one diagnostic, located at the file's full path, giving the reason.
void loadPlugin(Registry& registry, const std::filesystem::path& file);

/// Loads every `rfplugin_*.so` in `dir`, in name order (nothing when it is not a folder).
void loadPluginFolder(Registry& registry, const std::filesystem::path& dir);

/// Loads every `rfplugin_*.so` of the default plugin folders of `exeDir` (PluginPath.h).
void loadDefaultPlugins(Registry& registry, const std::filesystem::path& exeDir);

} // namespace rf

/// Defines the exported registration function of a plugin.
#define RASTERFLOW_PLUGIN(NAME, REGISTER_FN)                                                       \
    extern "C" __attribute__((visibility("default"))) const rf::PluginInfo* rasterflow_plugin() {  \
        static const rf::PluginInfo info{rf::kPluginAbiVersion, NAME, REGISTER_FN};                \
        return &info;                                                                              \
    }
