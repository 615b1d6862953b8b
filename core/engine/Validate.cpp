#include "core/engine/Validate.h"

#include "core/engine/Suggest.h"
#include "core/engine/Topology.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <set>
#include <unordered_map>

namespace rf {

namespace {

std::string quoteList(const std::vector<std::string>& names) {
    std::string s;
    for (auto& n : names)
        s += (s.empty() ? "" : ", ") + n;
    return s.empty() ? "none" : s;
}

template <class Ports> std::vector<std::string> portNames(const Ports& ports) {
    std::vector<std::string> names;
    for (auto& p : ports)
        names.push_back(p.name);
    return names;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
    return didYouMean(word, candidates);
}

/// Whether the param was written by --set rather than in the graph file.
bool fromCommandLine(const GraphNode& node, const std::string& param) {
    auto it = node.paramLocs.find(param + "#key");
    return it != node.paramLocs.end() && it->second.file.rfind("--set ", 0) == 0;
}

/// Whether --set or --swap changed the node.
bool overridden(const GraphNode& node) {
    if (node.typeLoc.file.rfind("--swap ", 0) == 0)
        return true;
    for (auto& [name, loc] : node.paramLocs)
        if (loc.file.rfind("--set ", 0) == 0)
            return true;
    return false;
}

} // namespace

Json effectiveParams(const GraphNode& node, const NodeDecl& decl) {
    Json params = Json::object();
    for (auto& p : decl.params)
        params[p.name] = node.params.contains(p.name) ? node.params[p.name] : p.defaultValue;
    return params;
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
                if (auto space =
                        value.is_string() ? parseSpace(value.get<std::string>()) : std::nullopt)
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
    std::unordered_map<std::string, std::set<std::string>> linkedPorts; // input ports, by node
    for (auto& link : graph.links)
        linkedPorts[link.to.node].insert(link.to.port);

    for (auto& node : graph.nodes) {
        if (node.type.empty())
            continue; // already reported by the loader
        const NodeDecl* decl = registry.find(node.type);
        if (!decl) {
            const std::string prefix = node.type.substr(0, node.type.find('.'));
            if (node.type.find('.') != std::string::npos && registry.notLoaded(prefix)) {
                error(node.typeLoc, "node \"" + node.id + "\": node type \"" + node.type +
                                        "\" is unknown while plugin \"" + prefix +
                                        "\", which the graph names, is not loaded (above)");
                continue;
            }
            std::string plugin = registry.pluginHint(node.type);
            std::string hint = registry.closest(node.type);
            error(node.typeLoc, "node \"" + node.id + "\": unknown node type \"" + node.type +
                                    "\"" +
                                    (!plugin.empty() ? ": " + plugin
                                     : hint.empty()  ? " (rasterflow nodes lists them)"
                                                     : " (did you mean \"" + hint + "\"?)"));
            continue;
        }
        bool paramsOk = true;
        for (auto& [name, value] : node.params.items()) {
            auto keyLoc =
                node.paramLocs.count(name + "#key") ? node.paramLocs.at(name + "#key") : node.loc;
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
                                    ", got " + jsonBrief(value) + p->hint(value));
            }
        }
        if (paramsOk)
            for (auto& [name, value] : node.params.items()) {
                // pbrt's rule: a param the node will not read is a mistake, not a no-op. One
                // written in the file that an override on the command line made unread
                // (--set mesh.shape=file on a torus) is left out instead, with a note at run.
                std::string why = decl->findParam(name)->unread(effectiveParams(node, *decl),
                                                                linkedPorts[node.id]);
                // null is "not given" (automatic), whatever the param.
                if (why.empty() || value.is_null() ||
                    (!fromCommandLine(node, name) && overridden(node)))
                    continue;
                error(node.paramLocs.count(name + "#key") ? node.paramLocs.at(name + "#key")
                                                          : node.loc,
                      "node \"" + node.id + "\": param \"" + name + "\" is not read: " + why);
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
    const auto index = nodeIndexById(graph);
    for (auto& link : graph.links) {
        std::string where = "link \"" + link.from.str() + "\" -> \"" + link.to.str() + "\": ";
        int from = lookupNode(index, link.from.node), to = lookupNode(index, link.to.node);
        if (from < 0)
            error(link.loc,
                  where + "no node \"" + link.from.node + "\"" + suggestion(link.from.node, ids));
        if (to < 0)
            error(link.loc,
                  where + "no node \"" + link.to.node + "\"" + suggestion(link.to.node, ids));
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
            error(link.loc,
                  where + "node \"" + link.to.node + "\" (" + toDecl->type + ") has no input \"" +
                      link.to.port + "\"" +
                      (toDecl->findOutput(link.to.port) ? " (\"" + link.to.port + "\" is an output)"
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

void checkInputFiles(const Graph& graph, const Registry& registry,
                     std::vector<Diagnostic>& diagnostics) {
    namespace fs = std::filesystem;
    std::unordered_map<std::string, std::set<std::string>> linkedPorts;
    for (auto& link : graph.links)
        linkedPorts[link.to.node].insert(link.to.port);
    for (auto& node : graph.nodes) {
        const NodeDecl* decl = registry.find(node.type);
        if (!decl)
            continue;
        const Json params = effectiveParams(node, *decl);
        for (auto& p : decl->params) {
            if (!p.inputFile || !params[p.name].is_string() ||
                !p.unread(params, linkedPorts[node.id]).empty())
                continue;
            const std::string written = params[p.name].get<std::string>();
            if (written.empty())
                continue; // names no file; the node's own checks say whether it needs one
            std::error_code ec;
            fs::path file =
                fs::path(written).is_absolute() ? fs::path(written) : graph.dir / written;
            file = fs::absolute(file, ec).lexically_normal();
            std::string problem;
            if (!fs::exists(file, ec))
                problem = "does not exist";
            else if (fs::is_directory(file, ec))
                problem = "is a folder, not a file";
            else if (std::FILE* f = std::fopen(file.c_str(), "rb"))
                std::fclose(f);
            else
                problem = std::string("cannot be read: ") + std::strerror(errno);
            if (problem.empty())
                continue;
            auto loc = node.paramLocs.count(p.name) ? node.paramLocs.at(p.name) : node.loc;
            diagnostics.push_back({loc, "node \"" + node.id + "\": param \"" + p.name +
                                            "\": file " + file.string() + " " + problem});
        }
    }
}

void throwIfAny(std::vector<Diagnostic>& diagnostics) {
    if (!diagnostics.empty())
        throw InputError(std::move(diagnostics));
}

} // namespace rf
