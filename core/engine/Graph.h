// A graph as written in a JSON file (format rasterflow/1), with the location of everything
// in it, plus the command-line overrides (--set, --swap) and the validator.
#pragma once

#include "core/engine/Json.h"
#include "core/engine/Registry.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rf {

inline constexpr const char* kGraphFormat = "rasterflow/1";

struct GraphNode {
    std::string id;
    std::string type;
    Json params = Json::object();          ///< as written (defaults not filled in)
    SourceLoc loc;                         ///< the node's key
    SourceLoc typeLoc;
    std::map<std::string, SourceLoc> paramLocs;
    std::vector<std::string> swapNotes;    ///< params dropped by --swap
};

struct Endpoint {
    std::string node;
    std::string port;
    std::string str() const { return node + "." + port; }
};

struct GraphLink {
    Endpoint from;
    Endpoint to;
    SourceLoc loc;
};

struct Graph {
    std::string file;                      ///< as given on the command line
    std::filesystem::path dir;             ///< relative paths resolve against this
    std::string name;                      ///< file stem: default output folder name
    std::vector<GraphNode> nodes;
    std::vector<GraphLink> links;

    int findNode(const std::string& id) const;
    /// The graph in canonical form (every param written, defaults filled in).
    Json canonical(const Registry& registry) const;
    /// The graph as Graphviz DOT.
    std::string dot() const;
};

/// A link with the indices of the nodes at its ends.
struct IndexedLink {
    const GraphLink* link;
    int from;
    int to;
};

/// The links by node index (each list in file order), built once for passes that would
/// otherwise scan every link for every node. Links naming unknown nodes are left out.
struct LinkIndex {
    std::vector<std::vector<IndexedLink>> incoming;
    std::vector<std::vector<IndexedLink>> outgoing;
};
LinkIndex indexLinks(const Graph& graph);

/// Parses a graph file. Syntax errors throw InputError; structural problems (unknown keys,
/// wrong shapes) are appended to `diagnostics` so they are reported with the validator's.
Graph loadGraph(const std::string& path, std::vector<Diagnostic>& diagnostics);
Graph parseGraph(const LocatedJson& doc, std::vector<Diagnostic>& diagnostics);

/// `--set NODE.PARAM=JSON`: replaces or adds a param. Problems go to diagnostics.
void applySet(Graph& graph, const std::string& assignment, std::vector<Diagnostic>& diagnostics);
/// `--swap NODE=TYPE`: changes a node's type; params the new type does not declare are dropped
/// and listed in the node's swapNotes.
void applySwap(Graph& graph, const Registry& registry, const std::string& assignment,
               std::vector<Diagnostic>& diagnostics);

/// Checks types, params, links, spaces, required inputs and cycles; appends every problem.
void validateGraph(const Graph& graph, const Registry& registry,
                   std::vector<Diagnostic>& diagnostics);

/// The params of a node with every default filled in (assumes the graph validated).
Json effectiveParams(const GraphNode& node, const NodeDecl& decl);

/// Resolved type of every output port, by "node.port" (spaces of `@any` outputs resolved).
std::map<std::string, PortType> resolveOutputTypes(const Graph& graph, const Registry& registry);

/// Node indices in dependency order: sources first, then file order among ready nodes. Empty
/// when there is a cycle, which `cycle` then describes.
std::vector<int> topologicalOrder(const Graph& graph, std::string* cycle = nullptr);

/// Throws InputError when `diagnostics` is not empty.
void throwIfAny(std::vector<Diagnostic>& diagnostics);

} // namespace rf
