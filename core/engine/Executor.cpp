#include "core/engine/Executor.h"

#include "core/Memory.h"

#include "core/geometry/Bounds.h"

#include "core/engine/Validate.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <new>
#include <optional>
#include <set>

namespace rf {

double median(std::vector<double> values) {
    if (values.empty())
        return 0.0;
    std::sort(values.begin(), values.end());
    size_t mid = values.size() / 2;
    return values.size() % 2 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
}

uint64_t ValueCache::intern(const std::string& keyText) {
    return ids_.emplace(keyText, ids_.size()).first->second;
}

const CachedNode* ValueCache::find(uint64_t key) {
    auto it = entries_.find(key);
    if (it == entries_.end())
        return nullptr;
    uses_.splice(uses_.begin(), uses_, it->second.use);
    return &it->second.node;
}

void ValueCache::store(uint64_t key, CachedNode node) {
    size_t size = 0;
    for (auto& [port, value] : node.outputs)
        size += value ? value->bytes() : 0;
    if (size > maxBytes_)
        return; // would evict everything and still not fit
    if (auto old = entries_.find(key); old != entries_.end()) {
        bytes_ -= old->second.bytes;
        uses_.erase(old->second.use);
        entries_.erase(old);
    }
    while (bytes_ + size > maxBytes_ && !uses_.empty()) {
        auto victim = entries_.find(uses_.back());
        bytes_ -= victim->second.bytes;
        entries_.erase(victim);
        uses_.pop_back();
    }
    uses_.push_front(key);
    entries_[key] = Entry{std::move(node), size, uses_.begin()};
    bytes_ += size;
}

namespace {

// The box of a mesh, lines or points value (stats.json and explain report it per space).
std::optional<Bounds> geometryBounds(const Value& value) {
    if (auto* m = dynamic_cast<const Mesh*>(&value))
        return boundsOf(*m);
    if (auto* l = dynamic_cast<const Lines*>(&value))
        return boundsOf(*l);
    if (auto* p = dynamic_cast<const Points*>(&value))
        return boundsOf(*p);
    return std::nullopt;
}

Json boundsJson(const Value& value, const Bounds& b) {
    Json j = Json::object();
    j["space"] = spaceName(value.type().space);
    if (b.empty()) {
        j["min"] = nullptr;
        j["max"] = nullptr;
    } else {
        j["min"] = {b.lo.x, b.lo.y, b.lo.z};
        j["max"] = {b.hi.x, b.hi.y, b.hi.z};
    }
    return j;
}

} // namespace

RunResult executeGraph(const Graph& graph, const Registry& registry, const Plan& plan,
                       const ExecOptions& options) {
    RunResult result;
    result.threads = options.threads;
    const LinkIndex links = indexLinks(graph);
    for (size_t i = 0; i < graph.nodes.size(); ++i) {
        NodeRun run;
        run.id = graph.nodes[i].id;
        run.type = graph.nodes[i].type;
        run.ran = plan.runs[i];
        run.reason = plan.reasons[i];
        run.notes = graph.nodes[i].swapNotes;
        // Params an override made unread (the validator let them through): say so.
        if (const NodeDecl* decl = registry.find(run.type)) {
            std::set<std::string> connected;
            for (auto& in : links.incoming[i])
                connected.insert(in.link->to.port);
            const Json params = effectiveParams(graph.nodes[i], *decl);
            for (auto& [name, value] : graph.nodes[i].params.items())
                if (const ParamDecl* p = decl->findParam(name)) {
                    std::string why = p->unread(params, connected);
                    if (!why.empty() && !value.is_null())
                        run.notes.push_back("param \"" + name + "\" left out: " + why);
                }
        }
        result.nodes.push_back(std::move(run));
    }
    // Each node's key: its own text plus the ids of its inputs' keys (see ValueCache).
    std::vector<uint64_t> keys(graph.nodes.size(), 0);
    using Clock = std::chrono::steady_clock;
    auto runStart = Clock::now();
    std::map<std::string, ValuePtr>& values = result.values;
    const size_t running = size_t(std::count(plan.runs.begin(), plan.runs.end(), true));
    size_t done = 0;
    // With keepOnly: per output, the links of running nodes that have yet to read it.
    std::map<std::string, size_t> unread;
    if (options.keepOnly)
        for (int i : plan.order)
            if (plan.runs[size_t(i)])
                for (auto& in : links.incoming[size_t(i)])
                    ++unread[in.link->from.str()];
    const auto letGo = [&](const std::string& output) {
        if (options.keepOnly && unread[output] == 0 && !options.keepOnly->count(output))
            values.erase(output);
    };
    // After node i ran: what it read and no one else still reads, and what it made that no
    // one reads.
    // Node i has read its inputs: each goes once its last reader has.
    const auto releaseInputs = [&](int i) {
        if (!options.keepOnly)
            return;
        for (auto& in : links.incoming[size_t(i)]) {
            const std::string from = in.link->from.str();
            --unread[from];
            letGo(from);
        }
    };
    // Node i's outputs that nothing reads go at once.
    const auto releaseOutputs = [&](int i) {
        if (!options.keepOnly)
            return;
        const std::string prefix = graph.nodes[size_t(i)].id + ".";
        for (auto it = values.lower_bound(prefix);
             it != values.end() && it->first.compare(0, prefix.size(), prefix) == 0;) {
            const std::string key = (it++)->first;
            letGo(key);
        }
    };
    const auto released = [&](int i) {
        releaseInputs(i);
        releaseOutputs(i);
    };
    for (int i : plan.order) {
        if (!plan.runs[size_t(i)])
            continue;
        const GraphNode& node = graph.nodes[size_t(i)];
        if (options.progress)
            options.progress(done, running, node);
        ++done;
        const NodeDecl* decl = registry.find(node.type);
        NodeRun& run = result.nodes[size_t(i)];
        auto publish = [&](const std::map<std::string, ValuePtr>& outputs) {
            for (auto& [port, value] : outputs) {
                values[node.id + "." + port] = value;
                std::string text = port + ": " + value->describe();
                if (const std::optional<Bounds> b = geometryBounds(*value)) {
                    text += ", bbox " + boundsText(*b);
                    run.bounds[port] = boundsJson(*value, *b);
                }
                run.outputs.push_back(std::move(text));
            }
        };
        std::string who = "node \"" + node.id + "\" (" + node.type + "): ";
        auto fail = [&](const std::string& message) {
            return std::vector<Diagnostic>{{node.loc, who + message}};
        };
        std::map<std::string, std::vector<ValuePtr>> inputs;
        for (auto& in : links.incoming[size_t(i)]) {
            ValuePtr value = values.at(in.link->from.str());
            if (options.adaptInput) {
                try {
                    value = options.adaptInput(i, in.link->to.port, std::move(value));
                } catch (const InputError& e) {
                    throw InputError(fail(e.what()));
                } catch (const std::exception& e) {
                    throw RunError(fail(e.what()).front().str());
                }
            }
            inputs[in.link->to.port].push_back(std::move(value));
        }
        const Json params = effectiveParams(node, *decl);
        std::optional<FaceSharePart> faceShare;
        if (const auto it = options.faceShares.find(i); it != options.faceShares.end())
            faceShare = it->second;
        // The planner decides before the cache is asked: its decision is part of the key.
        std::optional<Shortcut> shortcut;
        {
            NodeContext probe(node.id, *decl, params, inputs, options.threads, graph.dir,
                              options.outputDir);
            probe.setFaceShare(faceShare);
            try {
                std::vector<Consumer> consumers;
                if (decl->shortcut && !options.noPrune) {
                    consumers = consumersOf(graph, registry, plan, links, i, values);
                    if (options.readByCaller && options.readByCaller(i)) {
                        Consumer caller;
                        caller.id = "--caller";
                        caller.type = "caller";
                        caller.params = Json::object();
                        consumers.push_back(std::move(caller));
                    }
                }
                shortcut = decideShortcut(*decl, probe, consumers, options.noPrune);
            } catch (const InputError& e) {
                throw InputError(fail(e.what()));
            } catch (const WriteError& e) {
                throw WriteError(fail(e.what()).front().str());
            } catch (const std::exception& e) {
                throw RunError(fail(e.what()).front().str());
            }
        }
        const bool cached = options.cache && !decl->sink && !faceShare &&
                            (!options.cacheable || options.cacheable(node));
        if (cached) {
            // Paths resolve against the graph's folder: the same params elsewhere are another
            // input. Repeatable inputs keep their file order.
            std::string text = node.type + "\n" + params.dump() + "\n" + graph.dir.string() + "\n" +
                               (shortcut ? "shortcut: " + shortcut->reason : "full") + "\n";
            for (auto& in : links.incoming[size_t(i)])
                text += in.link->to.port + "<-" + std::to_string(keys[size_t(in.from)]) + "." +
                        in.link->from.port + "\n";
            keys[size_t(i)] = options.cache->intern(text);
            if (const CachedNode* hit = options.cache->find(keys[size_t(i)])) {
                run.cached = true;
                run.ms = hit->ms;
                run.counters = hit->counters;
                run.shortcut = hit->shortcut;
                run.notes.insert(run.notes.end(), hit->notes.begin(), hit->notes.end());
                publish(hit->outputs);
                released(i);
                continue;
            }
        }
        std::map<std::string, ValuePtr> outputs;
        for (int repeat = 0; repeat < std::max(1, options.repeat); ++repeat) {
            // The last repeat's outputs are let go first, so a node that recycles its output
            // buffers (the z-buffer's framebuffer pool) finds them free, as from frame to frame.
            outputs.clear();
            NodeContext ctx(node.id, *decl, params, inputs, options.threads, graph.dir,
                            options.outputDir);
            ctx.setFaceShare(faceShare);
            auto start = Clock::now();
            try {
                if (shortcut) {
                    run.shortcut = shortcut->reason;
                    shortcut->apply(ctx);
                } else {
                    decl->execute(ctx);
                }
            } catch (const InputError& e) {
                throw InputError(fail(e.what()));
            } catch (const std::bad_alloc&) {
                throw RunError(fail("out of memory").front().str());
            } catch (const WriteError& e) {
                throw WriteError(fail(e.what()).front().str());
            } catch (const std::exception& e) {
                throw RunError(fail(e.what()).front().str());
            }
            run.ms.push_back(
                std::chrono::duration<double, std::milli>(Clock::now() - start).count());
            for (auto& out : decl->outputs)
                if (!ctx.outputs().count(out.name))
                    throw RunError(
                        fail("did not produce its output \"" + out.name + "\"").front().str());
            if (repeat == 0) {
                run.counters = ctx.counters();
                run.notes.insert(run.notes.end(), ctx.notes().begin(), ctx.notes().end());
            }
            outputs = ctx.outputs();
        }
        if (options.adaptOutputs) {
            // The inputs go first: what adapts the outputs (a sort-last composite) does not
            // hold the screen mesh meanwhile.
            inputs.clear();
            shortcut.reset();
            releaseInputs(i);
            try {
                options.adaptOutputs(i, outputs);
            } catch (const InputError& e) {
                throw InputError(fail(e.what()));
            } catch (const std::exception& e) {
                throw RunError(fail(e.what()).front().str());
            }
        }
        publish(outputs);
        if (cached)
            options.cache->store(keys[size_t(i)],
                                 {outputs, run.counters, run.notes, run.ms, run.shortcut});
        if (options.adaptOutputs)
            releaseOutputs(i);
        else
            released(i);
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
    stats["peak_rss_bytes"] = peakResidentBytes();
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
        if (!run.bounds.empty())
            node["bounds"] = run.bounds;
        nodes[run.id] = node;
    }
    stats["nodes"] = nodes;
    return stats;
}

} // namespace rf
