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
    if (!plugins.empty()) {
        Json names = Json::array();
        for (auto& p : plugins)
            names.push_back(p.name);
        out["plugins"] = names;
    }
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

namespace {
/// Text inside a DOT string: quotes and backslashes escaped (a file name may hold either).
std::string dotEscaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '"' || c == '\\')
            out += '\\';
        out += c;
    }
    return out;
}
} // namespace

std::string Graph::dot() const {
    std::ostringstream s;
    s << "digraph \"" << dotEscaped(name) << "\" {\n  rankdir=LR;\n  node [shape=box];\n";
    for (auto& node : nodes)
        s << "  \"" << dotEscaped(node.id) << "\" [label=\"" << dotEscaped(node.id) << "\\n"
          << dotEscaped(node.type) << "\"];\n";
    for (auto& link : links)
        s << "  \"" << dotEscaped(link.from.node) << "\" -> \"" << dotEscaped(link.to.node)
          << "\" [label=\"" << dotEscaped(link.from.port) << " -> " << dotEscaped(link.to.port)
          << "\"];\n";
    s << "}\n";
    return s.str();
}

} // namespace rf
