#include "apps/Compare.h"

#include "apps/TradeoffPlot.h"
#include "core/compare/FramebufferDiff.h"
#include "core/io/Png.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace rf::cli {

std::vector<std::string> splitTopLevel(const std::string& text) {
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
        } else if (c == ',' && depth == 0) {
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
    const bool haveRaycast = registry.find("visibility.raycast") != nullptr;
    for (auto& node : graph.nodes) {
        std::string type = node.type;
        if (type == "clip.none" || type == "clip.guardband") {
            type = "clip.homogeneous";
            exact.swaps.push_back(node.id + "=" + type);
        } else if (type.rfind("visibility.", 0) == 0 && haveRaycast) {
            type = "visibility.raycast";
            if (node.type != type)
                exact.swaps.push_back(node.id + "=" + type);
        }
        const NodeDecl* decl = registry.find(type);
        if (!decl)
            continue;
        if (decl->findParam("precision"))
            exact.sets.push_back(node.id + ".precision=float64");
        if (type == "shade.lighting")
            exact.sets.push_back(node.id + ".shading=phong");
        if (type == "visibility.zbuffer") {
            exact.sets.push_back(node.id + ".depth_format=float32");
            exact.sets.push_back(node.id + ".subpixel_bits=16");
            exact.sets.push_back(node.id + ".perspective_correct=true");
        }
    }
    return exact;
}

namespace {

struct PreparedVariant {
    Variant variant;
    Graph graph;
    Plan plan;
    RunResult result;
    std::vector<std::string> sinks;    ///< sink ids fed by a framebuffer, in file order
    std::vector<FramebufferDiff> diffs; ///< against the reference, per sink
    double minMs = 0;
    bool pareto = false;
};

PreparedVariant prepareVariant(const Graph& base, const Registry& registry, const Variant& v,
                               std::vector<Diagnostic>& diagnostics) {
    PreparedVariant p{v, base, {}, {}, {}, {}, 0, false};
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

const Framebuffer* sinkFramebuffer(const PreparedVariant& p, const std::string& sink) {
    for (auto& link : p.graph.links)
        if (link.to.node == sink) {
            auto it = p.result.values.find(link.from.str());
            if (it != p.result.values.end())
                return dynamic_cast<const Framebuffer*>(it->second.get());
        }
    return nullptr;
}

std::string fileSafe(const std::string& label) {
    std::string s;
    for (char c : label)
        s += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
    return s.substr(0, 80);
}

std::string number(double v, int precision = 6) {
    if (std::isinf(v))
        return "inf";
    std::ostringstream s;
    s << std::setprecision(precision) << v;
    return s.str();
}

} // namespace

int compareCommand(const CompareOptions& options, std::ostream& out) {
    Registry registry;
    loadPlugins(registry, options.plugins);
    std::vector<Diagnostic> diagnostics;
    Graph base = loadGraph(options.graph, diagnostics);
    validateGraph(base, registry, diagnostics);
    throwIfAny(diagnostics);

    std::vector<Variant> variants = expandVariants(options.swaps, options.sets, diagnostics);
    throwIfAny(diagnostics);
    // The reference: the derived exact variant, or one of the variants by number or label.
    int referenceIndex = -1;
    if (options.reference == "exact") {
        variants.insert(variants.begin(), exactVariant(base, registry));
        referenceIndex = 0;
    } else {
        for (size_t i = 0; i < variants.size(); ++i)
            if (variants[i].label == options.reference ||
                std::to_string(i + 1) == options.reference)
                referenceIndex = int(i);
        if (referenceIndex < 0) {
            std::string labels;
            for (size_t i = 0; i < variants.size(); ++i)
                labels += "\n  " + std::to_string(i + 1) + ": " + variants[i].label;
            throw InputError("--reference " + options.reference +
                             ": error: no such variant; use \"exact\" or one of:" + labels);
        }
    }

    // Every variant is validated before anything runs.
    std::vector<PreparedVariant> prepared;
    for (auto& v : variants)
        prepared.push_back(prepareVariant(base, registry, v, diagnostics));
    throwIfAny(diagnostics);

    std::filesystem::path outDir = options.outDir.empty()
                                       ? std::filesystem::path("out") / (base.name + "-compare")
                                       : std::filesystem::path(options.outDir);
    StagingDir staging(outDir);
    const bool progress = ::isatty(2);
    ValueCache cache; // stages upstream of what a variant changes run once for all
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        if (progress)
            std::cerr << "\r[" << i + 1 << "/" << prepared.size() << "] " << p.variant.label
                      << "\033[K" << std::flush;
        ExecOptions exec;
        exec.threads = options.threads;
        exec.repeat = options.repeat;
        exec.cache = &cache;
        exec.outputDir = staging.path() / "variants" /
                         (std::to_string(i + 1) + "-" + fileSafe(p.variant.label));
        std::filesystem::create_directories(exec.outputDir);
        p.result = executeGraph(p.graph, registry, p.plan, exec);
        for (auto& run : p.result.nodes)
            if (!run.ms.empty())
                p.minMs += *std::min_element(run.ms.begin(), run.ms.end());
        for (auto& node : p.graph.nodes) {
            const NodeDecl* decl = registry.find(node.type);
            if (decl && decl->sink && sinkFramebuffer(p, node.id))
                p.sinks.push_back(node.id);
        }
    }
    if (progress)
        std::cerr << "\r\033[K" << std::flush;

