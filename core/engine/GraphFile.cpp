#include "core/engine/GraphFile.h"

#include "core/engine/PluginPath.h"

#include <optional>

namespace rf {

namespace {

std::string kindOf(const Json& v) {
    if (v.is_object())
        return "an object";
    if (v.is_array())
        return "an array";
    if (v.is_string())
        return "a string";
    if (v.is_boolean())
        return "a boolean";
    if (v.is_null())
        return "null";
    return "a number";
}

bool validNodeId(const std::string& id) {
    if (id.empty())
        return false;
    for (char c : id)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
            return false;
    return true;
}

/// Why a graph's "plugins" entry is refused ("" when it is a valid name). A graph names its
/// plugins; a path in it (absolute, with '/' or '..') or a file name is never loaded.
std::string pluginEntryProblem(const std::string& entry, const std::filesystem::path& graphDir) {
    namespace fs = std::filesystem;
    const bool path = fs::path(entry).is_absolute() ||
                      entry.find_first_of("/\\") != std::string::npos ||
                      entry.find("..") != std::string::npos;
    const bool file = entry.size() > 3 && entry.compare(entry.size() - 3, 3, ".so") == 0;
    if (!path && !file)
        return pluginNameProblem(entry);
    std::string message = "plugin \"" + entry + "\": a graph names its plugins and never gives ";
    if (path) {
        std::error_code ec;
        fs::path full =
            fs::path(entry).is_absolute() ? fs::path(entry) : fs::absolute(graphDir / entry, ec);
        full = full.lexically_normal();
        if (!full.has_filename() && full != full.root_path()) // "a/.." normalizes to "a/"
            full = full.parent_path();
        message += "a path (this one is " + full.string() + ")";
    } else {
        message += "a file name";
    }
    // The name of a file rfplugin_NAME.so, when there is one, is what to write instead.
    std::string stem = fs::path(entry).stem().string();
    if (stem.rfind("rfplugin_", 0) == 0)
        stem = stem.substr(9);
    message += "; write its name";
    if (pluginNameProblem(stem).empty())
        message += " (\"" + stem + "\" for " + pluginFileName(stem) + ")";
    return message + " and put its folder on the plugin path (--plugin-path DIR or "
                     "RASTERFLOW_PLUGIN_PATH)";
}

} // namespace

Graph parseGraph(const LocatedJson& doc, std::vector<Diagnostic>& diagnostics) {
    Graph graph;
    graph.file = doc.file;
    std::filesystem::path path(doc.file);
    graph.dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    graph.name = path.stem().string();
    auto error = [&](SourceLoc loc, std::string message) {
        diagnostics.push_back({std::move(loc), std::move(message)});
    };

    const Json& root = doc.value;
    if (!root.is_object()) {
        error(doc.locOf(""), "a graph must be a JSON object, got " + kindOf(root));
        return graph;
    }
    for (auto& [key, value] : root.items()) {
        if (key != "format" && key != "nodes" && key != "links" && key != "description" &&
            key != "plugins")
            error(doc.keyLocOf("/" + jsonPointerEscape(key)),
                  "unknown key \"" + key +
                      "\" at the top level (expected format, description, "
                      "plugins, nodes, links)");
    }
    if (!root.contains("format")) {
        error(doc.locOf(""), std::string("missing \"format\": expected \"") + kGraphFormat + "\"");
    } else if (!root["format"].is_string() || root["format"] != kGraphFormat) {
        error(doc.locOf("/format"), std::string("unknown format ") + jsonBrief(root["format"]) +
                                        ": expected \"" + kGraphFormat + "\"");
    }
    if (root.contains("description") && !root["description"].is_string())
        error(doc.locOf("/description"), "\"description\" must be a string");

    if (root.contains("plugins")) {
        const Json& plugins = root["plugins"];
        if (!plugins.is_array()) {
            error(doc.locOf("/plugins"),
                  "\"plugins\" must be an array of plugin names, got " + kindOf(plugins));
        } else {
            for (size_t i = 0; i < plugins.size(); ++i) {
                SourceLoc loc = doc.locOf("/plugins/" + std::to_string(i));
                if (!plugins[i].is_string()) {
                    error(loc, "plugin " + std::to_string(i + 1) +
                                   ": expected a plugin name (a string), got " +
                                   kindOf(plugins[i]));
                    continue;
                }
                std::string name = plugins[i].get<std::string>();
                if (std::string problem = pluginEntryProblem(name, graph.dir); !problem.empty())
                    error(loc, problem.rfind("plugin \"", 0) == 0
                                   ? problem
                                   : "plugin \"" + name + "\": " + problem);
                else
                    graph.plugins.push_back({name, loc});
            }
        }
    }

    if (!root.contains("nodes")) {
        error(doc.locOf(""), "missing \"nodes\": expected an object of node id -> node");
    } else if (!root["nodes"].is_object()) {
        error(doc.locOf("/nodes"),
              "\"nodes\" must be an object of node id -> node, got " + kindOf(root["nodes"]));
    } else {
        for (auto& [id, value] : root["nodes"].items()) {
            std::string pointer = "/nodes/" + jsonPointerEscape(id);
            GraphNode node;
            node.id = id;
            node.loc = doc.keyLocOf(pointer);
            if (!validNodeId(id)) {
                error(node.loc, "node id \"" + id +
                                    "\" must be non-empty and use only letters, digits, _ and -");
            }
            if (!value.is_object()) {
                error(doc.locOf(pointer), "node \"" + id +
                                              "\": expected an object with \"type\""
                                              " and \"params\", got " +
                                              kindOf(value));
                continue;
            }
            for (auto& [key, member] : value.items()) {
                if (key != "type" && key != "params" && key != "doc")
                    error(doc.keyLocOf(pointer + "/" + jsonPointerEscape(key)),
                          "node \"" + id + "\": unknown key \"" + key +
                              "\" (expected type, params, doc)");
            }
            if (!value.contains("type")) {
                error(node.loc, "node \"" + id + "\": missing \"type\"");
            } else if (!value["type"].is_string()) {
                error(doc.locOf(pointer + "/type"),
                      "node \"" + id + "\": \"type\" must be a string");
            } else {
                node.type = value["type"].get<std::string>();
                node.typeLoc = doc.locOf(pointer + "/type");
            }
            if (value.contains("params")) {
                if (!value["params"].is_object()) {
                    error(doc.locOf(pointer + "/params"),
                          "node \"" + id + "\": \"params\" must be an object, got " +
                              kindOf(value["params"]));
                } else {
                    node.params = value["params"];
                    for (auto& [name, param] : value["params"].items()) {
                        std::string pp = pointer + "/params/" + jsonPointerEscape(name);
                        node.paramLocs[name] = doc.locOf(pp);
                        node.paramLocs[name + "#key"] = doc.keyLocOf(pp);
                    }
                }
            }
            graph.nodes.push_back(std::move(node));
        }
    }

    if (root.contains("links")) {
        if (!root["links"].is_array()) {
            error(doc.locOf("/links"), "\"links\" must be an array of [\"node.port\", "
                                       "\"node.port\"] pairs, got " +
                                           kindOf(root["links"]));
        } else {
            for (size_t i = 0; i < root["links"].size(); ++i) {
                const Json& link = root["links"][i];
                std::string pointer = "/links/" + std::to_string(i);
                SourceLoc loc = doc.locOf(pointer);
                if (!link.is_array() || link.size() != 2 || !link[0].is_string() ||
                    !link[1].is_string()) {
                    error(loc, "link " + std::to_string(i + 1) +
                                   ": expected [\"node.port\", \"node.port\"], got " +
                                   jsonBrief(link));
                    continue;
                }
                auto from = parseEndpoint(link[0].get<std::string>());
                auto to = parseEndpoint(link[1].get<std::string>());
                if (!from)
                    error(doc.locOf(pointer + "/0"),
                          "link source " + link[0].dump() + ": expected \"node.port\"");
                if (!to)
                    error(doc.locOf(pointer + "/1"),
                          "link target " + link[1].dump() + ": expected \"node.port\"");
                if (from && to)
                    graph.links.push_back({*from, *to, loc});
            }
        }
    }
    return graph;
}

Graph loadGraph(const std::string& path, std::vector<Diagnostic>& diagnostics) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw InputError(std::vector<Diagnostic>{{{path, 0, 0}, "is a folder, not a graph file"}});
    return parseGraph(readLocatedJson(path), diagnostics);
}

} // namespace rf
