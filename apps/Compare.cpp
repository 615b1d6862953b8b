#include "apps/Compare.h"

#include "apps/Report.h"
#include "apps/TradeoffPlot.h"
#include "core/compare/FramebufferDiff.h"
#include "core/compare/Timing.h"
#include "core/engine/Topology.h"
#include "core/engine/Validate.h"
#include "core/io/Png.h"
#include "core/io/TextFile.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

namespace rf::cli {

std::vector<std::string> splitTopLevel(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::string current;
    int depth = 0;
    bool inString = false;
    for (size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (inString) {
            if (c == '\\' && i + 1 < text.size())
                current += text[i++];
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            ++depth;
        } else if (c == ']' || c == '}') {
            --depth;
        } else if (c == separator && depth == 0) {
            parts.push_back(current);
            current.clear();
            continue;
        }
        current += c;
    }
    parts.push_back(current);
    return parts;
}

std::vector<Variant> expandVariants(const std::vector<std::string>& swaps,
                                    const std::vector<std::string>& sets,
                                    std::vector<Diagnostic>& diagnostics) {
    struct Choice {
        bool isSwap;
        std::string assignment;
    };
    std::vector<std::vector<Choice>> dimensions;
    auto addDimension = [&](const std::string& option, bool isSwap) {
        auto eq = option.find('=');
        SourceLoc loc{std::string(isSwap ? "--swap " : "--set ") + option, 0, 0};
        if (eq == std::string::npos || eq == 0) {
            diagnostics.push_back({loc, isSwap ? "expected NODE=TYPE_A,TYPE_B,..."
                                               : "expected NODE.PARAM=V1,V2,..."});
            return;
        }
        std::vector<Choice> choices;
        for (auto& value : splitTopLevel(option.substr(eq + 1))) {
            if (value.empty()) {
                diagnostics.push_back({loc, "empty alternative in the list"});
                return;
            }
            choices.push_back({isSwap, option.substr(0, eq + 1) + value});
        }
        dimensions.push_back(std::move(choices));
    };
    for (auto& s : swaps)
        addDimension(s, true);
    for (auto& s : sets)
        addDimension(s, false);
    std::vector<Variant> variants{Variant{}};
    for (auto& dimension : dimensions) {
        std::vector<Variant> next;
        for (auto& v : variants)
            for (auto& choice : dimension) {
                Variant w = v;
                (choice.isSwap ? w.swaps : w.sets).push_back(choice.assignment);
                w.label += (w.label.empty() ? "" : " ") + choice.assignment;
                next.push_back(std::move(w));
            }
        variants = std::move(next);
    }
    if (variants.size() == 1 && variants[0].label.empty())
        variants[0].label = "as written";
    return variants;
}

Variant exactVariant(const Graph& graph, const Registry& registry) {
    Variant exact;
    exact.label = "exact reference";
    for (auto& node : graph.nodes) {
        const NodeDecl* decl = registry.find(node.type);
        if (!decl)
            continue;
        // Follow the declared counterparts (each type names at most one other) to the end.
        Json params = Json::object();
        std::vector<std::string> seen{decl->type};
        while (decl->exact) {
            for (auto& [name, value] : decl->exact->params.items())
                params[name] = value;
            const std::string& keep = decl->exact->keepTypeWhen;
            if (!keep.empty() && node.type == decl->type && node.params.contains(keep) &&
                node.params[keep] == Json(true))
                break;
            const NodeDecl* next =
                decl->exact->type.empty() ? nullptr : registry.find(decl->exact->type);
            if (!next || std::find(seen.begin(), seen.end(), next->type) != seen.end())
                break;
            seen.push_back(next->type);
            decl = next;
        }
        if (decl->type != node.type)
            exact.swaps.push_back(node.id + "=" + decl->type);
        for (auto& [name, value] : params.items())
            if (decl->findParam(name))
                exact.sets.push_back(node.id + "." + name + "=" + value.dump());
    }
    return exact;
}

std::optional<Variant> parseExplicitVariant(const std::string& text,
                                            std::vector<Diagnostic>& diagnostics) {
    SourceLoc loc{"--variant " + text, 0, 0};
    Variant v;
    for (std::string item : splitTopLevel(text, ';')) {
        while (!item.empty() && item.front() == ' ')
            item.erase(item.begin());
        while (!item.empty() && item.back() == ' ')
            item.pop_back();
        const auto eq = item.find('=');
        if (item.empty() || eq == std::string::npos || eq == 0) {
            diagnostics.push_back({loc, "expected NODE=TYPE or NODE.PARAM=JSON items separated "
                                        "by ';', got \"" +
                                            item + "\""});
            return std::nullopt;
        }
        // NODE=TYPE has no dot before the '='; NODE.PARAM=JSON has one.
        const bool isSet = item.substr(0, eq).find('.') != std::string::npos;
        (isSet ? v.sets : v.swaps).push_back(item);
        v.label += (v.label.empty() ? "" : "; ") + item;
    }
    return v;
}

namespace {

struct PreparedVariant {
    int number = 0; ///< 0: the derived exact reference; else 1..N as listed
    Variant variant;
    Graph graph;
    Plan plan;
    RunResult result;
    std::string error; ///< why the variant failed to run ("" when it ran)
    int exitCode = 0;  ///< what `run` would have returned for it
    /// Per sink node: the framebuffer its first linked input carries (null: none), kept from
    /// the first run (or received from the rank that ran it).
    std::map<std::string, std::shared_ptr<const Framebuffer>> sinkFramebuffers;
    std::vector<const Framebuffer*> framebuffers; ///< per reference sink (null: none)
    std::vector<FramebufferDiff> diffs;           ///< per reference sink, against the reference
    std::vector<bool> pareto;                     ///< per reference sink
    /// The nodes this variant changes (type or params differ from the graph as written, or
    /// a node upstream does), timed apart from the others.
    std::set<std::string> changed;
    double sharedMs = 0;       ///< the median time of the stages it does not change
    TimeInterval time;         ///< a round's total: every stage but the sinks
    TimeInterval changedTime;  ///< the changed stages alone
    TimeOrder vsReference = TimeOrder::NoMeasurableDifference;
    bool ok() const { return error.empty(); }
    std::string name() const; ///< "N-label", for file names
};

PreparedVariant prepareVariant(const Graph& base, const Registry& registry, const Variant& v,
                               int number, std::vector<Diagnostic>& diagnostics) {
    PreparedVariant p;
    p.number = number;
    p.variant = v;
    p.graph = base;
    std::vector<Diagnostic> own;
    for (auto& s : v.swaps)
        applySwap(p.graph, registry, s, own);
    for (auto& s : v.sets)
        applySet(p.graph, s, own);
    validateGraph(p.graph, registry, own);
    if (own.empty())
        p.plan = planGraph(p.graph, registry, {}, false, own);
    for (auto& d : own)
        diagnostics.push_back({d.loc, "variant \"" + v.label + "\": " + d.message});
    return p;
}

/// A budget for --pick: METRIC OP VALUE.
struct Budget {
    std::string metric; ///< "" = the plotted metric
    std::string op;     ///< ">=", "<=", ">" or "<"
    double value = 0;
    std::string text;
};

const std::vector<std::string>& pickMetrics() {
    static const std::vector<std::string> names = {
        "psnr_db",          "id_mismatch_percent", "id_mismatch_pixels", "color_mean_error",
        "color_max_error",  "color_diff_pixels",   "depth_max_error",    "depth_mean_error",
        "depth_diff_pixels"};
    return names;
}

double metricValue(const FramebufferDiff& d, const std::string& name) {
    if (name == "psnr_db")
        return d.psnr;
    if (name == "id_mismatch_percent")
        return d.idMismatchPercent();
    if (name == "id_mismatch_pixels")
        return double(d.idMismatches);
    if (name == "color_mean_error")
        return d.colorMeanError;
    if (name == "color_max_error")
        return d.colorMaxError;
    if (name == "color_diff_pixels")
        return double(d.colorDiffPixels);
    if (name == "depth_max_error")
        return d.depthMaxError;
    if (name == "depth_mean_error")
        return d.depthMeanError;
    return double(d.depthDiffPixels);
}

Budget parseBudget(const std::string& text) {
    Budget b;
    b.text = text;
    size_t at = text.find_first_of("<>");
    auto bad = [&](const std::string& why) {
        std::string names;
        for (auto& m : pickMetrics())
            names += (names.empty() ? "" : ", ") + m;
        return InputError("--pick " + text + ": error: " + why +
                          "; expected METRIC OP VALUE with OP one of >=, <=, >, < and METRIC one "
                          "of " + names + " (or OP VALUE for --metric's error), e.g. psnr_db>=40");
    };
    if (at == std::string::npos)
        throw bad("no comparison");
    auto trim = [](std::string s) {
        s.erase(0, s.find_first_not_of(' '));
        s.erase(s.find_last_not_of(' ') + 1);
        return s;
    };
    b.metric = trim(text.substr(0, at));
    b.op = text.substr(at, at + 1 < text.size() && text[at + 1] == '=' ? 2 : 1);
    const std::string number = trim(text.substr(at + b.op.size()));
    if (!b.metric.empty() &&
        std::find(pickMetrics().begin(), pickMetrics().end(), b.metric) == pickMetrics().end())
        throw bad("unknown metric \"" + b.metric + "\"");
    size_t used = 0;
    try {
        b.value = std::stod(number, &used);
    } catch (...) {
        used = 0;
    }
    if (number.empty() || used != number.size() || std::isnan(b.value))
        throw bad("\"" + number + "\" is not a number");
    return b;
}

bool meets(double value, const Budget& b) {
    if (b.op == ">=")
        return value >= b.value;
    if (b.op == "<=")
        return value <= b.value;
    if (b.op == ">")
        return value > b.value;
    return value < b.value;
}

/// The nodes of `g` that differ from `base` (the graph as written): another type or other
/// effective params, or a changed node upstream. Sinks are not counted: they run every round
/// anyway and write what the variant drew.
std::set<std::string> changedNodes(const Graph& base, const Graph& g, const Registry& registry) {
    std::set<std::string> changed;
    const LinkIndex links = indexLinks(g);
    for (int i : topologicalOrder(g)) {
        const GraphNode& node = g.nodes[size_t(i)];
        const NodeDecl* decl = registry.find(node.type);
        if (!decl || decl->sink)
            continue;
        bool differs = true;
        if (const int at = base.findNode(node.id); at >= 0) {
            const GraphNode& before = base.nodes[size_t(at)];
            if (const NodeDecl* beforeDecl = registry.find(before.type))
                differs = before.type != node.type ||
                          effectiveParams(before, *beforeDecl) != effectiveParams(node, *decl);
        }
        for (const IndexedLink& in : links.incoming[size_t(i)])
            differs = differs || changed.count(g.nodes[size_t(in.from)].id) > 0;
        if (differs)
            changed.insert(node.id);
    }
    return changed;
}

/// The nodes whose outputs a sink reads: compare diffs those values itself (every plane of a
/// framebuffer), so the planner is told that the caller reads them too, and the timed rounds
/// do the work whose result is compared.
std::function<bool(int)> sinkFeeders(const Graph& graph, const Registry& registry) {
    std::set<int> feeders;
    for (auto& node : graph.nodes) {
        const NodeDecl* decl = registry.find(node.type);
        if (!decl || !decl->sink)
            continue;
        for (auto& link : graph.links)
            if (link.to.node == node.id)
                feeders.insert(graph.findNode(link.from.node));
    }
    return [feeders](int node) { return feeders.count(node) > 0; };
}

/// Fills p.sinkFramebuffers from the first run's values: per sink, the value of the first link
/// into it that has one, when that is a framebuffer.
void keepSinkFramebuffers(PreparedVariant& p, const Registry& registry) {
    for (auto& node : p.graph.nodes) {
        const NodeDecl* decl = registry.find(node.type);
        if (!decl || !decl->sink)
            continue;
        std::shared_ptr<const Framebuffer> fb;
        for (auto& link : p.graph.links)
            if (link.to.node == node.id) {
                auto it = p.result.values.find(link.from.str());
                if (it != p.result.values.end()) {
                    fb = std::dynamic_pointer_cast<const Framebuffer>(it->second);
                    break;
                }
            }
        p.sinkFramebuffers[node.id] = std::move(fb);
    }
}

const Framebuffer* sinkFramebuffer(const PreparedVariant& p, const std::string& sink) {
    auto it = p.sinkFramebuffers.find(sink);
    return it == p.sinkFramebuffers.end() ? nullptr : it->second.get();
}

std::string fileSafe(const std::string& label) {
    std::string s;
    for (char c : label)
        s += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
    return s.substr(0, 80);
}

std::string PreparedVariant::name() const {
    return std::to_string(number) + "-" + fileSafe(variant.label);
}

std::string number(double v, int precision = 6) {
    if (std::isinf(v))
        return "inf";
    std::ostringstream s;
    s << std::setprecision(precision) << v;
    return s.str();
}

/// A CSV field (RFC 4180): quoted when it holds a comma, quote or line break; quotes doubled.
std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos)
        return text;
    std::string out = "\"";
    for (char c : text)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

/// The timed rounds: every variant that ran once more per round, interleaved (forward in even
/// rounds, backward in odd ones, so drift and warm-up hit all alike), every stage but the
/// sinks run afresh (no cache: each round is a whole frame, and the outputs are already
/// known). A round's total is the sum of its stages' times, split into the stages the
/// variant changes and the others. At least options.repeat rounds; then until every
/// variant's interval of its total is within ± options.targetPercent of its median, or
/// options.maxRuns rounds.
void timeInRounds(std::vector<PreparedVariant>& prepared, const Graph& base,
                  const Registry& registry, const CompareOptions& options, Progress& progress) {
    const size_t n = prepared.size();
    std::vector<std::vector<double>> totals(n), changedSamples(n), sharedSamples(n);
    // Per variant and node: its time in each round (compare.json's per-node medians).
    std::vector<std::vector<std::vector<double>>> nodeSamples(n);
    std::vector<Plan> plans(n);
    for (size_t i = 0; i < n; ++i) {
        auto& p = prepared[i];
        if (!p.ok())
            continue;
        p.changed = changedNodes(base, p.graph, registry);
        plans[i] = p.plan;
        for (size_t k = 0; k < p.graph.nodes.size(); ++k) {
            const NodeDecl* decl = registry.find(p.graph.nodes[k].type);
            if (decl && decl->sink)
                plans[i].runs[k] = false; // what a variant draws is written once, not timed
        }
    }
    const int minRounds = std::max(1, options.repeat);
    const int maxRounds = std::max(minRounds, options.maxRuns);
    for (int round = 0; round < maxRounds; ++round) {
        for (size_t k = 0; k < n; ++k) {
            const size_t i = round % 2 ? n - 1 - k : k;
            auto& p = prepared[i];
            if (!p.ok())
                continue;
            // The fewest rounds after the first runs are what is sure to come.
            const double expected = double(n) * double(1 + minRounds);
            progress.update("timed round " + std::to_string(round + 1) + ", variant " +
                                std::to_string(i + 1) + "/" + std::to_string(n) + ": " +
                                p.variant.label,
                            std::min(0.99, (double(n) * double(1 + round) + double(k)) / expected));
            ExecOptions exec;
            exec.threads = options.threads;
            exec.readByCaller = sinkFeeders(p.graph, registry);
            RunResult r;
            try {
                r = executeGraph(p.graph, registry, plans[i], exec);
            } catch (const std::exception& e) {
                p.error = std::string("failed in a timed round: ") + e.what();
                p.exitCode = 1;
                continue;
            }
            double changedMs = 0, sharedMs = 0;
            nodeSamples[i].resize(r.nodes.size());
            for (size_t j = 0; j < r.nodes.size(); ++j) {
                const NodeRun& run = r.nodes[j];
                if (!run.ran || run.ms.empty())
                    continue;
                (p.changed.count(run.id) ? changedMs : sharedMs) += run.ms.front();
                nodeSamples[i][j].push_back(run.ms.front());
            }
            changedSamples[i].push_back(changedMs);
            sharedSamples[i].push_back(sharedMs);
            totals[i].push_back(changedMs + sharedMs);
        }
        if (round + 1 < minRounds)
            continue;
        bool precise = true;
        for (size_t i = 0; i < n; ++i)
            if (prepared[i].ok() && medianInterval(totals[i]).relativeHalfWidth() * 100.0 >
                                        options.targetPercent)
                precise = false;
        if (precise)
            break;
    }
    for (size_t i = 0; i < n; ++i) {
        prepared[i].time = medianInterval(totals[i]);
        prepared[i].changedTime = medianInterval(changedSamples[i]);
        prepared[i].sharedMs = medianInterval(sharedSamples[i]).median;
        // The rounds' times replace the first run's single one, node by node (the sinks,
        // not run in the rounds, keep theirs).
        auto& nodes = prepared[i].result.nodes;
        for (size_t j = 0; j < nodeSamples[i].size() && j < nodes.size(); ++j)
            if (!nodeSamples[i][j].empty())
                nodes[j].ms = nodeSamples[i][j];
    }
}

} // namespace

