#include "core/engine/Executor.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <new>
#include <optional>

namespace rf {

double median(std::vector<double> values) {
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    size_t mid = values.size() / 2;
    return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

Plan planGraph(const Graph& graph, const Registry& registry,
               const std::vector<std::string>& probes, bool noPrune,
               std::vector<Diagnostic>& diagnostics) {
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
                diagnostics.push_back({loc, "node \"" + at.node + "\" (" + decl->type +
                                                ") has no port \"" + at.port +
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

std::vector<std::string> nodeKeys(const Graph& graph, const Registry& registry) {
    std::vector<std::string> keys(graph.nodes.size());
    const LinkIndex links = indexLinks(graph);
    for (int i : topologicalOrder(graph)) {
        const GraphNode& node = graph.nodes[size_t(i)];
        const NodeDecl* decl = registry.find(node.type);
        std::string text = node.type + "\n" +
                           (decl ? effectiveParams(node, *decl) : node.params).dump() + "\n";
        for (auto& in : links.incoming[size_t(i)]) // file order: repeatable inputs keep theirs
            text += in.link->to.port + "<-" + keys[size_t(in.from)] + "." + in.link->from.port +
                    "\n";
        // Paths resolve against the graph's folder: the same params elsewhere are another input.
        text += graph.dir.string();
        char hex[17];
        std::snprintf(hex, sizeof hex, "%016zx", std::hash<std::string>{}(text));
        keys[size_t(i)] = hex;
    }
    return keys;
}

namespace {
/// The running nodes that read `id`'s outputs, with the inputs of theirs already computed.
std::vector<Consumer> consumersOf(const Graph& graph, const Registry& registry, const Plan& plan,
                                  const LinkIndex& links, int node,
                                  const std::map<std::string, ValuePtr>& values) {
    std::vector<Consumer> consumers;
    for (auto& out : links.outgoing[size_t(node)]) {
        if (!plan.runs[size_t(out.to)])
            continue;
        const GraphNode& reader = graph.nodes[size_t(out.to)];
        const NodeDecl* decl = registry.find(reader.type);
        Consumer c{reader.id, reader.type, out.link->to.port, effectiveParams(reader, *decl), {}};
        for (auto& in : links.incoming[size_t(out.to)]) {
            auto it = values.find(in.link->from.str());
            if (it != values.end())
                c.inputs[in.link->to.port] = it->second;
        }
        consumers.push_back(std::move(c));
    }
    return consumers;
}
} // namespace

RunResult executeGraph(const Graph& graph, const Registry& registry, const Plan& plan,
                       const ExecOptions& options) {
    RunResult result;
    result.threads = options.threads;
    for (size_t i = 0; i < graph.nodes.size(); ++i) {
        NodeRun run;
        run.id = graph.nodes[i].id;
        run.type = graph.nodes[i].type;
        run.ran = plan.runs[i];
        run.reason = plan.reasons[i];
        run.notes = graph.nodes[i].swapNotes;
        result.nodes.push_back(std::move(run));
    }
    std::vector<std::string> keys;
    if (options.cache)
        keys = nodeKeys(graph, registry);
    const LinkIndex links = indexLinks(graph);
    using Clock = std::chrono::steady_clock;
    auto runStart = Clock::now();
    std::map<std::string, ValuePtr>& values = result.values;
    for (int i : plan.order) {
        if (!plan.runs[size_t(i)])
            continue;
        const GraphNode& node = graph.nodes[size_t(i)];
        const NodeDecl* decl = registry.find(node.type);
        NodeRun& run = result.nodes[size_t(i)];
        auto publish = [&](const std::map<std::string, ValuePtr>& outputs) {
            for (auto& [port, value] : outputs) {
                values[node.id + "." + port] = value;
                run.outputs.push_back(port + ": " + value->describe());
            }
        };
        if (options.cache && !decl->sink) {
            auto hit = options.cache->entries.find(keys[size_t(i)]);
            if (hit != options.cache->entries.end()) {
                run.cached = true;
                run.ms = hit->second.ms;
                run.counters = hit->second.counters;
                run.notes.insert(run.notes.end(), hit->second.notes.begin(),
                                 hit->second.notes.end());
                publish(hit->second.outputs);
                continue;
            }
        }
        std::string who = "node \"" + node.id + "\" (" + node.type + "): ";
        auto fail = [&](const std::string& message) {
            return std::vector<Diagnostic>{{node.loc, who + message}};
        };
        std::map<std::string, std::vector<ValuePtr>> inputs;
        for (auto& in : links.incoming[size_t(i)])
            inputs[in.link->to.port].push_back(values.at(in.link->from.str()));
        const Json params = effectiveParams(node, *decl);
        std::vector<Consumer> consumers;
        if (decl->shortcut && !options.noPrune)
            consumers = consumersOf(graph, registry, plan, links, i, values);
        std::map<std::string, ValuePtr> outputs;
        for (int repeat = 0; repeat < std::max(1, options.repeat); ++repeat) {
            NodeContext ctx(node.id, *decl, params, inputs, options.threads, graph.dir,
                            options.outputDir);
            auto start = Clock::now();
            try {
                std::optional<std::string> reason;
                if (decl->shortcut && !options.noPrune)
                    reason = decl->shortcut(ctx, consumers);
                if (reason)
                    run.shortcut = *reason;
                else
                    decl->execute(ctx);
            } catch (const InputError& e) {
                throw InputError(fail(e.what()));
            } catch (const std::bad_alloc&) {
                throw RunError(fail("out of memory").front().str());
            } catch (const std::exception& e) {
                throw RunError(fail(e.what()).front().str());
            }
            run.ms.push_back(
                std::chrono::duration<double, std::milli>(Clock::now() - start).count());
            for (auto& out : decl->outputs)
                if (!ctx.outputs().count(out.name))
                    throw RunError(fail("did not produce its output \"" + out.name + "\"")
                                       .front()
                                       .str());
            if (repeat == 0) {
                run.counters = ctx.counters();
                run.notes.insert(run.notes.end(), ctx.notes().begin(), ctx.notes().end());
            }
            outputs = ctx.outputs();
        }
        publish(outputs);
        if (options.cache && !decl->sink)
            options.cache->entries[keys[size_t(i)]] = {outputs, run.counters, run.notes, run.ms};
    }
    result.wallMs = std::chrono::duration<double, std::milli>(Clock::now() - runStart).count();
    for (auto& run : result.nodes)
        result.totalMs += median(run.ms);
    return result;
}

Json statsJson(const Graph& graph, const Plan& plan, const RunResult& result) {
    Json stats = Json::object();
    stats["graph"] = graph.file;
    stats["threads"] = result.threads;
    stats["total_ms"] = result.totalMs;
    stats["wall_ms"] = result.wallMs;
    Json order = Json::array();
    for (int i : plan.order)
        if (plan.runs[size_t(i)])
            order.push_back(graph.nodes[size_t(i)].id);
    stats["order"] = order;
    Json nodes = Json::object();
    for (auto& run : result.nodes) {
        Json node = Json::object();
        node["type"] = run.type;
        node["ran"] = run.ran;
        node[run.ran ? "why" : "pruned"] = run.reason;
        if (run.ran) {
            node["ms"] = median(run.ms);
            node["ms_min"] = run.ms.empty() ? 0.0 : *std::min_element(run.ms.begin(), run.ms.end());
            node["runs"] = run.ms.size();
            if (run.cached)
                node["cached"] = true;
            if (!run.shortcut.empty())
                node["shortcut"] = run.shortcut;
        }
        Json counters = Json::object();
        for (auto& [name, value] : run.counters)
            counters[name] = value;
        node["counters"] = counters;
        if (!run.notes.empty())
            node["notes"] = run.notes;
        if (!run.outputs.empty())
            node["outputs"] = run.outputs;
        nodes[run.id] = node;
    }
    stats["nodes"] = nodes;
    return stats;
}

} // namespace rf
