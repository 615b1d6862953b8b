#include "core/engine/Planner.h"

#include "core/engine/Validate.h"

namespace rf {

Plan planGraph(const Graph& graph, const Registry& registry, const std::vector<std::string>& probes,
               bool noPrune, std::vector<Diagnostic>& diagnostics) {
    Plan plan;
    const size_t n = graph.nodes.size();
    plan.order = topologicalOrder(graph);
    plan.runs.assign(n, false);
    plan.reasons.assign(n, "");

    std::vector<std::string> why(n);
    std::vector<int> work;
    auto require = [&](int i, const std::string& reason) {
        if (plan.runs[size_t(i)])
            return;
        plan.runs[size_t(i)] = true;
        plan.reasons[size_t(i)] = reason;
        work.push_back(i);
    };
    for (size_t i = 0; i < n; ++i) {
        const NodeDecl* decl = registry.find(graph.nodes[i].type);
        if (decl && decl->sink)
            require(int(i), "sink");
        else if (noPrune)
            require(int(i), "--no-prune");
    }
    for (auto& text : probes) {
        SourceLoc loc{"--probe " + text, 0, 0};
        auto dot = text.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
            diagnostics.push_back({loc, "expected NODE.PORT"});
            continue;
        }
        Endpoint at{text.substr(0, dot), text.substr(dot + 1)};
        int index = graph.findNode(at.node);
        if (index < 0) {
            diagnostics.push_back({loc, "no node \"" + at.node + "\" in the graph"});
            continue;
        }
        const NodeDecl* decl = registry.find(graph.nodes[size_t(index)].type);
        if (!decl)
            continue;
        if (!decl->findOutput(at.port)) {
            if (!decl->findInput(at.port)) {
                std::string ports;
                for (auto& p : decl->outputs)
                    ports += (ports.empty() ? "" : ", ") + p.name;
                diagnostics.push_back(
                    {loc, "node \"" + at.node + "\" (" + decl->type + ") has no port \"" + at.port +
                              "\"; outputs: " + (ports.empty() ? "none" : ports)});
                continue;
            }
            // An input port: probe the output linked to it.
            bool found = false;
            for (auto& link : graph.links)
                if (link.to.node == at.node && link.to.port == at.port) {
                    at = link.from;
                    found = true;
                    break;
                }
            if (!found) {
                diagnostics.push_back({loc, "input \"" + text + "\" is not connected"});
                continue;
            }
            index = graph.findNode(at.node);
        }
        plan.probes.push_back(at);
        require(index, "probed (" + at.str() + ")");
    }
    // Everything upstream of a running node runs too.
    const LinkIndex links = indexLinks(graph);
    while (!work.empty()) {
        int i = work.back();
        work.pop_back();
        for (auto& in : links.incoming[size_t(i)])
            require(in.from, "feeds " + in.link->to.str());
    }
    for (size_t i = 0; i < n; ++i)
        if (!plan.runs[i])
            plan.reasons[i] = "not needed: no sink or probe reads its outputs";
    return plan;
}

namespace {

// Consumers of `node`'s outputs with their downstream, while `budget` (consumers still to
// make) lasts: a graph whose paths multiply stops being followed there.
std::vector<Consumer> consumersWithin(const Graph& graph, const Registry& registry,
                                      const Plan& plan, const LinkIndex& links, int node,
                                      const std::map<std::string, ValuePtr>& values, int& budget) {
    std::vector<Consumer> consumers;
    for (auto& out : links.outgoing[size_t(node)]) {
        if (!plan.runs[size_t(out.to)])
            continue;
        const GraphNode& reader = graph.nodes[size_t(out.to)];
        const NodeDecl* decl = registry.find(reader.type);
        Consumer c;
        c.id = reader.id;
        c.type = reader.type;
        c.port = out.link->to.port;
        c.params = effectiveParams(reader, *decl);
        for (auto& in : links.incoming[size_t(out.to)]) {
            auto it = values.find(in.link->from.str());
            if (it != values.end())
                c.inputs[in.link->to.port] = it->second;
        }
        --budget;
        if (budget > 0)
            c.downstream = consumersWithin(graph, registry, plan, links, out.to, values, budget);
        c.downstreamKnown = budget > 0;
        if (!c.downstreamKnown)
            c.downstream.clear();
        consumers.push_back(std::move(c));
    }
    for (const Endpoint& probe : plan.probes)
        if (probe.node == graph.nodes[size_t(node)].id) {
            Consumer c;
            c.id = "--probe";
            c.type = "probe";
            c.port = probe.port;
            c.params = Json::object();
            consumers.push_back(std::move(c));
        }
    return consumers;
}

} // namespace

std::vector<Consumer> consumersOf(const Graph& graph, const Registry& registry, const Plan& plan,
                                  const LinkIndex& links, int node,
                                  const std::map<std::string, ValuePtr>& values) {
    int budget = 256; // consumers followed, in all
    return consumersWithin(graph, registry, plan, links, node, values, budget);
}

std::optional<Shortcut> decideShortcut(const NodeDecl& decl, const NodeContext& ctx,
                                       const std::vector<Consumer>& consumers, bool noPrune) {
    if (noPrune || !decl.shortcut)
        return std::nullopt;
    return decl.shortcut(ctx, consumers);
}

} // namespace rf