struct CompareJob::State {
    CompareOptions options;
    std::optional<Budget> budget;
    Registry registry;
    Graph base;
    std::vector<PreparedVariant> prepared;
    int referenceIndex = -1;
    std::filesystem::path outDir;
    std::vector<int> measuredOn; ///< per variant, the rank that ran it (-1: this process)
    int ranks = 0;               ///< of a distributed compare (0: one process)
    std::string assignment;
    std::vector<size_t> handOut; ///< the order the variants were handed out in
};

CompareJob::~CompareJob() = default;

CompareJob::CompareJob(const CompareOptions& opts) : state_(std::make_unique<State>()) {
    state_->options = opts;
    State& st = *state_;
    const CompareOptions& options = st.options;
    if (!options.pick.empty())
        st.budget = parseBudget(options.pick); // a bad budget is a bad command line: before work
    Registry& registry = st.registry;
    std::vector<Diagnostic> diagnostics;
    Graph& base = st.base;
    base = loadGraphAndPlugins(registry, options.graph, options, diagnostics);
    validateGraph(base, registry, diagnostics);
    throwIfAny(diagnostics);

    std::vector<Variant> variants;
    if (!options.swaps.empty() || !options.sets.empty() || options.variants.empty())
        variants = expandVariants(options.swaps, options.sets, diagnostics);
    for (auto& text : options.variants)
        if (auto v = parseExplicitVariant(text, diagnostics))
            variants.push_back(std::move(*v));
    throwIfAny(diagnostics);
    // Variants are numbered 1..N as listed, whatever the reference; the derived exact
    // reference, when it is the reference, is variant 0. Every variant is validated before
    // anything runs: a bad override is a bad command line.
    std::vector<PreparedVariant>& prepared = st.prepared;
    if (options.reference == "exact")
        prepared.push_back(
            prepareVariant(base, registry, exactVariant(base, registry), 0, diagnostics));
    for (size_t i = 0; i < variants.size(); ++i)
        prepared.push_back(prepareVariant(base, registry, variants[i], int(i + 1), diagnostics));
    throwIfAny(diagnostics);
    // Variants run one after another: each must fit the budget on its own.
    for (auto& p : prepared)
        checkMemory(p.graph, registry, p.plan, options.maxMemory);
    int& referenceIndex = st.referenceIndex;
    referenceIndex = options.reference == "exact" ? 0 : -1;
    if (referenceIndex < 0) {
        for (size_t i = 0; i < prepared.size(); ++i)
            if (prepared[i].variant.label == options.reference ||
                std::to_string(prepared[i].number) == options.reference)
                referenceIndex = int(i);
        if (referenceIndex < 0) {
            std::string labels;
            for (auto& p : prepared)
                labels += "\n  " + std::to_string(p.number) + ": " + p.variant.label;
            throw InputError("--reference " + options.reference +
                             ": error: no such variant; use \"exact\" or one of:" + labels);
        }
    }

    st.outDir = options.outDir.empty() ? std::filesystem::path("out") / (base.name + "-compare")
                                       : std::filesystem::path(options.outDir);
    st.measuredOn.assign(prepared.size(), -1);
}

