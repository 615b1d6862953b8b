#include "core/engine/Topology.h"

#include <algorithm>
#include <functional>

namespace rf {

std::unordered_map<std::string, int> nodeIndexById(const Graph& graph) {
    std::unordered_map<std::string, int> index;
    index.reserve(graph.nodes.size());
    for (size_t i = 0; i < graph.nodes.size(); ++i)
        index.emplace(graph.nodes[i].id, int(i));
    return index;
}
int lookupNode(const std::unordered_map<std::string, int>& index, const std::string& id) {
    auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
}

LinkIndex indexLinks(const Graph& graph) {
    auto index = nodeIndexById(graph);
    LinkIndex links;
    links.incoming.resize(graph.nodes.size());
    links.outgoing.resize(graph.nodes.size());
    for (auto& link : graph.links) {
        int from = lookupNode(index, link.from.node), to = lookupNode(index, link.to.node);
        if (from < 0 || to < 0)
            continue;
        links.incoming[size_t(to)].push_back({&link, from, to});
        links.outgoing[size_t(from)].push_back({&link, from, to});
    }
    return links;
}

std::vector<int> topologicalOrder(const Graph& graph, std::string* cycle) {
    const size_t n = graph.nodes.size();
    std::vector<std::vector<int>> consumers(n);
    std::vector<int> indegree(n, 0);
    const auto index = nodeIndexById(graph);
    for (auto& link : graph.links) {
        int from = lookupNode(index, link.from.node), to = lookupNode(index, link.to.node);
        if (from < 0 || to < 0)
            continue;
        consumers[size_t(from)].push_back(to);
        ++indegree[size_t(to)];
    }
    // Kahn's algorithm, taking sources first (their values are then known to the planner's
    // rules before the stages that use them run), then the ready node first in the file.
    std::vector<int> hasInputs(n);
    for (size_t i = 0; i < n; ++i)
        hasInputs[i] = indegree[i] > 0;
    std::set<std::pair<int, int>> ready;
    for (size_t i = 0; i < n; ++i)
        if (indegree[i] == 0)
            ready.insert({hasInputs[i], int(i)});
    std::vector<int> order;
    while (!ready.empty()) {
        int i = ready.begin()->second;
        ready.erase(ready.begin());
        order.push_back(i);
        for (int c : consumers[size_t(i)])
            if (--indegree[size_t(c)] == 0)
                ready.insert({hasInputs[size_t(c)], c});
    }
    if (order.size() == n)
        return order;
    if (cycle) {
        // Walk back from a node left in the cycle until a node repeats.
        std::vector<std::vector<int>> producers(n);
        for (size_t i = 0; i < n; ++i)
            for (int c : consumers[i])
                if (indegree[size_t(c)] > 0 && indegree[i] > 0)
                    producers[size_t(c)].push_back(int(i));
        int start = -1;
        for (size_t i = 0; i < n && start < 0; ++i)
            if (indegree[i] > 0)
                start = int(i);
        std::vector<int> path;
        std::vector<int> seenAt(n, -1);
        int cur = start;
        while (seenAt[size_t(cur)] < 0) {
            seenAt[size_t(cur)] = int(path.size());
            path.push_back(cur);
            cur = producers[size_t(cur)].front();
        }
        std::vector<int> loop(path.begin() + seenAt[size_t(cur)], path.end());
        std::reverse(loop.begin(), loop.end());
        // Start the description at the node that comes first in the file.
        std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
        std::string text;
        for (int i : loop)
            text += graph.nodes[size_t(i)].id + " -> ";
        *cycle = text + graph.nodes[size_t(loop.front())].id;
    }
    return {};
}

} // namespace rf
