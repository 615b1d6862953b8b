#include "core/engine/Overrides.h"

#include "core/engine/Suggest.h"

namespace rf {

void applySet(Graph& graph, const std::string& assignment, std::vector<Diagnostic>& diagnostics) {
    SourceLoc loc{"--set " + assignment, 0, 0};
    auto eq = assignment.find('=');
    auto target = parseEndpoint(assignment.substr(0, eq));
    if (eq == std::string::npos || !target) {
        diagnostics.push_back({loc, "expected NODE.PARAM=JSON"});
        return;
    }
    int index = graph.findNode(target->node);
    if (index < 0) {
        std::vector<std::string> ids;
        for (auto& n : graph.nodes)
            ids.push_back(n.id);
        diagnostics.push_back(
            {loc, "no node \"" + target->node + "\" in the graph" + didYouMean(target->node, ids)});
        return;
    }
    std::string text = assignment.substr(eq + 1);
    Json value;
    try {
        value = parseLocatedJson(text, loc.file).value;
    } catch (const InputError&) {
        // A bare word is taken as a string: --set vis.depth_format=unorm16.
        bool looksStructured =
            !text.empty() && std::string("[{\"-0123456789").find(text[0]) != std::string::npos;
        if (looksStructured || text.empty()) {
            diagnostics.push_back({loc, "value " + (text.empty() ? std::string("(empty)") : text) +
                                            " is not valid JSON"});
            return;
        }
        value = text;
    }
    GraphNode& node = graph.nodes[size_t(index)];
    node.params[target->port] = value;
    node.paramLocs[target->port] = loc;
    node.paramLocs[target->port + "#key"] = loc;
}

void applySwap(Graph& graph, const Registry& registry, const std::string& assignment,
               std::vector<Diagnostic>& diagnostics) {
    SourceLoc loc{"--swap " + assignment, 0, 0};
    auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 >= assignment.size()) {
        diagnostics.push_back({loc, "expected NODE=TYPE"});
        return;
    }
    std::string id = assignment.substr(0, eq), type = assignment.substr(eq + 1);
    int index = graph.findNode(id);
    if (index < 0) {
        diagnostics.push_back({loc, "no node \"" + id + "\" in the graph"});
        return;
    }
    const NodeDecl* decl = registry.find(type);
    if (!decl) {
        std::string hint = registry.closest(type);
        diagnostics.push_back({loc, "unknown node type \"" + type + "\"" +
                                        (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)")});
        return;
    }
    GraphNode& node = graph.nodes[size_t(index)];
    node.type = type;
    node.typeLoc = loc;
    Json kept = Json::object();
    for (auto& [name, value] : node.params.items()) {
        if (decl->findParam(name))
            kept[name] = value;
        else
            node.swapNotes.push_back("param \"" + name + "\" dropped: " + type +
                                     " does not declare it");
    }
    node.params = kept;
}

} // namespace rf