size_t CompareJob::variantCount() const { return state_->prepared.size(); }

const std::filesystem::path& CompareJob::outDir() const { return state_->outDir; }

std::vector<size_t> CompareJob::handOutOrder(std::string& how) const {
    const State& st = *state_;
    std::vector<size_t> order(st.prepared.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    how = "in row order";
    const std::filesystem::path previous = st.outDir / "compare.json";
    std::error_code ec;
    if (!std::filesystem::is_regular_file(previous, ec))
        return order;
    // The earlier compare's time per variant, by its swaps and sets.
    std::map<std::string, double> measured;
    try {
        const Json json = Json::parse(readFileBytes(previous));
        if (json.at("graph") != st.options.graph || json.at("threads") != st.options.threads)
            return order;
        for (const Json& v : json.at("variants"))
            if (v.contains("total_ms_median") && v["total_ms_median"].is_number())
                measured[Json{v.at("swaps"), v.at("sets")}.dump()] =
                    v["total_ms_median"].get<double>();
    } catch (const std::exception&) {
        return order; // not a compare.json this can read: row order
    }
    if (measured.empty())
        return order;
    std::vector<double> cost(order.size(), std::numeric_limits<double>::infinity());
    size_t known = 0;
    for (size_t i = 0; i < order.size(); ++i) {
        const Variant& v = st.prepared[i].variant;
        if (const auto it = measured.find(Json{v.swaps, v.sets}.dump()); it != measured.end())
            cost[i] = it->second, ++known;
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return cost[a] > cost[b]; });
    how = "slowest first, by the times the compare.json in the output folder measured (" +
          std::to_string(known) + " of " + std::to_string(order.size()) +
          " variants; the others first)";
    return order;
}

