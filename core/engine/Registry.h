// The registry of node types, filled by plugins, and the plugin loader.
#pragma once

#include "core/engine/Node.h"
#include "core/engine/Suggest.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rf {

/// Bumped whenever NodeDecl, NodeContext or the value types change layout.
constexpr int kPluginAbiVersion = 1;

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

    /// The plugin currently registering (set by the loader).
    void setOrigin(std::string origin) { origin_ = std::move(origin); }

private:
    std::map<std::string, NodeDecl> decls_;
    std::map<std::string, std::string> origins_;
    std::string origin_ = "built in";
};

/// What a plugin's one exported function, `rasterflow_plugin`, returns.
struct PluginInfo {
    int abiVersion;
    const char* name;
    void (*registerNodes)(Registry&);
};

/// Loads one plugin file. Missing, unreadable, not a plugin, or built for another ABI:
/// InputError naming the file and the reason.
void loadPlugin(Registry& registry, const std::filesystem::path& file);

/// Loads every `rfplugin_*.so` in `exeDir`, then in each folder of RASTERFLOW_PLUGIN_PATH.
void loadDefaultPlugins(Registry& registry, const std::filesystem::path& exeDir);

} // namespace rf

/// Defines the exported registration function of a plugin.
#define RASTERFLOW_PLUGIN(NAME, REGISTER_FN)                                                       \
    extern "C" __attribute__((visibility("default"))) const rf::PluginInfo* rasterflow_plugin() {  \
        static const rf::PluginInfo info{rf::kPluginAbiVersion, NAME, REGISTER_FN};                \
        return &info;                                                                              \
    }
