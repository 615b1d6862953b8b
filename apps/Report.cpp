#include "apps/Report.h"

#include "core/io/Png.h"
#include "core/io/TextFile.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace rf::cli {

std::string base64(std::string_view bytes) {
    static constexpr char digits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 |
                           uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
        out += digits[v >> 18];
        out += digits[(v >> 12) & 63];
        out += digits[(v >> 6) & 63];
        out += digits[v & 63];
    }
    if (i + 1 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        out += digits[v >> 18];
        out += digits[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += digits[v >> 18];
        out += digits[(v >> 12) & 63];
        out += digits[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

std::string htmlEscape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        case '\'': out += "&#39;"; break;
        default: out += c;
        }
    }
    return out;
}

std::string commandLineText(int argc, const char* const* argv) {
    std::string line;
    for (int i = 0; i < argc; ++i) {
        std::string word = argv[i];
        const bool plain = !word.empty() &&
                           word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                  "0123456789_-./=,:+@%") == std::string::npos;
        if (!plain) {
            std::string quoted = "'";
            for (char c : word)
                quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
            word = quoted + "'";
        }
        line += (i ? " " : "") + word;
    }
    return line;
}

namespace {

namespace fs = std::filesystem;

std::string fixed(double v, int digits = 2) {
    if (!std::isfinite(v))
        return std::isnan(v) ? "–" : (v > 0 ? "inf" : "-inf");
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

std::string general(double v, int digits = 4) {
    if (!std::isfinite(v))
        return std::isnan(v) ? "–" : (v > 0 ? "inf" : "-inf");
    std::ostringstream s;
    s << std::setprecision(digits) << v;
    return s.str();
}

double number(const Json& j, const char* key, double fallback = 0) {
    if (!j.is_object() || !j.contains(key))
        return fallback;
    const Json& v = j.at(key);
    if (v.is_number())
        return v.get<double>();
    if (v.is_string() && v.get<std::string>() == "inf")
        return std::numeric_limits<double>::infinity();
    return fallback;
}

std::string readBytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// A box-filtered copy of `image` at most `maxWidth` wide (the image itself when narrower).
Image thumbnail(const Image& image, int maxWidth) {
    if (image.width <= maxWidth)
        return image;
    const int factor = (image.width + maxWidth - 1) / maxWidth;
    Image out;
    out.width = image.width / factor;
    out.height = std::max(1, image.height / factor);
    out.rgba.assign(size_t(out.width) * size_t(out.height) * 4, 0);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < 4; ++c) {
                int sum = 0, n = 0;
                for (int dy = 0; dy < factor; ++dy)
                    for (int dx = 0; dx < factor; ++dx) {
                        const int sx = x * factor + dx, sy = y * factor + dy;
                        if (sx >= image.width || sy >= image.height)
                            continue;
                        sum += image.rgba[(size_t(sy) * size_t(image.width) + size_t(sx)) * 4 +
                                          size_t(c)];
                        ++n;
                    }
                out.rgba[(size_t(y) * size_t(out.width) + size_t(x)) * 4 + size_t(c)] =
                    uint8_t(n ? (sum + n / 2) / n : 0);
            }
    return out;
}

/// The images a page embeds, within kReportImageBudget: a thumbnail that opens the full
/// image on click; past the budget, the thumbnail alone, then nothing (each noted).
class ImageEmbedder {
public:
    std::string figure(const fs::path& file, const std::string& caption) {
        std::string body;
        std::error_code ec;
        if (!fs::exists(file, ec)) {
            body = "<div class=\"missing\">no image</div>";
        } else {
            const std::string bytes = readBytes(file);
            Image image;
            try {
                image = readPng(file);
            } catch (const std::exception&) {
                body = "<div class=\"missing\">unreadable PNG</div>";
            }
            if (body.empty()) {
                const std::string thumb =
                    image.width > 320 ? encodePng(thumbnail(image, 320)) : bytes;
                const size_t thumbSize = thumb.size() * 4 / 3 + 64;
                const size_t fullSize = image.width > 320 ? bytes.size() * 4 / 3 + 64 : 0;
                const std::string dims =
                    std::to_string(image.width) + "×" + std::to_string(image.height);
                if (used_ + thumbSize + fullSize <= kReportImageBudget) {
                    used_ += thumbSize + fullSize;
                    const std::string thumbImg = "<img class=\"thumb\" alt=\"" +
                                                 htmlEscape(caption) +
                                                 "\" src=\"data:image/png;base64," +
                                                 base64(thumb) + "\">";
                    if (fullSize == 0)
                        body = thumbImg;
                    else
                        body = "<details><summary title=\"click for full size (" + dims +
                               ")\">" + thumbImg + "</summary><img class=\"full\" alt=\"" +
                               htmlEscape(caption) + " full size\" src=\"data:image/png;base64," +
                               base64(bytes) + "\"></details>";
                } else if (used_ + thumbSize <= kReportImageBudget) {
                    used_ += thumbSize;
                    ++leftOut_;
                    body = "<img class=\"thumb\" alt=\"" + htmlEscape(caption) +
                           "\" src=\"data:image/png;base64," + base64(thumb) +
                           "\"><div class=\"note\">full size left out (size cap)</div>";
                } else {
                    ++leftOut_;
                    body = "<div class=\"missing\">left out: the page's " +
                           std::to_string(kReportImageBudget >> 20) + " MB image cap</div>";
                }
                body += "<div class=\"dims\">" + dims + "</div>";
            }
        }
        return "<figure>" + body + "<figcaption>" + htmlEscape(caption) + "</figcaption></figure>";
    }
    /// A note for the page when images were left out ("" when none).
    std::string note() const {
        if (leftOut_ == 0)
            return "";
        return "<p class=\"warn\">" + std::to_string(leftOut_) +
               " image(s) shown smaller or left out: the page embeds at most " +
               std::to_string(kReportImageBudget >> 20) +
               " MB of images; the PNG files are in the folder.</p>";
    }

private:
    size_t used_ = 0;
    int leftOut_ = 0;
};

const char* kStyle = R"(
body{font:14px/1.4 system-ui,-apple-system,"Segoe UI",sans-serif;margin:24px;color:#222;background:#fafafa}
h1{font-size:22px;margin:0 0 4px}h2{font-size:17px;margin:28px 0 8px;border-bottom:1px solid #ccc}
code,pre{font-family:ui-monospace,Menlo,Consolas,monospace;font-size:12px}
pre.cmd{background:#eee;padding:8px;white-space:pre-wrap;word-break:break-all}
table{border-collapse:collapse;background:#fff}th,td{border:1px solid #ddd;padding:3px 6px;vertical-align:top;text-align:left}
th{background:#f0f0f0}table.sortable th{cursor:pointer}table.sortable th:hover{background:#e4e4ff}
td.num{text-align:right;font-variant-numeric:tabular-nums}td.bar{min-width:164px}
tr.pruned td{color:#888;background:#f4f4f4}tr.ref td{background:#eef6ff}
.small{font-size:12px;color:#555}.warn{color:#a40}.star{color:#c80}
figure{display:inline-block;margin:6px;vertical-align:top;text-align:center}
figcaption{font-size:12px;color:#444;max-width:320px;word-break:break-all}
img.thumb{max-width:320px;image-rendering:pixelated;border:1px solid #ccc}
img.full{max-width:100%;image-rendering:pixelated;border:1px solid #999;margin-top:4px}
summary{list-style:none;cursor:zoom-in}summary::-webkit-details-marker{display:none}
.dims,.note{font-size:11px;color:#777}.missing{width:160px;height:90px;line-height:90px;background:#eee;color:#999;font-size:12px}
.variant{background:#fff;border:1px solid #ddd;padding:8px;margin:10px 0}
svg text{font-family:system-ui,sans-serif}.wide{overflow-x:auto}td.small{max-width:300px;overflow-wrap:anywhere}
)";

const char* kSortScript = R"(<script>
document.querySelectorAll('table.sortable').forEach(function(t){
  t.querySelectorAll('th').forEach(function(th,i){th.addEventListener('click',function(){
    var b=t.tBodies[0],rows=Array.prototype.slice.call(b.rows),asc=th.dataset.asc!=='1';
    t.querySelectorAll('th').forEach(function(h){h.dataset.asc='';});th.dataset.asc=asc?'1':'0';
    function key(r){var c=r.cells[i];return c?(c.dataset.v!==undefined?c.dataset.v:c.textContent):'';}
    rows.sort(function(a,c){var x=key(a),y=key(c),nx=parseFloat(x),ny=parseFloat(y);
      var r=(!isNaN(nx)&&!isNaN(ny))?nx-ny:x.localeCompare(y);return asc?r:-r;});
    rows.forEach(function(r){b.appendChild(r);});});});});
</script>)";

std::string pageStart(const std::string& title) {
    return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
           htmlEscape(title) + "</title><style>" + kStyle + "</style></head><body>\n";
}

std::string commandSection(const std::string& commandLine) {
    if (commandLine.empty())
        return "";
    return "<h2>Command line</h2><pre class=\"cmd\">" + htmlEscape(commandLine) + "</pre>\n";
}

std::string svgText(double x, double y, const std::string& text, const std::string& attrs = "") {
    return "<text x=\"" + fixed(x, 1) + "\" y=\"" + fixed(y, 1) + "\" " + attrs + ">" +
           htmlEscape(text) + "</text>";
}

// ---- the run page ----

struct PortInfo {
    std::string name, type;
};

struct NodeInfo {
    std::string id, type;
    bool ran = false;
    std::string reason;
    double ms = 0, msMin = 0, msMax = 0;
    int runs = 0;
    bool cached = false;
    std::string shortcut;
    Json counters = Json::object();
    std::vector<std::string> notes;
    std::vector<std::pair<std::string, std::string>> changedParams; ///< name, value (default)
    std::vector<PortInfo> inputs, outputs;
    int depth = 0;
};

/// The graph as SVG; `fit`: scaled to the page's width (else drawn at its natural size).
std::string graphSvg(std::vector<NodeInfo>& nodes, const Graph* graph, bool fit) {
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < nodes.size(); ++i)
        index[nodes[i].id] = i;
    // Depth: 0 for a node nothing feeds, else one more than its deepest source.
    if (graph) {
        for (size_t pass = 0; pass < nodes.size(); ++pass) {
            bool changed = false;
            for (auto& link : graph->links) {
                auto from = index.find(link.from.node), to = index.find(link.to.node);
                if (from == index.end() || to == index.end())
                    continue;
                const int d = nodes[from->second].depth + 1;
                if (d > nodes[to->second].depth) {
                    nodes[to->second].depth = d;
                    changed = true;
                }
            }
            if (!changed)
                break;
        }
    } else {
        for (size_t i = 0; i < nodes.size(); ++i)
            nodes[i].depth = int(i);
    }
    const double boxW = 150, colGap = 36, rowGap = 16, portH = 14, headH = 34, margin = 12;
    std::map<int, double> columnY;
    std::vector<double> x(nodes.size()), y(nodes.size()), h(nodes.size());
    int maxDepth = 0;
    double height = 0;
    for (size_t i = 0; i < nodes.size(); ++i) {
        const auto& n = nodes[i];
        h[i] = headH + portH * double(n.inputs.size() + n.outputs.size()) + (n.ran ? 4 : 18);
        x[i] = margin + n.depth * (boxW + colGap);
        double& cy = columnY.try_emplace(n.depth, margin).first->second;
        y[i] = cy;
        cy += h[i] + rowGap;
        height = std::max(height, cy);
        maxDepth = std::max(maxDepth, n.depth);
    }
    const double width = margin * 2 + (maxDepth + 1) * boxW + maxDepth * colGap;
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"graph\" ";
    if (fit)
        s << "width=\"100%\" style=\"max-width:" << fixed(width, 0) << "px\"";
    else
        s << "width=\"" << fixed(width, 0) << "\" height=\"" << fixed(height, 0) << "\"";
    s << " viewBox=\"0 0 " << fixed(width, 0) << " " << fixed(height, 0) << "\">\n";
    // Inputs are listed first, then outputs, one row each.
    auto rowY = [&](size_t i, size_t row) { return y[i] + headH + portH * double(row) + portH * 0.5; };
    auto portY = [&](size_t i, bool output, const std::string& name) {
        const auto& ports = output ? nodes[i].outputs : nodes[i].inputs;
        for (size_t k = 0; k < ports.size(); ++k)
            if (ports[k].name == name)
                return rowY(i, (output ? nodes[i].inputs.size() : 0) + k);
        return y[i] + headH * 0.5;
    };
    if (graph)
        for (auto& link : graph->links) {
            auto from = index.find(link.from.node), to = index.find(link.to.node);
            if (from == index.end() || to == index.end())
                continue;
            const size_t a = from->second, b = to->second;
            const double x0 = x[a] + boxW, y0 = portY(a, true, link.from.port);
            const double x1 = x[b], y1 = portY(b, false, link.to.port);
            const bool live = nodes[a].ran && nodes[b].ran;
            s << "<path d=\"M" << fixed(x0, 1) << "," << fixed(y0, 1) << " C" << fixed(x0 + 24, 1)
              << "," << fixed(y0, 1) << " " << fixed(x1 - 24, 1) << "," << fixed(y1, 1) << " "
              << fixed(x1, 1) << "," << fixed(y1, 1) << "\" fill=\"none\" stroke=\""
              << (live ? "#57a" : "#bbb") << "\" stroke-width=\"1.5\""
              << (live ? "" : " stroke-dasharray=\"4 3\"") << "><title>"
              << htmlEscape(link.from.str() + " → " + link.to.str()) << "</title></path>\n";
        }
    for (size_t i = 0; i < nodes.size(); ++i) {
        const auto& n = nodes[i];
        s << "<g class=\"node\" data-node=\"" << htmlEscape(n.id) << "\"><title>"
          << htmlEscape(n.id + " (" + n.type + "): " + n.reason) << "</title>";
        s << "<rect x=\"" << fixed(x[i], 1) << "\" y=\"" << fixed(y[i], 1) << "\" width=\""
          << fixed(boxW, 0) << "\" height=\"" << fixed(h[i], 1) << "\" rx=\"5\" fill=\""
          << (n.ran ? "#fff" : "#eee") << "\" stroke=\"" << (n.ran ? "#357" : "#aaa")
          << "\"" << (n.ran ? "" : " stroke-dasharray=\"4 3\"") << "/>";
        const std::string ink = n.ran ? "#111" : "#999";
        s << svgText(x[i] + 8, y[i] + 15, n.id,
                     "font-size=\"13\" font-weight=\"bold\" fill=\"" + ink + "\"");
        s << svgText(x[i] + 8, y[i] + 28, n.type, "font-size=\"11\" fill=\"" +
                                                       (n.ran ? std::string("#357") : ink) + "\"");
        for (size_t k = 0; k < n.inputs.size(); ++k) {
            const double py = rowY(i, k);
            s << "<circle cx=\"" << fixed(x[i], 1) << "\" cy=\"" << fixed(py, 1)
              << "\" r=\"3\" fill=\"" << ink << "\"/>";
            s << svgText(x[i] + 6, py + 3.5, n.inputs[k].name + ": " + n.inputs[k].type,
                         "font-size=\"9.5\" fill=\"" + ink + "\"");
        }
        for (size_t k = 0; k < n.outputs.size(); ++k) {
            const double py = rowY(i, n.inputs.size() + k);
            s << "<circle cx=\"" << fixed(x[i] + boxW, 1) << "\" cy=\"" << fixed(py, 1)
              << "\" r=\"3\" fill=\"" << ink << "\"/>";
            s << svgText(x[i] + boxW - 6, py + 3.5, n.outputs[k].name + ": " + n.outputs[k].type,
                         "font-size=\"9.5\" text-anchor=\"end\" fill=\"" + ink + "\"");
        }
        if (!n.ran) {
            std::string why = "pruned: " + n.reason;
            if (why.size() > 28)
                why = why.substr(0, 26) + "…";
            s << svgText(x[i] + 8, y[i] + h[i] - 6, why,
                         "font-size=\"9.5\" font-style=\"italic\" fill=\"#a40\"");
        }
        s << "</g>\n";
    }
    s << "</svg>\n";
    return s.str();
}

/// A time bar: the median as a bar, min..max as a whisker when there were several runs.
std::string timeBar(const NodeInfo& n, double scaleMs) {
    const double w = 160, hgt = 14;
    auto px = [&](double ms) { return scaleMs > 0 ? std::min(w, ms / scaleMs * w) : 0.0; };
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w + 2 << "\" height=\"" << hgt
      << "\"><rect x=\"0\" y=\"2\" width=\"" << fixed(std::max(0.5, px(n.ms)), 1)
      << "\" height=\"" << hgt - 4 << "\" fill=\"#6a9fd4\"/>";
    if (n.runs > 1) {
        const double a = px(n.msMin), b = px(n.msMax), m = hgt / 2;
        s << "<path d=\"M" << fixed(a, 1) << "," << m << " H" << fixed(b, 1) << " M"
          << fixed(a, 1) << ",3 V" << hgt - 3 << " M" << fixed(b, 1) << ",3 V" << hgt - 3
          << "\" stroke=\"#124\" stroke-width=\"1.2\" fill=\"none\"/>";
    }
    s << "</svg>";
    return s.str();
}

/// A JSON value as text, cut to 60 characters.
std::string shortJson(const Json& value) {
    std::string text = value.dump();
    return text.size() > 60 ? text.substr(0, 57) + "…" : text;
}

std::vector<fs::path> pngsIn(const fs::path& dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return files;
    for (auto& entry : fs::directory_iterator(dir, ec))
        if (entry.is_regular_file() && entry.path().extension() == ".png")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

} // namespace

void writeRunReport(const fs::path& dir, const Json& stats, const Graph* graph,
                    const Registry* registry, const RunResult* result,
                    const std::string& commandLine) {
    std::vector<NodeInfo> nodes;
    const Json& statNodes = stats.contains("nodes") ? stats.at("nodes") : Json::object();
    std::map<std::string, PortType> resolved;
    if (graph && registry)
        resolved = resolveOutputTypes(*graph, *registry);
    auto addNode = [&](const std::string& id, const Json& j) {
        NodeInfo n;
        n.id = id;
        n.type = j.value("type", "");
        n.ran = j.value("ran", false);
        n.reason = n.ran ? j.value("why", "") : j.value("pruned", "");
        n.ms = number(j, "ms");
        n.msMin = number(j, "ms_min", n.ms);
        n.msMax = n.ms;
        n.runs = int(number(j, "runs"));
        n.cached = j.value("cached", false);
        n.shortcut = j.value("shortcut", "");
        if (j.contains("counters"))
            n.counters = j.at("counters");
        if (j.contains("notes"))
            for (auto& note : j.at("notes"))
                n.notes.push_back(note.get<std::string>());
        if (result)
            for (auto& run : result->nodes)
                if (run.id == id && !run.ms.empty()) {
                    n.msMin = *std::min_element(run.ms.begin(), run.ms.end());
                    n.msMax = *std::max_element(run.ms.begin(), run.ms.end());
                }
        if (graph && registry) {
            const int at = graph->findNode(id);
            const NodeDecl* decl = registry->find(n.type);
            if (at >= 0 && decl) {
                const GraphNode& node = graph->nodes[size_t(at)];
                const Json params = effectiveParams(node, *decl);
                for (auto& p : decl->params)
                    if (params.contains(p.name) && params.at(p.name) != p.defaultValue)
                        n.changedParams.emplace_back(p.name, shortJson(params.at(p.name)) +
                                                                 " (default " +
                                                                 shortJson(p.defaultValue) + ")");
                for (auto& p : decl->inputs)
                    n.inputs.push_back({p.name, p.type.str()});
                for (auto& p : decl->outputs) {
                    auto r = resolved.find(id + "." + p.name);
                    n.outputs.push_back(
                        {p.name, r != resolved.end() ? r->second.str() : p.type.str()});
                }
            }
        }
        nodes.push_back(std::move(n));
    };
    // Pipeline order: the nodes that ran, in the order they ran, then the others in file order.
    std::set<std::string> seen;
    if (stats.contains("order"))
        for (auto& id : stats.at("order"))
            if (statNodes.contains(id.get<std::string>()) && seen.insert(id.get<std::string>()).second)
                addNode(id.get<std::string>(), statNodes.at(id.get<std::string>()));
    for (auto& [id, j] : statNodes.items())
        if (seen.insert(id).second)
            addNode(id, j);

    const std::string graphFile = stats.value("graph", "");
    std::ostringstream html;
    html << pageStart("RasterFlow run: " + graphFile);
    html << "<h1>RasterFlow run: <code>" << htmlEscape(graphFile) << "</code></h1>\n";
    int ran = 0;
    for (auto& n : nodes)
        ran += n.ran;
    html << "<p class=\"small\">" << nodes.size() << " nodes, " << ran << " ran, "
         << nodes.size() - size_t(ran) << " pruned; total " << fixed(number(stats, "total_ms"))
         << " ms (sum of node medians), wall " << fixed(number(stats, "wall_ms")) << " ms, "
         << int(number(stats, "threads", 1)) << " thread(s)</p>\n";
    html << commandSection(commandLine);
    html << "<h2>Graph</h2>\n";
    if (!graph)
        html << "<p class=\"warn\">the graph file could not be loaded again: nodes drawn in run "
                "order, without links</p>\n";
    html << "<p class=\"small\">columns by depth in the graph; grey dashed boxes do not run (the "
            "planner's reason under each)</p>\n";
    html << graphSvg(nodes, graph, true)
         << "<details><summary class=\"small\">▸ the graph at full size</summary>"
            "<div style=\"overflow-x:auto\">"
         << graphSvg(nodes, graph, false) << "</div></details>\n";

    double maxMs = 0;
    for (auto& n : nodes)
        maxMs = std::max(maxMs, n.ms); // whiskers past the slowest median are cut
    html << "<h2>Nodes</h2>\n<div class=\"wide\"><table class=\"sortable\"><thead><tr><th>#</th><th>node</th>"
            "<th>type</th><th>status</th><th>ms (median)</th><th>time</th><th>runs</th>"
            "<th>counters</th><th>params not at their default</th><th>notes</th></tr></thead>"
            "<tbody>\n";
    for (size_t i = 0; i < nodes.size(); ++i) {
        const auto& n = nodes[i];
        html << "<tr class=\"" << (n.ran ? "ran" : "pruned") << "\"><td class=\"num\">" << i + 1
             << "</td><td><code>" << htmlEscape(n.id) << "</code></td><td>" << htmlEscape(n.type)
             << "</td><td>"
             << (n.ran ? "ran" + std::string(n.cached ? " (cached)" : "") : "pruned") << ": "
             << htmlEscape(n.reason)
             << (n.shortcut.empty() ? "" : "<br><i>shortcut: " + htmlEscape(n.shortcut) + "</i>")
             << "</td>";
        if (n.ran) {
            html << "<td class=\"num\" data-v=\"" << n.ms << "\">" << fixed(n.ms, 3);
            if (n.runs > 1)
                html << "<div class=\"small\">" << fixed(n.msMin, 3) << " – " << fixed(n.msMax, 3)
                     << "</div>";
            html << "</td><td class=\"bar\" data-v=\"" << n.ms << "\">" << timeBar(n, maxMs) << "</td><td class=\"num\">"
                 << n.runs << "</td>";
        } else {
            html << "<td data-v=\"-1\">–</td><td data-v=\"-1\"></td><td></td>";
        }
        html << "<td class=\"small\">";
        for (auto& [name, value] : n.counters.items())
            html << htmlEscape(name) << " = "
                 << htmlEscape(value.is_number() ? general(value.get<double>(), 6) : value.dump())
                 << "<br>";
        html << "</td><td class=\"small\">";
        for (auto& [name, value] : n.changedParams)
            html << "<code>" << htmlEscape(name) << "</code> = " << htmlEscape(value) << "<br>";
        html << "</td><td class=\"small\">";
        for (auto& note : n.notes)
            html << htmlEscape(note) << "<br>";
        html << "</td></tr>\n";
    }
    html << "</tbody></table></div>\n";
    if (nodes.size() && nodes.front().runs > 1)
        html << "<p class=\"small\">bar: the median; whisker: min – max over the runs</p>\n";

    ImageEmbedder images;
    std::ostringstream pictures;
    // A sequence (run --sweep): one row per frame, its value, time and pictures.
    std::set<std::string> frameFiles;
    if (stats.contains("sweep") && stats.at("sweep").contains("frames")) {
        const Json& sweep = stats.at("sweep");
        const Json& frames = sweep.at("frames");
        double slowest = 0;
        for (auto& f : frames)
            slowest = std::max(slowest, number(f, "total_ms"));
        pictures << "<h2>Sweep of <code>" << htmlEscape(sweep.value("param", ""))
                 << "</code>: " << frames.size()
                 << " frames</h2>\n<p class=\"small\">the table above is the "
                 << "last frame's; each frame computes again only the stages the param "
                    "changes (reused: the stages taken from the frames before)</p>\n"
                 << "<div class=\"wide\"><table class=\"sortable\"><thead><tr><th>#</th>"
                    "<th>value</th><th>ms</th><th>time</th><th>reused</th><th>images</th></tr>"
                    "</thead><tbody>\n";
        for (size_t k = 0; k < frames.size(); ++k) {
            const Json& f = frames[k];
            const double ms = number(f, "total_ms");
            pictures << "<tr><td class=\"num\">" << k << "</td><td><code>"
                     << htmlEscape(shortJson(f.value("value", Json()))) << "</code></td>"
                     << "<td class=\"num\" data-v=\"" << ms << "\">" << fixed(ms, 3)
                     << "</td><td class=\"bar\" data-v=\"" << ms << "\"><svg width=\"160\" "
                     << "height=\"12\"><rect x=\"0\" y=\"1\" height=\"10\" width=\""
                     << (slowest > 0 ? 160.0 * ms / slowest : 0.0)
                     << "\" fill=\"#4a7bd0\"/></svg></td><td class=\"small\">";
            if (f.contains("reused"))
                for (auto& id : f.at("reused"))
                    pictures << htmlEscape(id.get<std::string>()) << " ";
            pictures << "</td><td>";
            if (f.contains("files"))
                for (auto& file : f.at("files")) {
                    const std::string name = file.get<std::string>();
                    frameFiles.insert(name);
                    pictures << images.figure(dir / name, name);
                }
            pictures << "</td></tr>\n";
        }
        pictures << "</tbody></table></div>\n";
    }
    std::vector<fs::path> sinkImages;
    for (auto& f : pngsIn(dir))
        if (!frameFiles.count(f.filename().string()))
            sinkImages.push_back(f);
    if (!sinkImages.empty()) {
        pictures << "<h2>Images (sinks)</h2>\n";
        for (auto& f : sinkImages)
            pictures << images.figure(f, f.filename().string());
    }
    auto probeImages = pngsIn(dir / "probes");
    if (!probeImages.empty()) {
        pictures << "<h2>Probes</h2>\n";
        for (auto& f : probeImages)
            pictures << images.figure(f, "probes/" + f.filename().string());
    }
    html << images.note() << pictures.str();
    html << kSortScript << "\n</body></html>\n";
    writeFileChecked(dir / "report.html", html.str());
}

namespace {

struct VariantRow {
    int number = 0;
    std::string label;
    bool reference = false, ok = false, pareto = false;
    std::string error;
    double median = NAN, lo = NAN, hi = NAN, changed = NAN, shared = NAN, errorValue = NAN;
    double psnr = NAN, idPercent = NAN, colorMean = NAN, depthMax = NAN;
    int runs = 0;
    std::string vsReference;
    std::vector<std::string> changedNodes;
};

std::string tradeoffSvg(const std::vector<VariantRow>& rows, const std::string& metric) {
    const double W = 720, H = 440, left = 78, right = 24, top = 20, bottom = 56;
    std::vector<double> xs, ys;
    for (auto& r : rows)
        if (r.ok) {
            xs.push_back(r.median);
            xs.push_back(r.lo);
            xs.push_back(r.hi);
            ys.push_back(r.errorValue);
        }
    const PlotScale sx = makePlotScale(xs, left, W - right);
    const PlotScale sy = makePlotScale(ys, H - bottom, top);
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" << W
      << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H << "\">\n";
    s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << W - left - right
      << "\" height=\"" << H - top - bottom << "\" fill=\"#fff\" stroke=\"#888\"/>\n";
    for (double t : sx.ticks()) {
        const double px = sx(t);
        s << "<line x1=\"" << fixed(px, 1) << "\" x2=\"" << fixed(px, 1) << "\" y1=\"" << top
          << "\" y2=\"" << H - bottom << "\" stroke=\"#eee\"/>";
        s << svgText(px, H - bottom + 16, general(t), "font-size=\"11\" text-anchor=\"middle\"");
    }
    for (double t : sy.ticks()) {
        const double py = sy(t);
        s << "<line x1=\"" << left << "\" x2=\"" << W - right << "\" y1=\"" << fixed(py, 1)
          << "\" y2=\"" << fixed(py, 1) << "\" stroke=\"#eee\"/>";
        s << svgText(left - 6, py + 4, general(t), "font-size=\"11\" text-anchor=\"end\"");
    }
    s << svgText((left + W - right) / 2, H - 14,
                 std::string("total time, ms (median, bars: 95 % interval)") +
                     (sx.log ? ", log scale" : ""),
                 "font-size=\"12\" text-anchor=\"middle\"");
    s << "<text x=\"16\" y=\"" << (top + H - bottom) / 2 << "\" font-size=\"12\" "
      << "text-anchor=\"middle\" transform=\"rotate(-90 16 " << (top + H - bottom) / 2 << ")\">"
      << htmlEscape(metric + (sy.log ? " (log scale; 0 on the axis)" : "")) << "</text>\n";
    // The Pareto front, joined in order of time.
    std::vector<const VariantRow*> front;
    for (auto& r : rows)
        if (r.ok && r.pareto && std::isfinite(r.median) && !std::isnan(r.errorValue))
            front.push_back(&r);
    std::sort(front.begin(), front.end(),
              [](const VariantRow* a, const VariantRow* b) { return a->median < b->median; });
    if (front.size() > 1) {
        s << "<polyline class=\"pareto\" fill=\"none\" stroke=\"#c80\" stroke-width=\"1.5\" "
             "stroke-dasharray=\"5 3\" points=\"";
        for (auto* r : front)
            s << fixed(sx(r->median), 1) << "," << fixed(sy(r->errorValue), 1) << " ";
        s << "\"/>\n";
    }
    std::vector<std::pair<double, double>> labels; // where labels went
    for (auto& r : rows) {
        if (!r.ok || !std::isfinite(r.median) || std::isnan(r.errorValue))
            continue; // failed, or not compared (the reference failed)
        const double px = sx(r.median), py = sy(r.errorValue);
        s << "<g class=\"point\"><title>" << htmlEscape(r.label) << ": " << general(r.median)
          << " ms [" << general(r.lo) << ", " << general(r.hi) << "], " << htmlEscape(metric)
          << " " << general(r.errorValue) << "</title>";
        s << "<path d=\"M" << fixed(sx(r.lo), 1) << "," << fixed(py, 1) << " H"
          << fixed(sx(r.hi), 1) << " M" << fixed(sx(r.lo), 1) << "," << fixed(py - 4, 1) << " V"
          << fixed(py + 4, 1) << " M" << fixed(sx(r.hi), 1) << "," << fixed(py - 4, 1) << " V"
          << fixed(py + 4, 1) << "\" stroke=\"#555\" fill=\"none\"/>";
        if (r.reference)
            s << "<rect x=\"" << fixed(px - 5, 1) << "\" y=\"" << fixed(py - 5, 1)
              << "\" width=\"10\" height=\"10\" fill=\"#2a6\" stroke=\"#000\"/>";
        else
            s << "<circle cx=\"" << fixed(px, 1) << "\" cy=\"" << fixed(py, 1) << "\" r=\"5\" fill=\""
              << (r.pareto ? "#e90" : "#69c") << "\" stroke=\"#000\"/>";
        // Labels right of the point, or left of it in the right half (kept inside the plot),
        // moved down past the labels already placed there.
        const bool leftSide = px > (left + W - right) / 2;
        double ly = py - 7;
        for (bool moved = true; moved;) {
            moved = false;
            for (auto& [qx, qy] : labels)
                if (std::abs(qx - px) < 90 && std::abs(qy - ly) < 12) {
                    ly = qy + 13;
                    moved = true;
                }
        }
        labels.emplace_back(px, ly);
        s << svgText(leftSide ? px - 8 : px + 8, ly,
                     r.label + (r.reference ? " (reference)" : "") + (r.pareto ? " *" : ""),
                     leftSide ? "font-size=\"11\" text-anchor=\"end\"" : "font-size=\"11\"");
        s << "</g>\n";
    }
    s << "</svg>\n";
    return s.str();
}

/// The folder under variants/ (and the prefix of the files under diff/) of variant `number`.
std::string variantFolderName(const fs::path& dir, int number) {
    const std::string prefix = std::to_string(number) + "-";
    std::error_code ec;
    if (fs::is_directory(dir / "variants", ec))
        for (auto& entry : fs::directory_iterator(dir / "variants", ec))
            if (entry.path().filename().string().rfind(prefix, 0) == 0)
                return entry.path().filename().string();
    return "";
}

} // namespace

void writeCompareReport(const fs::path& dir, const Json& compare, const std::string& commandLine) {
    const std::string metric = compare.value("metric", "color_mean_error");
    std::vector<std::string> sinks;
    if (compare.contains("sinks"))
        for (auto& s : compare.at("sinks"))
            sinks.push_back(s.get<std::string>());
    std::vector<VariantRow> rows;
    if (compare.contains("variants"))
        for (auto& v : compare.at("variants")) {
            VariantRow r;
            r.number = v.value("variant", 0);
            r.label = v.value("label", "");
            r.reference = v.value("reference", false);
            r.ok = v.value("status", "") == "ok";
            r.error = v.value("error", "");
            if (r.ok && v.contains("timing")) {
                const Json& t = v.at("timing");
                r.runs = t.value("runs", 0);
                r.median = number(t.at("total_ms"), "median");
                r.lo = number(t.at("total_ms"), "ci_low", r.median);
                r.hi = number(t.at("total_ms"), "ci_high", r.median);
                r.changed = number(t.at("changed_ms"), "median");
                r.shared = number(t, "shared_ms");
                r.vsReference = t.value("vs_reference", "");
                if (t.contains("changed_nodes"))
                    for (auto& n : t.at("changed_nodes"))
                        r.changedNodes.push_back(n.get<std::string>());
            }
            if (r.ok && !sinks.empty() && v.contains("sinks") && v.at("sinks").contains(sinks[0])) {
                const Json& d = v.at("sinks").at(sinks[0]);
                r.errorValue = number(d, metric.c_str());
                r.pareto = d.value("pareto", false);
                r.psnr = number(d, "psnr_db");
                r.idPercent = number(d, "id_mismatch_percent");
                r.colorMean = number(d, "color_mean_error");
                r.depthMax = number(d, "depth_max_error");
            }
            if (!r.ok)
                r.ok = false;
            rows.push_back(std::move(r));
        }
    const std::string graphFile = compare.value("graph", "");
    std::ostringstream html;
    html << pageStart("RasterFlow compare: " + graphFile);
    html << "<h1>RasterFlow compare: <code>" << htmlEscape(graphFile) << "</code></h1>\n";
    html << "<p class=\"small\">" << rows.size() << " variants; reference: <b>"
         << htmlEscape(compare.value("reference", "")) << "</b>; error: <code>"
         << htmlEscape(metric) << "</code>"
         << (sinks.size() > 1 ? " (of sink " + htmlEscape(sinks[0]) + ")" : "")
         << "; times are medians of the timed rounds with their 95 % interval</p>\n";
    html << commandSection(commandLine);
    html << "<h2>Variants</h2>\n<p class=\"small\">click a column to sort; * on the Pareto front "
            "(no variant measurably faster with no more error)</p>\n";
    html << "<div class=\"wide\"><table class=\"sortable\"><thead><tr><th>#</th><th>variant</th><th>ms (median)</th>"
            "<th>95 % interval</th><th>runs</th><th>changed ms</th><th>shared ms</th>"
            "<th>vs reference</th><th>id mism %"
         << (metric == "id_mismatch_percent" ? " (plotted)" : "") << "</th><th>colour err"
         << (metric == "color_mean_error" ? " (plotted)" : "")
         << "</th><th>PSNR dB</th><th>depth max err</th><th>Pareto</th></tr></thead><tbody>\n";
    auto cell = [](double v, int digits, bool general4 = false) {
        std::ostringstream s;
        s << "<td class=\"num\" data-v=\"" << (std::isnan(v) ? std::string("") : general(v, 12))
          << "\">" << (general4 ? general(v) : fixed(v, digits)) << "</td>";
        return s.str();
    };
    for (auto& r : rows) {
        html << "<tr class=\"" << (r.reference ? "ref" : "") << "\"><td class=\"num\">"
             << r.number << "</td><td><code>" << htmlEscape(r.label) << "</code>"
             << (r.reference ? " <b>(reference)</b>" : "")
             << (r.pareto ? " <span class=\"star\">★</span>" : "") << "</td>";
        if (!r.ok) {
            html << "<td colspan=\"11\" class=\"warn\">failed: " << htmlEscape(r.error)
                 << "</td></tr>\n";
            continue;
        }
        html << cell(r.median, 3) << "<td class=\"num\" data-v=\"" << general(r.hi - r.lo, 12)
             << "\">" << fixed(r.lo, 3) << " – " << fixed(r.hi, 3) << "</td>"
             << "<td class=\"num\">" << r.runs << "</td>" << cell(r.changed, 3)
             << cell(r.shared, 3) << "<td>" << htmlEscape(r.vsReference) << "</td>"
             << cell(r.idPercent, 3) << cell(r.colorMean, 5)
             << cell(r.psnr, 1) << cell(r.depthMax, 0, true) << "<td data-v=\"" << r.pareto
             << "\">" << (r.pareto ? "★" : "") << "</td></tr>\n";
    }
    html << "</tbody></table></div>\n";
    html << "<h2>Error against time</h2>\n" << tradeoffSvg(rows, metric);
    html << "<p class=\"small\">square: the reference; orange: on the Pareto front (dashed line "
            "joins it); bars: the 95 % interval of the median time</p>\n";

    ImageEmbedder images;
    std::ostringstream pictures;
    const VariantRow* ref = nullptr;
    for (auto& r : rows)
        if (r.reference)
            ref = &r;
    const std::string refFolder = ref ? variantFolderName(dir, ref->number) : "";
    double maxTotal = 0;
    for (auto& r : rows)
        if (r.ok)
            maxTotal = std::max(maxTotal, r.changed + r.shared);
    pictures << "<h2>Per variant</h2>\n";
    for (auto& r : rows) {
        const std::string folder = variantFolderName(dir, r.number);
        pictures << "<div class=\"variant\"><h3>" << r.number << ". <code>" << htmlEscape(r.label)
                 << "</code>" << (r.reference ? " (reference)" : "")
                 << (r.pareto ? " <span class=\"star\">★</span>" : "") << "</h3>\n";
        if (r.ok && maxTotal > 0) {
            const double w = 400;
            const double cw = r.changed / maxTotal * w, sw = r.shared / maxTotal * w;
            pictures << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w + 260
                     << "\" height=\"22\"><rect x=\"0\" y=\"3\" width=\"" << fixed(cw, 1)
                     << "\" height=\"16\" fill=\"#d9653b\"/><rect x=\"" << fixed(cw, 1)
                     << "\" y=\"3\" width=\"" << fixed(sw, 1)
                     << "\" height=\"16\" fill=\"#9ab\"/>"
                     << svgText(cw + sw + 6, 15,
                                "changed " + fixed(r.changed, 3) + " ms + shared " +
                                    fixed(r.shared, 3) + " ms",
                                "font-size=\"11\"")
                     << "</svg>";
            if (!r.changedNodes.empty()) {
                pictures << "<div class=\"small\">changed stages: ";
                for (size_t i = 0; i < r.changedNodes.size(); ++i)
                    pictures << (i ? ", " : "") << "<code>" << htmlEscape(r.changedNodes[i])
                             << "</code>";
                pictures << "</div>";
            }
        }
        if (!r.ok) {
            pictures << "<p class=\"warn\">failed: " << htmlEscape(r.error) << "</p></div>\n";
            continue;
        }
        for (size_t s = 0; s < sinks.size(); ++s) {
            if (sinks.size() > 1)
                pictures << "<div class=\"small\">sink <code>" << htmlEscape(sinks[s])
                         << "</code></div>";
            // The sink's image: the variant's PNGs named after it, else all of them.
            auto pick = [&](const std::string& variantFolder) {
                std::vector<fs::path> files = pngsIn(dir / "variants" / variantFolder);
                std::vector<fs::path> named;
                for (auto& f : files)
                    if (f.stem().string().find(sinks[s]) != std::string::npos)
                        named.push_back(f);
                return sinks.size() > 1 && !named.empty() ? named : files;
            };
            if (!folder.empty())
                for (auto& f : pick(folder))
                    pictures << images.figure(f, "variant: " + f.filename().string());
            if (!r.reference && !refFolder.empty())
                for (auto& f : pick(refFolder))
                    pictures << images.figure(f, "reference: " + f.filename().string());
            if (!r.reference && !folder.empty())
                for (const char* plane : {"color", "depth", "id"}) {
                    const std::string file = folder + (sinks.size() > 1 ? "-" + sinks[s] : "") +
                                             "-" + plane + ".png";
                    pictures << images.figure(dir / "diff" / file, std::string("diff ") + plane);
                }
        }
        pictures << "</div>\n";
    }
    html << images.note() << pictures.str();
    html << kSortScript << "\n</body></html>\n";
    writeFileChecked(dir / "report.html", html.str());
}

int reportCommand(const ReportOptions& options, std::ostream& out) {
    const fs::path dir = options.dir;
    std::error_code ec;
    auto readJson = [&](const fs::path& file) {
        std::ifstream in(file);
        try {
            return Json::parse(in);
        } catch (const std::exception& e) {
            throw InputError(file.string() + ": error: not valid JSON: " + e.what());
        }
    };
    // The folder does not record the command that made it: the page shows this one.
    const std::string commandLine =
        options.commandLine + "\n(written afresh from the folder; the command line that made "
                              "the folder is not recorded in it)";
    if (fs::exists(dir / "compare.json", ec)) {
        writeCompareReport(dir, readJson(dir / "compare.json"), commandLine);
    } else if (fs::exists(dir / "stats.json", ec)) {
        const Json stats = readJson(dir / "stats.json");
        Registry registry;
        std::optional<Graph> graph;
        std::vector<Diagnostic> diagnostics;
        const std::string file = stats.value("graph", "");
        try {
            Graph g = loadGraphAndPlugins(registry, file, options, diagnostics);
            if (diagnostics.empty())
                validateGraph(g, registry, diagnostics);
            if (diagnostics.empty())
                graph = std::move(g);
        } catch (const std::exception&) {
            // The page is drawn from stats.json alone.
        }
        writeRunReport(dir, stats, graph ? &*graph : nullptr, graph ? &registry : nullptr,
                       nullptr, commandLine);
    } else {
        throw InputError(options.dir + ": error: not a RasterFlow output folder (no stats.json "
                                       "or compare.json)");
    }
    out << "wrote " << (dir / "report.html").string() << "\n";
    return 0;
}

} // namespace rf::cli