    const PreparedVariant& reference = prepared[size_t(referenceIndex)];
    if (reference.sinks.empty())
        throw InputError(options.graph + ": error: no sink of the graph receives a framebuffer; "
                         "compare measures framebuffers");
    std::filesystem::create_directories(staging.path() / "diff");
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        for (size_t s = 0; s < reference.sinks.size(); ++s) {
            const Framebuffer* ref = sinkFramebuffer(reference, reference.sinks[s]);
            const Framebuffer* var = sinkFramebuffer(p, reference.sinks[s]);
            if (!var)
                throw InputError("variant \"" + p.variant.label + "\": sink \"" +
                                 reference.sinks[s] + "\" receives no framebuffer");
            p.diffs.push_back(diffFramebuffers(*ref, *var));
            writePng(staging.path() / "diff" /
                         (std::to_string(i + 1) + "-" + fileSafe(p.variant.label) +
                          (reference.sinks.size() > 1 ? "-" + reference.sinks[s] : "") + ".png"),
                     diffImage(*ref, *var));
        }
    }

    // The plotted error: id mismatches when any variant has some, else mean colour error.
    auto idPercent = [](const PreparedVariant& p) {
        uint64_t mismatches = 0, pixels = 0;
        for (auto& d : p.diffs) {
            mismatches += d.idMismatches;
            pixels += d.pixels;
        }
        return pixels ? 100.0 * double(mismatches) / double(pixels) : 0.0;
    };
    auto colorMean = [](const PreparedVariant& p) {
        double sum = 0;
        for (auto& d : p.diffs)
            sum += d.colorMeanError;
        return p.diffs.empty() ? 0.0 : sum / double(p.diffs.size());
    };
    std::string metric = options.metric;
    if (metric == "auto") {
        // Id mismatches when they tell the variants apart, else the colour error.
        metric = "color_mean_error";
        std::optional<double> first;
        for (size_t i = 0; i < prepared.size(); ++i) {
            if (int(i) == referenceIndex)
                continue;
            double id = idPercent(prepared[i]);
            if (first && id != *first)
                metric = "id_mismatch_percent";
            first = id;
        }
    }
    auto errorOf = [&](const PreparedVariant& p) {
        return metric == "id_mismatch_percent" ? idPercent(p) : colorMean(p);
    };
    for (auto& p : prepared) {
        p.pareto = true;
        for (auto& q : prepared)
            if (&q != &p && q.result.totalMs <= p.result.totalMs && errorOf(q) <= errorOf(p) &&
                (q.result.totalMs < p.result.totalMs || errorOf(q) < errorOf(p)))
                p.pareto = false;
    }

    // compare.csv and compare.json.
    std::ofstream csv(staging.path() / "compare.csv");
    csv << "variant,label,reference,total_ms_median,total_ms_min,id_mismatch_pixels,"
           "id_mismatch_percent,color_max_error,color_mean_error,psnr_db,depth_max_error,"
           "depth_mean_error,coverage_xor,coverage_delta,pareto\n";
    Json json = Json::object();
    json["graph"] = options.graph;
    json["repeat"] = options.repeat;
    json["threads"] = options.threads;
    json["reference"] = reference.variant.label;
    json["metric"] = metric;
    Json list = Json::array();
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        FramebufferDiff sum;
        double psnrMin = std::numeric_limits<double>::infinity();
        for (auto& d : p.diffs) {
            sum.pixels += d.pixels;
            sum.idMismatches += d.idMismatches;
            sum.coverageXor += d.coverageXor;
            sum.coverageDelta += d.coverageDelta;
            sum.colorMaxError = std::max(sum.colorMaxError, d.colorMaxError);
            sum.depthMaxError = std::max(sum.depthMaxError, d.depthMaxError);
            psnrMin = std::min(psnrMin, d.psnr);
        }
        double depthMean = 0;
        for (auto& d : p.diffs)
            depthMean += d.depthMeanError / double(p.diffs.size());
        std::string label = p.variant.label;
        std::replace(label.begin(), label.end(), ',', ';');
        csv << i + 1 << ",\"" << label << "\"," << (int(i) == referenceIndex) << ","
            << number(p.result.totalMs) << "," << number(p.minMs) << "," << sum.idMismatches
            << "," << number(idPercent(p)) << "," << number(sum.colorMaxError) << ","
            << number(colorMean(p)) << "," << number(psnrMin) << "," << number(sum.depthMaxError)
            << "," << number(depthMean) << "," << sum.coverageXor << "," << sum.coverageDelta
            << "," << p.pareto << "\n";
        Json entry = {{"variant", i + 1},
                      {"label", p.variant.label},
                      {"swaps", p.variant.swaps},
                      {"sets", p.variant.sets},
                      {"reference", int(i) == referenceIndex},
                      {"total_ms_median", p.result.totalMs},
                      {"total_ms_min", p.minMs},
                      {"pareto", p.pareto}};
        Json perSink = Json::object();
        for (size_t s = 0; s < p.diffs.size(); ++s) {
            const auto& d = p.diffs[s];
            perSink[reference.sinks[s]] = {
                {"pixels", d.pixels},
                {"id_mismatch_pixels", d.idMismatches},
                {"id_mismatch_percent", d.idMismatchPercent()},
                {"color_max_error", d.colorMaxError},
                {"color_mean_error", d.colorMeanError},
                {"psnr_db", std::isinf(d.psnr) ? Json("inf") : Json(d.psnr)},
                {"depth_max_error", d.depthMaxError},
                {"depth_mean_error", d.depthMeanError},
                {"coverage_xor", d.coverageXor},
                {"coverage_delta", d.coverageDelta}};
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
        }
        entry["nodes"] = nodes;
        list.push_back(entry);
    }
    json["variants"] = list;
    std::ofstream(staging.path() / "compare.json")
        << json.dump(2, ' ', false, Json::error_handler_t::replace) << "\n"; // file names need not be UTF-8

    std::vector<TradeoffPoint> points;
    for (size_t i = 0; i < prepared.size(); ++i)
        points.push_back({prepared[i].variant.label, prepared[i].result.totalMs,
                          errorOf(prepared[i]), prepared[i].pareto, int(i) == referenceIndex});
    std::string why;
    bool plotted = writeTradeoffPlot(
        points, base.name + ": error against time",
        metric == "id_mismatch_percent" ? "primitive-id mismatches (% of pixels)"
                                        : "mean colour error per channel",
        staging.path() / "tradeoff.png", &why);
    staging.commit();

    // The table on stdout.
    int width = 12;
    for (auto& p : prepared)
        width = std::max(width, int(p.variant.label.size()) + 9);
    width = std::min(width, 90);
    out << std::left << std::setw(4) << "#" << std::setw(width) << "variant" << std::right
        << std::setw(11) << "ms" << std::setw(12) << "id mism %" << std::setw(12) << "colour err"
        << std::setw(10) << "PSNR" << std::setw(12) << "depth err" << "\n";
    for (size_t i = 0; i < prepared.size(); ++i) {
        auto& p = prepared[i];
        double psnr = std::numeric_limits<double>::infinity(), depthMax = 0;
        for (auto& d : p.diffs) {
            psnr = std::min(psnr, d.psnr);
            depthMax = std::max(depthMax, d.depthMaxError);
        }
        std::string label = p.variant.label + (int(i) == referenceIndex ? " (ref)" : "") +
                            (p.pareto ? " *" : "");
        out << std::left << std::setw(4) << i + 1 << std::setw(width)
            << label.substr(0, size_t(width) - 1)
            << std::right << std::fixed << std::setprecision(2) << std::setw(11)
            << p.result.totalMs << std::setprecision(3) << std::setw(12) << idPercent(p)
            << std::setprecision(5) << std::setw(12) << colorMean(p) << std::setprecision(1)
            << std::setw(10) << (std::isinf(psnr) ? std::string("inf") : number(psnr, 4))
            << std::scientific << std::setprecision(2) << std::setw(12) << depthMax
            << std::defaultfloat << "\n";
    }
    out << "* on the Pareto front. Wrote " << outDir.string()
        << "/ (compare.csv, compare.json, diff/, variants/" << (plotted ? ", tradeoff.png" : "")
        << ")\n";
    if (!plotted)
        std::cerr << "note: tradeoff.png not written: " << why << "\n";
    return 0;
}

} // namespace rf::cli