void CompareJob::setDistribution(int ranks, const std::string& assignment,
                                 std::vector<size_t> order) {
    state_->ranks = ranks;
    state_->assignment = assignment;
    state_->handOut = std::move(order);
}

namespace {

// An outcome is a header and the arrays it names: the length of the header, the header as
// MessagePack (numbers keep every bit: MessagePack's float64, or float32 where that is exact),
// then the arrays of pixels and the files' bytes one after another, each named in the header by
// its number ({"blob": k}) and sized in its "blobs" list.
class OutcomeWriter {
public:
    template <class T> Json add(const std::vector<T>& values) {
        return add(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    }
    Json add(std::string bytes) {
        owned_.push_back(std::make_unique<std::string>(std::move(bytes)));
        return add(owned_.back()->data(), owned_.back()->size());
    }
    std::string finish(Json header) const {
        Json sizes = Json::array();
        size_t total = 0;
        for (auto& [data, size] : blobs_) {
            sizes.push_back(size);
            total += size;
        }
        header["blobs"] = sizes;
        const std::vector<uint8_t> packed = Json::to_msgpack(header);
        const uint64_t length = packed.size();
        std::string out;
        out.reserve(sizeof length + packed.size() + total);
        out.append(reinterpret_cast<const char*>(&length), sizeof length);
        out.append(packed.begin(), packed.end());
        for (auto& [data, size] : blobs_)
            out.append(data, size);
        return out;
    }

private:
    Json add(const char* data, size_t size) {
        blobs_.emplace_back(data, size);
        return {{"blob", blobs_.size() - 1}};
    }
    std::vector<std::pair<const char*, size_t>> blobs_;
    std::vector<std::unique_ptr<std::string>> owned_;
};

class OutcomeReader {
public:
    explicit OutcomeReader(const std::string& bytes) : bytes_(bytes) {
        uint64_t length = 0;
        if (bytes.size() < sizeof length)
            throw RunError("compare: a variant's outcome is cut short");
        std::memcpy(&length, bytes.data(), sizeof length);
        if (length > bytes.size() - sizeof length)
            throw RunError("compare: a variant's outcome is cut short");
        header_ = Json::from_msgpack(bytes.begin() + std::ptrdiff_t(sizeof length),
                                     bytes.begin() + std::ptrdiff_t(sizeof length + length));
        size_t at = sizeof length + size_t(length);
        for (const Json& size : header_.at("blobs")) {
            offsets_.push_back(at);
            at += size.get<size_t>();
        }
        offsets_.push_back(at);
        if (at != bytes.size())
            throw RunError("compare: a variant's outcome does not hold the arrays it names");
    }
    const Json& header() const { return header_; }
    std::string_view blob(const Json& ref) const {
        const size_t k = ref.at("blob").get<size_t>();
        if (k + 1 >= offsets_.size())
            throw RunError("compare: a variant's outcome names an array it does not hold");
        return std::string_view(bytes_).substr(offsets_[k], offsets_[k + 1] - offsets_[k]);
    }
    template <class T> std::vector<T> array(const Json& ref) const {
        const std::string_view bytes = blob(ref);
        if (bytes.size() % sizeof(T) != 0)
            throw RunError("compare: a variant's outcome holds a broken pixel array");
        std::vector<T> values(bytes.size() / sizeof(T));
        if (!values.empty())
            std::memcpy(values.data(), bytes.data(), bytes.size());
        return values;
    }

private:
    const std::string& bytes_;
    Json header_;
    std::vector<size_t> offsets_;
};

Json framebufferJson(const Framebuffer& fb, OutcomeWriter& writer) {
    return {{"width", fb.width},
            {"height", fb.height},
            {"color", writer.add(fb.color)},
            {"depth", writer.add(fb.depth)},
            {"prim_id", writer.add(fb.primId)},
            {"overflow", writer.add(fb.overflow)},
            {"triangle", writer.add(fb.triangle)},
            {"hit_inv_w", writer.add(fb.hitInvW)},
            {"gbuffer_subpixel_bits", fb.gbufferSubpixelBits},
            {"gbuffer_perspective", fb.gbufferPerspective}};
}

std::shared_ptr<const Framebuffer> framebufferFrom(const Json& j, const OutcomeReader& reader) {
    auto fb = std::make_shared<Framebuffer>();
    fb->width = j.at("width").get<int>();
    fb->height = j.at("height").get<int>();
    fb->color = reader.array<Vec3f>(j.at("color"));
    fb->depth = reader.array<double>(j.at("depth"));
    fb->primId = reader.array<int32_t>(j.at("prim_id"));
    fb->overflow = reader.array<uint8_t>(j.at("overflow"));
    fb->triangle = reader.array<int32_t>(j.at("triangle"));
    fb->hitInvW = reader.array<double>(j.at("hit_inv_w"));
    fb->gbufferSubpixelBits = j.at("gbuffer_subpixel_bits").get<int>();
    fb->gbufferPerspective = j.at("gbuffer_perspective").get<bool>();
    return fb;
}

Json intervalJson(const TimeInterval& t) {
    return {{"median", t.median}, {"lo", t.lo},     {"hi", t.hi},
            {"min", t.min},       {"runs", t.runs}, {"confidence", t.confidence}};
}

TimeInterval intervalFrom(const Json& j) {
    TimeInterval t;
    t.median = j.at("median").get<double>();
    t.lo = j.at("lo").get<double>();
    t.hi = j.at("hi").get<double>();
    t.min = j.at("min").get<double>();
    t.runs = j.at("runs").get<int>();
    t.confidence = j.at("confidence").get<double>();
    return t;
}

std::string readBytes(const std::filesystem::path& file) {
    try {
        return readFileBytes(file);
    } catch (const RunError&) {
        throw WriteError(file.string() + ": error: cannot read back what the variant wrote");
    }
}

} // namespace

std::string CompareJob::runVariant(size_t index, ValueCache& cache,
                                   const std::filesystem::path& scratch) {
    State& st = *state_;
    PreparedVariant p = st.prepared.at(index);
    const std::filesystem::path dir = scratch / "variants" / p.name();
    ExecOptions exec;
    exec.threads = st.options.threads;
    exec.repeat = 1; // the timed rounds below repeat
    exec.cache = &cache;
    exec.outputDir = dir;
    exec.readByCaller = sinkFeeders(p.graph, st.registry);
    std::filesystem::create_directories(dir);
    // As compareCommand: a variant that fails is reported in its row.
    try {
        p.result = executeGraph(p.graph, st.registry, p.plan, exec);
        keepSinkFramebuffers(p, st.registry);
    } catch (const InputError& e) {
        p.error = e.what();
        p.exitCode = 2;
    } catch (const WriteError&) {
        throw;
    } catch (const std::exception& e) {
        p.error = e.what();
        p.exitCode = 1;
    }
    if (p.ok()) {
        std::vector<PreparedVariant> one;
        one.push_back(std::move(p));
        Progress silent(false);
        timeInRounds(one, st.base, st.registry, st.options, silent);
        p = std::move(one.front());
    }

    Json o = {{"variant", index},
              {"error", p.error},
              {"exit_code", p.exitCode},
              {"time", intervalJson(p.time)},
              {"changed_time", intervalJson(p.changedTime)},
              {"shared_ms", p.sharedMs},
              {"changed", p.changed}};
    Json nodes = Json::array();
    for (const NodeRun& run : p.result.nodes)
        nodes.push_back({{"id", run.id},
                         {"type", run.type},
                         {"ran", run.ran},
                         {"reason", run.reason},
                         {"ms", run.ms},
                         {"cached", run.cached},
                         {"shortcut", run.shortcut},
                         {"counters", run.counters},
                         {"notes", run.notes}});
    o["nodes"] = nodes;
    OutcomeWriter writer;
    Json framebuffers = Json::object();
    for (auto& [sink, fb] : p.sinkFramebuffers)
        framebuffers[sink] = fb ? framebufferJson(*fb, writer) : Json();
    o["framebuffers"] = framebuffers;
    Json files = Json::object();
    if (std::filesystem::exists(dir))
        for (auto& entry : std::filesystem::recursive_directory_iterator(dir))
            if (entry.is_regular_file()) {
                files[std::filesystem::relative(entry.path(), scratch).generic_string()] =
                    writer.add(readBytes(entry.path()));
            }
    o["files"] = files;
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
    return writer.finish(std::move(o));
}

void CompareJob::takeOutcome(const std::string& bytes, int rank,
                             const std::filesystem::path& staging) {
    State& st = *state_;
    const OutcomeReader reader(bytes);
    const Json& o = reader.header();
    const size_t index = o.at("variant").get<size_t>();
    if (index >= st.prepared.size())
        throw RunError("compare: an outcome for variant index " + std::to_string(index) +
                       ", beyond the " + std::to_string(st.prepared.size()) + " variants");
    PreparedVariant& p = st.prepared[index];
    p.error = o.at("error").get<std::string>();
    p.exitCode = o.at("exit_code").get<int>();
    p.time = intervalFrom(o.at("time"));
    p.changedTime = intervalFrom(o.at("changed_time"));
    p.sharedMs = o.at("shared_ms").get<double>();
    p.changed = o.at("changed").get<std::set<std::string>>();
    p.result.nodes.clear();
    for (const Json& n : o.at("nodes")) {
        NodeRun run;
        run.id = n.at("id").get<std::string>();
        run.type = n.at("type").get<std::string>();
        run.ran = n.at("ran").get<bool>();
        run.reason = n.at("reason").get<std::string>();
        run.ms = n.at("ms").get<std::vector<double>>();
        run.cached = n.at("cached").get<bool>();
        run.shortcut = n.at("shortcut").get<std::string>();
        run.counters = n.at("counters").get<std::map<std::string, double>>();
        run.notes = n.at("notes").get<std::vector<std::string>>();
        p.result.nodes.push_back(std::move(run));
    }
    p.sinkFramebuffers.clear();
    for (auto& [sink, fb] : o.at("framebuffers").items())
        p.sinkFramebuffers[sink] = fb.is_null() ? nullptr : framebufferFrom(fb, reader);
    std::filesystem::create_directories(staging / "variants" / p.name());
    for (auto& [rel, content] : o.at("files").items()) {
        const std::filesystem::path file = staging / rel;
        std::filesystem::create_directories(file.parent_path());
        writeFileChecked(file, reader.blob(content));
    }
    st.measuredOn[index] = rank;
}

int compareCommand(const CompareOptions& options, std::ostream& out) {
    CompareJob job(options);
    CompareJob::State& st = *job.state_;
    const Registry& registry = st.registry;
    std::vector<PreparedVariant>& prepared = st.prepared;
    StagingDir staging(st.outDir);
    Progress progress(!options.quiet);
    const int minRounds = std::max(1, options.repeat);
    ValueCache cache; // stages upstream of what a variant changes run once for all
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        if (!p.ok())
            continue;
        progress.update("variant " + std::to_string(i + 1) + "/" + std::to_string(prepared.size()) +
                            ": " + p.variant.label,
                        double(i) / (double(prepared.size()) * double(1 + minRounds)));
        ExecOptions exec;
        exec.threads = options.threads;
        exec.repeat = 1; // the timed rounds below repeat, interleaved
        exec.cache = &cache;
        exec.outputDir = staging.path() / "variants" / p.name();
        exec.readByCaller = sinkFeeders(p.graph, registry);
        std::filesystem::create_directories(exec.outputDir);
        // A variant that fails is reported in its row; the others still run.
        try {
            p.result = executeGraph(p.graph, registry, p.plan, exec);
        } catch (const InputError& e) {
            p.error = e.what();
            p.exitCode = 2;
            continue;
        } catch (const WriteError&) {
            throw; // not the variant's fault: the whole comparison stops
        } catch (const std::exception& e) {
            p.error = e.what();
            p.exitCode = 1;
            continue;
        }
        keepSinkFramebuffers(p, registry);
    }
    timeInRounds(prepared, st.base, registry, options, progress);
    progress.clear();
    return job.finish(staging, out);
}

