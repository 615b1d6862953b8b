#include "core/engine/Graph.h"

#include <algorithm>
#include <functional>
#include <set>
#include <sstream>
#include <unordered_map>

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

std::string quoteList(const std::vector<std::string>& names) {
    std::string s;
    for (auto& n : names)
        s += (s.empty() ? "" : ", ") + n;
    return s.empty() ? "none" : s;
}

bool validNodeId(const std::string& id) {
    if (id.empty())
        return false;
    for (char c : id)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
            return false;
    return true;
}

std::optional<Endpoint> parseEndpoint(const std::string& text) {
    auto dot = text.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 >= text.size() ||
        text.find('.', dot + 1) != std::string::npos)
        return std::nullopt;
    return Endpoint{text.substr(0, dot), text.substr(dot + 1)};
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    size_t bestDistance = std::max<size_t>(2, word.size() / 3) + 1;
    for (auto& c : candidates) {
        size_t d = editDistance(word, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    return best.empty() ? "" : " (did you mean \"" + best + "\"?)";
}

template <class Ports> std::vector<std::string> portNames(const Ports& ports) {
    std::vector<std::string> names;
    for (auto& p : ports)
        names.push_back(p.name);
    return names;
}

} // namespace

int Graph::findNode(const std::string& id) const {
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].id == id)
            return int(i);
    return -1;
}

namespace {
/// Node index by id, for the passes over every link (findNode is linear: a graph of 10,000
/// nodes made those passes quadratic).
std::unordered_map<std::string, int> nodeIndex(const Graph& graph) {
    std::unordered_map<std::string, int> index;
    index.reserve(graph.nodes.size());
    for (size_t i = 0; i < graph.nodes.size(); ++i)
        index.emplace(graph.nodes[i].id, int(i));
    return index;
}
int lookup(const std::unordered_map<std::string, int>& index, const std::string& id) {
    auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
}
} // namespace

