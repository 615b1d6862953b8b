// A graph as written in a JSON file (format rasterflow/1), with the location of everything in
// it; its canonical form and DOT. Reading the file: GraphFile.h; --set/--swap: Overrides.h;
// checking it: Validate.h; links by node and execution order: Topology.h.
#pragma once

#include "core/engine/Json.h"
#include "core/engine/Registry.h"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rf {

inline constexpr const char* kGraphFormat = "rasterflow/1";

struct GraphNode {
    std::string id;
    std::string type;
    Json params = Json::object(); ///< as written (defaults not filled in)
    SourceLoc loc;                ///< the node's key
    SourceLoc typeLoc;
    std::map<std::string, SourceLoc> paramLocs;
    std::vector<std::string> swapNotes; ///< params dropped by --swap
};

struct Endpoint {
    std::string node;
    std::string port;
    std::string str() const { return node + "." + port; }
};

/// "node.port" as an Endpoint; nullopt unless there is exactly one dot with text on each side.
std::optional<Endpoint> parseEndpoint(const std::string& text);

struct GraphLink {
    Endpoint from;
    Endpoint to;
    SourceLoc loc;
};

/// A plugin a graph names ("plugins": ["example"]): loaded from the plugin path by name.
struct GraphPlugin {
    std::string name;
    SourceLoc loc;
};

struct Graph {
    std::string file;          ///< as given on the command line
    std::filesystem::path dir; ///< relative paths resolve against this
    std::string name;          ///< file stem: default output folder name
    std::vector<GraphNode> nodes;
    std::vector<GraphLink> links;
    std::vector<GraphPlugin> plugins; ///< names only, checked by the loader

    int findNode(const std::string& id) const;
    /// The graph in canonical form (every param written, defaults filled in).
    Json canonical(const Registry& registry) const;
    /// The graph as Graphviz DOT.
    std::string dot() const;
};

} // namespace rf