int CompareJob::finish(StagingDir& staging, std::ostream& out) {
    State& st = *state_;
    const CompareOptions& options = st.options;
    const Registry& registry = st.registry;
    const Graph& base = st.base;
    std::vector<PreparedVariant>& prepared = st.prepared;
    const int referenceIndex = st.referenceIndex;
    const std::optional<Budget>& budget = st.budget;
    const std::filesystem::path& outDir = st.outDir;
    for (auto& p : prepared)
        if (p.ok() && prepared[size_t(referenceIndex)].ok())
            p.vsReference = compareTimes(p.time, prepared[size_t(referenceIndex)].time);

    // The reference's sinks that receive a framebuffer, in file order: one row each.
    PreparedVariant& reference = prepared[size_t(referenceIndex)];
    std::vector<std::string> sinks;
    if (reference.ok())
        for (auto& node : reference.graph.nodes) {
            const NodeDecl* decl = registry.find(node.type);
            if (decl && decl->sink && sinkFramebuffer(reference, node.id))
                sinks.push_back(node.id);
        }
    if (reference.ok() && sinks.empty())
        throw InputError(options.graph + ": error: no sink of the graph receives a framebuffer; "
                                         "compare measures framebuffers");
    const DiffThresholds thresholds{options.colorThreshold, options.depthThreshold};
    std::filesystem::create_directories(staging.path() / "diff");
    for (auto& p : prepared) {
        if (!p.ok() || !reference.ok())
            continue;
        for (auto& sink : sinks) {
            const Framebuffer* ref = sinkFramebuffer(reference, sink);
            const Framebuffer* var = sinkFramebuffer(p, sink);
            if (!var || var->width != ref->width || var->height != ref->height) {
                p.error = "sink \"" + sink + "\" receives " +
                          (var ? "a framebuffer of another size" : "no framebuffer") +
                          " than the reference's";
                p.exitCode = 2;
                break;
            }
            p.framebuffers.push_back(var);
            p.diffs.push_back(diffFramebuffers(*ref, *var, thresholds));
            for (DiffPlane plane : {DiffPlane::Color, DiffPlane::Depth, DiffPlane::PrimitiveId})
                writePng(staging.path() / "diff" /
                             (p.name() + (sinks.size() > 1 ? "-" + sink : "") + "-" +
                              diffPlaneName(plane) + ".png"),
                         diffImage(*ref, *var, plane, thresholds));
        }
        if (!p.ok()) {
            p.framebuffers.clear();
            p.diffs.clear();
        }
    }
    if (!reference.ok())
        reference.error = "the reference failed: " + reference.error;

    // The plotted error, per sink: id mismatches when they tell variants apart, else colour.
    std::string metric = options.metric;
    if (metric == "auto") {
        metric = "color_mean_error";
        for (size_t s = 0; s < sinks.size(); ++s) {
            std::optional<uint64_t> first;
            for (size_t i = 0; i < prepared.size(); ++i) {
                if (int(i) == referenceIndex || !prepared[i].ok())
                    continue;
                uint64_t id = prepared[i].diffs[s].idMismatches;
                if (first && id != *first)
                    metric = "id_mismatch_percent";
                first = id;
            }
        }
    }
    auto errorOf = [&](const PreparedVariant& p, size_t s) {
        return metric == "id_mismatch_percent" ? p.diffs[s].idMismatchPercent()
                                               : p.diffs[s].colorMeanError;
    };
    for (auto& p : prepared) {
        p.pareto.assign(sinks.size(), false);
        if (!p.ok())
            continue;
        // q dominates p when it is no slower (faster, or no measurable difference: the
        // intervals overlap) and no worse, and better in one of the two.
        for (size_t s = 0; s < sinks.size(); ++s) {
            bool front = true;
            for (auto& q : prepared) {
                if (&q == &p || !q.ok())
                    continue;
                if (dominates(q.time, errorOf(q, s), p.time, errorOf(p, s)))
                    front = false;
            }
            p.pareto[s] = front;
        }
    }

    // compare.csv (one row per variant and sink) and compare.json.
    std::ostringstream csv;
    csv << "variant,label,sink,reference,status,total_ms_median,total_ms_min,total_ms_ci_low,"
           "total_ms_ci_high,runs,changed_ms_median,changed_ms_ci_low,changed_ms_ci_high,"
           "shared_ms,vs_reference,id_mismatch_pixels,"
           "id_mismatch_percent,color_diff_pixels,color_max_error,color_mean_error,psnr_db,"
           "depth_diff_pixels,depth_max_error,depth_mean_error,coverage_xor,coverage_delta,"
           "pareto,error\n";
    Json json = Json::object();
    json["graph"] = options.graph;
    json["repeat"] = options.repeat;
    json["threads"] = options.threads;
    json["reference"] = reference.variant.label;
    json["reference_variant"] = reference.number;
    json["metric"] = metric;
    json["thresholds"] = {{"color_levels", thresholds.colorLevels},
                          {"depth", thresholds.depth},
                          {"legend",
                           "diff/N-LABEL-{color,depth,id}.png: the reference dimmed, in red the "
                           "pixels whose 8-bit colour differs by more than color_levels in a "
                           "channel, whose depth (covered in both) differs by more than depth, "
                           "or whose primitive id differs"}};
    json["sinks"] = sinks;
    if (st.ranks > 0)
        json["mpi"] = {{"ranks", st.ranks}, {"assignment", st.assignment}};
    if (st.ranks > 0) {
        Json order = Json::array(); // by variant number, as the rows give it
        for (size_t i : st.handOut)
            order.push_back(prepared[i].number);
        json["mpi"]["order"] = order;
    }
    Json list = Json::array();
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        const bool isRef = int(i) == referenceIndex;
        const std::string status = p.ok() ? "ok" : "failed";
        for (size_t s = 0; s < std::max<size_t>(1, sinks.size()); ++s) {
            csv << p.number << "," << csvField(p.variant.label) << ","
                << csvField(s < sinks.size() ? sinks[s] : "") << "," << isRef << "," << status;
            if (p.ok() && s >= p.diffs.size()) { // the reference failed: nothing to compare with
                csv << "," << number(p.time.median) << "," << number(p.time.min) << ","
                    << number(p.time.lo) << "," << number(p.time.hi) << "," << p.time.runs
                    << std::string(18, ',') // 17 empty columns, then error
                    << csvField("not compared: the reference failed");
            } else if (p.ok()) {
                const FramebufferDiff& d = p.diffs[s];
                csv << "," << number(p.time.median) << "," << number(p.time.min) << ","
                    << number(p.time.lo) << "," << number(p.time.hi) << "," << p.time.runs << ","
                    << number(p.changedTime.median) << "," << number(p.changedTime.lo) << ","
                    << number(p.changedTime.hi) << "," << number(p.sharedMs) << ","
                    << csvField(isRef ? "reference" : timeOrderName(p.vsReference)) << ","
                    << d.idMismatches << "," << number(d.idMismatchPercent()) << ","
                    << d.colorDiffPixels << "," << number(d.colorMaxError) << ","
                    << number(d.colorMeanError) << "," << number(d.psnr) << "," << d.depthDiffPixels
                    << "," << number(d.depthMaxError) << "," << number(d.depthMeanError) << ","
                    << d.coverageXor << "," << d.coverageDelta << "," << p.pareto[s] << ",";
            } else {
                csv << std::string(23, ',') << csvField(p.error); // 22 empty columns, error
            }
            csv << "\n";
        }
        Json entry = {{"variant", p.number},      {"label", p.variant.label},
                      {"swaps", p.variant.swaps}, {"sets", p.variant.sets},
                      {"reference", isRef},       {"status", status}};
        if (st.ranks > 0)
            entry["rank"] = st.measuredOn[i]; // the rank that ran and timed it
        if (!p.ok()) {
            entry["error"] = p.error;
            list.push_back(entry);
            continue;
        }
        entry["total_ms_median"] = p.time.median;
        entry["total_ms_min"] = p.time.min;
        entry["timing"] = {
            {"runs", p.time.runs},
            {"total_ms", {{"median", p.time.median},
                          {"ci_low", p.time.lo},
                          {"ci_high", p.time.hi},
                          {"confidence", p.time.confidence}}},
            {"changed_ms", {{"median", p.changedTime.median},
                            {"ci_low", p.changedTime.lo},
                            {"ci_high", p.changedTime.hi}}},
            {"changed_nodes", p.changed},
            {"shared_ms", p.sharedMs},
            {"vs_reference", isRef ? "reference" : timeOrderName(p.vsReference)}};
        Json perSink = Json::object();
        for (size_t s = 0; s < sinks.size(); ++s) {
            const auto& d = p.diffs[s];
            perSink[sinks[s]] = {{"pixels", d.pixels},
                                 {"id_mismatch_pixels", d.idMismatches},
                                 {"id_mismatch_percent", d.idMismatchPercent()},
                                 {"color_diff_pixels", d.colorDiffPixels},
                                 {"color_max_error", d.colorMaxError},
                                 {"color_mean_error", d.colorMeanError},
                                 {"psnr_db", std::isinf(d.psnr) ? Json("inf") : Json(d.psnr)},
                                 {"depth_diff_pixels", d.depthDiffPixels},
                                 {"depth_max_error", d.depthMaxError},
                                 {"depth_mean_error", d.depthMeanError},
                                 {"coverage_xor", d.coverageXor},
                                 {"coverage_delta", d.coverageDelta},
                                 {"pareto", bool(p.pareto[s])}};
        }
        entry["sinks"] = perSink;
        Json nodes = Json::object();
        for (auto& run : p.result.nodes) {
            if (!run.ran)
                continue;
            nodes[run.id] = {{"type", run.type},
                             {"ms_median", median(run.ms)},
                             {"ms_min", *std::min_element(run.ms.begin(), run.ms.end())},
                             {"shared", run.cached},
                             {"counters", run.counters}};
            if (!run.shortcut.empty())
                nodes[run.id]["shortcut"] = run.shortcut;
        }
        entry["nodes"] = nodes;
        list.push_back(entry);
    }
    json["variants"] = list;
    writeFileChecked(staging.path() / "compare.csv", csv.str());
    // File names need not be UTF-8: invalid bytes are replaced rather than thrown on.
    writeFileChecked(staging.path() / "compare.json",
                     json.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");

    std::vector<TradeoffPoint> points;
    for (size_t i = 0; i < prepared.size(); ++i)
        for (size_t s = 0; s < sinks.size() && prepared[i].ok(); ++s)
            points.push_back(
                {prepared[i].variant.label + (sinks.size() > 1 ? " [" + sinks[s] + "]" : ""),
                 prepared[i].time.median, errorOf(prepared[i], s), bool(prepared[i].pareto[s]),
                 int(i) == referenceIndex, prepared[i].time.lo, prepared[i].time.hi,
                 prepared[i].changedTime.median, prepared[i].sharedMs});
    std::string why;
    bool plotted =
        !points.empty() &&
        writeTradeoffPlot(points, base.name + ": error against time",
                          metric == "id_mismatch_percent" ? "primitive-id mismatches (% of pixels)"
                                                          : "mean colour error per channel",
                          staging.path() / "tradeoff.png", &why);
    if (options.report)
        writeCompareReport(staging.path(), json, options.commandLine);
    staging.commit();

    // The table on stdout: one row per variant and sink.
    int width = 12;
    for (auto& p : prepared)
        width = std::max(width, int(p.variant.label.size()) + 9);
    width = std::min(width, 90);
    out << std::left << std::setw(4) << "#" << std::setw(width) << "variant"
        << (sinks.size() > 1 ? "sink        " : "") << std::right << std::setw(11) << "ms"
        << std::setw(8) << "±%" << std::setw(6) << "runs" << std::setw(12) << "id mism %"
        << std::setw(12) << "colour err" << std::setw(10) << "PSNR" << std::setw(12)
        << "depth err"
        << "  vs reference\n";
    int exitCode = 0;
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        for (size_t s = 0; s < std::max<size_t>(1, sinks.size()); ++s) {
            std::string label = p.variant.label + (int(i) == referenceIndex ? " (ref)" : "") +
                                (p.ok() && s < p.pareto.size() && p.pareto[s] ? " *" : "");
            out << std::left << std::setw(4) << p.number << std::setw(width)
                << label.substr(0, size_t(width) - 1);
            if (sinks.size() > 1)
                out << std::setw(12) << sinks[s].substr(0, 11);
            if (!p.ok()) {
                out << "failed: " << p.error.substr(0, p.error.find('\n')) << "\n";
                break;
            }
            if (sinks.empty()) { // the reference failed: nothing to compare with
                out << "not compared: the reference failed\n";
                break;
            }
            const FramebufferDiff& d = p.diffs[s];
            out << std::right << std::fixed << std::setprecision(2) << std::setw(11)
                << p.time.median << std::setprecision(1) << std::setw(8)
                << p.time.relativeHalfWidth() * 100.0 << std::setw(6) << p.time.runs
                << std::setprecision(3) << std::setw(12)
                << d.idMismatchPercent() << std::setprecision(5) << std::setw(12)
                << d.colorMeanError << std::setprecision(1) << std::setw(10)
                << (std::isinf(d.psnr) ? std::string("inf") : number(d.psnr, 4)) << std::scientific
                << std::setprecision(2) << std::setw(12) << d.depthMaxError << std::defaultfloat
                << "  " << (int(i) == referenceIndex ? "-" : timeOrderName(p.vsReference))
                << "\n";
        }
        if (!p.ok())
            exitCode = std::max(exitCode, p.exitCode);
    }
    out << "ms: the median of the timed rounds, ± half its 95 % interval (order statistics); "
           "* on the Pareto front (no faster variant with no more error: intervals that overlap "
           "are no measurable difference). Wrote " << outDir.string()
        << "/ (compare.csv, compare.json, diff/, variants/" << (plotted ? ", tradeoff.png" : "")
        << (options.report ? ", report.html" : "") << ")\n";
    if (budget) {
        // Every sink must meet the budget; the fastest by median wins, the next is shown with
        // whether the two differ measurably.
        const std::string metricName = budget->metric.empty() ? metric : budget->metric;
        std::vector<const PreparedVariant*> meeting;
        for (auto& p : prepared) {
            if (!p.ok() || sinks.empty())
                continue;
            bool all = true;
            for (size_t s = 0; s < sinks.size(); ++s)
                all = all && meets(metricValue(p.diffs[s], metricName), *budget);
            if (all)
                meeting.push_back(&p);
        }
        std::stable_sort(meeting.begin(), meeting.end(),
                         [](const PreparedVariant* a, const PreparedVariant* b) {
                             return a->time.median < b->time.median;
                         });
        const std::string shown =
            budget->metric.empty() ? metricName + budget->text : budget->text;
        auto describeVariant = [](const PreparedVariant& p) {
            return std::to_string(p.number) + " " + p.variant.label + ", " + p.time.str() +
                   " (" + std::to_string(p.time.runs) + " runs)";
        };
        if (meeting.empty()) {
            out << "pick " << shown << ": no variant meets it\n";
        } else {
            out << "pick " << shown << ": " << describeVariant(*meeting[0]);
            if (meeting.size() > 1)
                out << "; next best: " << describeVariant(*meeting[1]) << ", "
                    << (compareTimes(meeting[0]->time, meeting[1]->time) == TimeOrder::Faster
                            ? "measurably slower"
                            : "no measurable difference");
            out << "\n";
        }
    }
    if (!plotted && !points.empty())
        std::cerr << "note: tradeoff.png not written: " << why << "\n";
    for (auto& p : prepared)
        if (!p.ok())
            std::cerr << "error: variant " << p.number << " \"" << p.variant.label
                      << "\" failed: " << p.error << "\n";
    return exitCode;
}

} // namespace rf::cli