LinkIndex indexLinks(const Graph& graph) {
    auto index = nodeIndex(graph);
    LinkIndex links;
    links.incoming.resize(graph.nodes.size());
    links.outgoing.resize(graph.nodes.size());
    for (auto& link : graph.links) {
        int from = lookup(index, link.from.node), to = lookup(index, link.to.node);
        if (from < 0 || to < 0)
            continue;
        links.incoming[size_t(to)].push_back({&link, from, to});
        links.outgoing[size_t(from)].push_back({&link, from, to});
    }
    return links;
}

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
        if (key != "format" && key != "nodes" && key != "links" && key != "description")
            error(doc.keyLocOf("/" + jsonPointerEscape(key)),
                  "unknown key \"" + key + "\" at the top level (expected format, description, "
                  "nodes, links)");
    }
    if (!root.contains("format")) {
        error(doc.locOf(""), std::string("missing \"format\": expected \"") + kGraphFormat + "\"");
    } else if (!root["format"].is_string() || root["format"] != kGraphFormat) {
        error(doc.locOf("/format"), std::string("unknown format ") + jsonBrief(root["format"]) +
                                        ": expected \"" + kGraphFormat + "\"");
    }
    if (root.contains("description") && !root["description"].is_string())
        error(doc.locOf("/description"), "\"description\" must be a string");

    if (!root.contains("nodes")) {
        error(doc.locOf(""), "missing \"nodes\": expected an object of node id -> node");
    } else if (!root["nodes"].is_object()) {
        error(doc.locOf("/nodes"), "\"nodes\" must be an object of node id -> node, got " +
                                       kindOf(root["nodes"]));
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
                error(doc.locOf(pointer), "node \"" + id + "\": expected an object with \"type\""
                                          " and \"params\", got " + kindOf(value));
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
                error(doc.locOf(pointer + "/type"), "node \"" + id + "\": \"type\" must be a string");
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
                                       "\"node.port\"] pairs, got " + kindOf(root["links"]));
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
                    error(doc.locOf(pointer + "/0"), "link source " + link[0].dump() +
                                                         ": expected \"node.port\"");
                if (!to)
                    error(doc.locOf(pointer + "/1"), "link target " + link[1].dump() +
                                                         ": expected \"node.port\"");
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
            {loc, "no node \"" + target->node + "\" in the graph" + suggestion(target->node, ids)});
        return;
    }
    std::string text = assignment.substr(eq + 1);
    Json value;
    try {
        value = parseLocatedJson(text, loc.file).value;
    } catch (const InputError&) {
        // A bare word is taken as a string: --set vis.depth_format=unorm16.
        bool looksStructured = !text.empty() && std::string("[{\"-0123456789").find(text[0]) !=
                                                    std::string::npos;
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

Json effectiveParams(const GraphNode& node, const NodeDecl& decl) {
    Json params = Json::object();
    for (auto& p : decl.params)
        params[p.name] = node.params.contains(p.name) ? node.params[p.name] : p.defaultValue;
    return params;
}

std::vector<int> topologicalOrder(const Graph& graph, std::string* cycle) {
    const size_t n = graph.nodes.size();
    std::vector<std::vector<int>> consumers(n);
    std::vector<int> indegree(n, 0);
    const auto index = nodeIndex(graph);
    for (auto& link : graph.links) {
        int from = lookup(index, link.from.node), to = lookup(index, link.to.node);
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

std::map<std::string, PortType> resolveOutputTypes(const Graph& graph, const Registry& registry) {
    std::map<std::string, PortType> types;
    // The first link (in file order) into each input "node.port".
    std::unordered_map<std::string, const GraphLink*> firstLinkTo;
    for (auto& link : graph.links)
        firstLinkTo.emplace(link.to.str(), &link);
    std::vector<int> order = topologicalOrder(graph);
    if (order.empty())
        for (size_t i = 0; i < graph.nodes.size(); ++i)
            order.push_back(int(i));
    for (int i : order) {
        const GraphNode& node = graph.nodes[size_t(i)];
        const NodeDecl* decl = registry.find(node.type);
        if (!decl)
            continue;
        for (auto& out : decl->outputs) {
            PortType t = out.type;
            if (!out.spaceFrom.empty()) {
                auto link = firstLinkTo.find(node.id + "." + out.spaceFrom);
                if (link != firstLinkTo.end()) {
                    auto it = types.find(link->second->from.str());
                    if (it != types.end() && it->second.isGeometry())
                        t.space = it->second.space;
                }
            }
            if (!out.spaceParam.empty()) {
                const ParamDecl* param = decl->findParam(out.spaceParam);
                const Json& value = node.params.contains(out.spaceParam)
                                        ? node.params[out.spaceParam]
                                        : param->defaultValue;
                if (auto space = value.is_string() ? parseSpace(value.get<std::string>())
                                                   : std::nullopt)
                    t.space = *space;
            }
            types[node.id + "." + out.name] = t;
        }
    }
    return types;
}

void validateGraph(const Graph& graph, const Registry& registry,
                   std::vector<Diagnostic>& diagnostics) {
    auto error = [&](SourceLoc loc, std::string message) {
        diagnostics.push_back({std::move(loc), std::move(message)});
    };
    std::vector<std::string> ids;
    for (auto& n : graph.nodes)
        ids.push_back(n.id);

    for (auto& node : graph.nodes) {
        if (node.type.empty())
            continue; // already reported by the loader
        const NodeDecl* decl = registry.find(node.type);
        if (!decl) {
            std::string hint = registry.closest(node.type);
            error(node.typeLoc, "node \"" + node.id + "\": unknown node type \"" + node.type +
                                    "\"" +
                                    (hint.empty() ? " (rasterflow nodes lists them)"
                                                  : " (did you mean \"" + hint + "\"?)"));
            continue;
        }
        bool paramsOk = true;
        for (auto& [name, value] : node.params.items()) {
            auto keyLoc = node.paramLocs.count(name + "#key") ? node.paramLocs.at(name + "#key")
                                                              : node.loc;
            const ParamDecl* p = decl->findParam(name);
            if (!p) {
                paramsOk = false;
                std::vector<std::string> names;
                for (auto& d : decl->params)
                    names.push_back(d.name);
                std::string hint = suggestion(name, names);
                error(keyLoc, "node \"" + node.id + "\": unknown param \"" + name + "\" for " +
                                  node.type +
                                  (hint.empty() ? " (params: " + quoteList(names) + ")" : hint));
                continue;
            }
            std::string problem = p->validate(value);
            if (!problem.empty()) {
                paramsOk = false;
                auto valueLoc = node.paramLocs.count(name) ? node.paramLocs.at(name) : node.loc;
                error(valueLoc, "node \"" + node.id + "\": param \"" + name + "\": " + problem +
                                    ", got " + jsonBrief(value));
            }
        }
        if (paramsOk && decl->checkParams)
            for (auto& message : decl->checkParams(effectiveParams(node, *decl))) {
                // A message that starts with `param "NAME": ` points at that param if written.
                SourceLoc loc = node.loc;
                if (message.rfind("param \"", 0) == 0) {
                    std::string name = message.substr(7, message.find('"', 7) - 7);
                    if (node.paramLocs.count(name))
                        loc = node.paramLocs.at(name);
                }
                error(loc, "node \"" + node.id + "\": " + message);
            }
    }

    auto types = resolveOutputTypes(graph, registry);
    std::map<std::string, const GraphLink*> inputLinks;
    std::set<std::string> connected; // inputs with a link, even a broken one
    Graph validLinks = graph;        // the cycle check ignores links already reported
    validLinks.links.clear();
    const auto index = nodeIndex(graph);
    for (auto& link : graph.links) {
        std::string where = "link \"" + link.from.str() + "\" -> \"" + link.to.str() + "\": ";
        int from = lookup(index, link.from.node), to = lookup(index, link.to.node);
        if (from < 0)
            error(link.loc, where + "no node \"" + link.from.node + "\"" +
                                suggestion(link.from.node, ids));
        if (to < 0)
            error(link.loc, where + "no node \"" + link.to.node + "\"" +
                                suggestion(link.to.node, ids));
        if (from < 0 || to < 0)
            continue;
        const NodeDecl* fromDecl = registry.find(graph.nodes[size_t(from)].type);
        const NodeDecl* toDecl = registry.find(graph.nodes[size_t(to)].type);
        if (!toDecl || toDecl->findInput(link.to.port))
            connected.insert(link.to.str()); // no follow-on "not connected" for this input
        if (!fromDecl || !toDecl)
            continue;
        const PortDecl* out = fromDecl->findOutput(link.from.port);
        const PortDecl* in = toDecl->findInput(link.to.port);
        if (!out) {
            auto names = portNames(fromDecl->outputs);
            error(link.loc, where + "node \"" + link.from.node + "\" (" + fromDecl->type +
                                ") has no output \"" + link.from.port + "\"" +
                                (fromDecl->findInput(link.from.port)
                                     ? " (\"" + link.from.port + "\" is an input)"
                                     : suggestion(link.from.port, names)) +
                                "; outputs: " + quoteList(names));
        }
        if (!in) {
            auto names = portNames(toDecl->inputs);
            error(link.loc, where + "node \"" + link.to.node + "\" (" + toDecl->type +
                                ") has no input \"" + link.to.port + "\"" +
                                (toDecl->findOutput(link.to.port)
                                     ? " (\"" + link.to.port + "\" is an output)"
                                     : suggestion(link.to.port, names)) +
                                "; inputs: " + quoteList(names));
        }
        if (!out || !in)
            continue;
        validLinks.links.push_back(link);
        auto previous = inputLinks.find(link.to.str());
        if (previous != inputLinks.end() && !in->repeatable) {
            error(link.loc, where + "input \"" + link.to.str() + "\" is already connected (at " +
                                previous->second->loc.str() + "); it takes one link");
        }
        inputLinks.emplace(link.to.str(), &link);
        PortType produced = types.count(link.from.str()) ? types[link.from.str()] : out->type;
        if (!portAccepts(in->type, produced)) {
            error(link.loc, where + "type mismatch: \"" + link.from.str() + "\" gives " +
                                produced.str() + " but \"" + link.to.str() + "\" takes " +
                                in->type.str());
        }
    }

    for (auto& node : graph.nodes) {
        const NodeDecl* decl = registry.find(node.type);
        if (!decl)
            continue;
        for (auto& in : decl->inputs) {
            if (in.optional || connected.count(node.id + "." + in.name))
                continue;
            error(node.loc, "node \"" + node.id + "\": required input \"" + in.name + "\" (" +
                                in.type.str() + ") is not connected");
        }
    }

    std::string cycle;
    if (!graph.nodes.empty() && topologicalOrder(validLinks, &cycle).empty()) {
        auto first = cycle.substr(0, cycle.find(' '));
        error(graph.nodes[size_t(graph.findNode(first))].loc, "cycle: " + cycle);
    }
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

void throwIfAny(std::vector<Diagnostic>& diagnostics) {
    if (!diagnostics.empty())
        throw InputError(std::move(diagnostics));
}

} // namespace rf
