#include "core/engine/Graph.h"

#include "core/engine/Validate.h"

namespace rf {

std::optional<Endpoint> parseEndpoint(const std::string& text) {
    auto dot = text.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 >= text.size() ||
        text.find('.', dot + 1) != std::string::npos)
        return std::nullopt;
    return Endpoint{text.substr(0, dot), text.substr(dot + 1)};
}

int Graph::findNode(const std::string& id) const {
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].id == id)
            return int(i);
    return -1;
}

Json Graph::canonical(const Registry& registry) const {
    Json out = Json::object();
    out["format"] = kGraphFormat;
    Json jsonNodes = Json::object();
    for (auto& node : nodes) {
        const NodeDecl* decl = registry.find(node.type);
        jsonNodes[node.id] = {{"type", node.type},
                              {"params", decl ? effectiveParams(node, *decl) : node.params}};
    }
    out["nodes"] = jsonNodes;
    Json jsonLinks = Json::array();
    for (auto& link : links)
        jsonLinks.push_back({link.from.str(), link.to.str()});
    out["links"] = jsonLinks;
    return out;
}

std::string Graph::dot() const {
    std::ostringstream s;
    s << "digraph \"" << name << "\" {\n  rankdir=LR;\n  node [shape=box];\n";
    for (auto& node : nodes)
        s << "  \"" << node.id << "\" [label=\"" << node.id << "\\n" << node.type << "\"];\n";
    for (auto& link : links)
        s << "  \"" << link.from.node << "\" -> \"" << link.to.node << "\" [label=\""
          << link.from.port << " -> " << link.to.port << "\"];\n";
    s << "}\n";
    return s.str();
}

} // namespace rf
