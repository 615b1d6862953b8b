// Links by node and the order nodes run in.
#pragma once

#include "core/engine/Graph.h"

#include <string>
#include <unordered_map>
#include <vector>

namespace rf {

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

/// Node index by id (Graph::findNode is linear: a graph of 10,000 nodes made the passes over
/// every link quadratic), and a lookup in it that gives −1 for an unknown id.
std::unordered_map<std::string, int> nodeIndexById(const Graph& graph);
int lookupNode(const std::unordered_map<std::string, int>& index, const std::string& id);

/// Node indices in dependency order: sources first, then file order among ready nodes. Empty
/// when there is a cycle, which `cycle` then describes.
std::vector<int> topologicalOrder(const Graph& graph, std::string* cycle = nullptr);

} // namespace rf
