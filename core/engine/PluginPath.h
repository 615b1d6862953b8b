// Where plugins are found by name: the file rfplugin_NAME.so in the plugin folders (--plugin-path,
// RASTERFLOW_PLUGIN_PATH, next to the executable, the installed plugin folder), and loading
// the plugins a graph or the command line names.
#pragma once

#include "core/engine/Graph.h"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rf {

/// The file a plugin named NAME is: "rfplugin_NAME.so".
std::string pluginFileName(const std::string& name);
/// Whether a file name is a plugin's: rfplugin_NAME.so with a valid NAME.
bool isPluginFileName(const std::string& fileName);
/// "" when `name` can name a plugin (non-empty; letters, digits, _ and -), else why not.
std::string pluginNameProblem(const std::string& name);

/// The folders whose every plugin loads without being named: the executable's own folder and
/// the installed plugin folder relative to it (RASTERFLOW_PLUGIN_DIR_FROM_BIN, set by the build;
/// bin/../lib/rasterflow/plugins in an installed tree). Absolute, normalized, without repeats.
std::vector<std::filesystem::path> defaultPluginFolders(const std::filesystem::path& exeDir);

/// A folder plugins are looked up in by name, and what put it on the path.
struct PluginFolder {
    std::filesystem::path dir; ///< absolute, normalized
    std::string origin;        ///< "--plugin-path", "RASTERFLOW_PLUGIN_PATH", ...
};

/// The plugin search path: folders in the order names are looked up.
class PluginPath {
public:
    /// Appends a folder (made absolute); a folder already on the path is not added again.
    void add(const std::filesystem::path& dir, std::string origin);
    const std::vector<PluginFolder>& folders() const { return folders_; }
    /// rfplugin_NAME.so in the first folder that has it (absolute), or nullopt.
    std::optional<std::filesystem::path> find(const std::string& name) const;
    /// Every plugin file in the folders, by name; a name in several folders: the first.
    std::map<std::string, std::filesystem::path> available() const;
    /// Why `name` was not found: the file looked for, each folder searched with its origin,
    /// and a "did you mean" among the plugins that are there.
    std::string notFound(const std::string& name) const;

private:
    std::vector<PluginFolder> folders_;
};

/// The search path of a front end: each `--plugin-path` folder (each must be a folder), then
/// each folder of RASTERFLOW_PLUGIN_PATH (colon-separated; a file there is refused: the
/// variable lists folders), then the default folders of `exeDir`. Problems: InputError.
PluginPath pluginSearchPath(const std::filesystem::path& exeDir,
                            const std::vector<std::string>& pluginPathOptions);

/// Loads what `--plugin ARG` names: a file when ARG has a '/' or ends in ".so" (relative to the
/// working folder), else a plugin name looked up on `path`. Problems: InputError naming ARG and
/// full paths.
void loadPluginArgument(Registry& registry, const PluginPath& path, const std::string& arg);

/// Loads the plugins a graph names ("plugins": ["example", ...]) from `path`. A name not
/// found or a file that fails to load is a diagnostic at the name's location, with full paths.
/// Never loads from a path written in the graph (the loader refuses paths, GraphFile.cpp).
void loadGraphPlugins(Registry& registry, const Graph& graph, const PluginPath& path,
                      std::vector<Diagnostic>& diagnostics);

} // namespace rf
