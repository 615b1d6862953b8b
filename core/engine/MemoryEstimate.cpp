#include "core/engine/MemoryEstimate.h"

#include "core/Error.h"
#include "core/engine/Topology.h"
#include "core/engine/Validate.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rf {

std::string bytesText(double bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
    int unit = 0;
    while (bytes >= 1024.0 && unit < 5) {
        bytes /= 1024.0;
        ++unit;
    }
    char text[64];
    if (unit == 0)
        std::snprintf(text, sizeof text, "%.0f bytes", bytes);
    else
        std::snprintf(text, sizeof text, bytes < 10 ? "%.1f %s" : "%.0f %s", bytes, units[unit]);
    return text;
}

std::string MemoryEstimate::describe() const {
    std::string text = "about " + bytesText(bytes);
    std::string parts;
    for (size_t i = 0; i < nodes.size() && i < 4; ++i)
        if (nodes[i].bytes > 0)
            parts += (parts.empty() ? "" : ", ") + nodes[i].id + " " + bytesText(nodes[i].bytes);
    return parts.empty() ? text : text + " (" + parts + ")";
}

MemoryEstimate estimateMemory(const Graph& graph, const Registry& registry, const Plan& plan) {
    const LinkIndex links = indexLinks(graph);
    const std::filesystem::path graphDir = std::filesystem::path(graph.file).parent_path();
    std::vector<SizeEstimate> sizes(graph.nodes.size());
    MemoryEstimate estimate;
    for (int i : plan.order) {
        if (!plan.runs[size_t(i)])
            continue;
        const GraphNode& node = graph.nodes[size_t(i)];
        const NodeDecl* decl = registry.find(node.type);
        if (!decl)
            continue;
        // What the inputs bring: geometry summed (a merge), the frame the largest.
        SizeEstimate in;
        for (const IndexedLink& link : links.incoming[size_t(i)]) {
            const SizeEstimate& from = sizes[size_t(link.from)];
            in.vertices += from.vertices;
            in.triangles += from.triangles;
            in.pixels = std::max(in.pixels, from.pixels);
        }
        SizeEstimate out = in;
        if (decl->estimateSize)
            out = decl->estimateSize(effectiveParams(node, *decl), in, graphDir);
        sizes[size_t(i)] = out;
        double bytes = 0;
        for (const PortDecl& port : decl->outputs) {
            switch (port.type.kind) {
            case PayloadKind::Mesh:
                bytes += out.vertices * kMeshBytesPerVertex + out.triangles * kMeshBytesPerTriangle;
                break;
            case PayloadKind::Lines:
            case PayloadKind::Points:
                bytes += out.vertices * (32 + 24);
                break;
            case PayloadKind::Framebuffer:
                bytes += out.pixels * kFramebufferBytesPerPixel;
                break;
            case PayloadKind::Image:
                bytes += out.pixels * kImageBytesPerPixel;
                break;
            default:
                break;
            }
        }
        if (decl->sink) // a sink converts its frame to an image while it writes
            bytes += in.pixels * kImageBytesPerPixel;
        estimate.bytes += bytes;
        estimate.nodes.push_back({node.id, bytes});
    }
    std::stable_sort(estimate.nodes.begin(), estimate.nodes.end(),
                     [](const NodeMemory& a, const NodeMemory& b) { return a.bytes > b.bytes; });
    return estimate;
}

double defaultMemoryBudget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0)
        return 1e18; // unknown: no budget
    return 0.75 * double(pages) * double(pageSize);
}

std::optional<double> parseByteSize(const std::string& text) {
    size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (...) {
        return std::nullopt;
    }
    std::string suffix = text.substr(used);
    if (!suffix.empty() && (suffix.back() == 'B' || suffix.back() == 'b'))
        suffix.pop_back(); // "2GB", "512MiB"... the i is dropped below
    if (suffix.size() == 2 && (suffix[1] == 'i' || suffix[1] == 'I'))
        suffix.pop_back();
    double scale = 1;
    if (suffix.size() == 1) {
        switch (suffix[0]) {
        case 'k': case 'K': scale = 1024.0; break;
        case 'm': case 'M': scale = 1024.0 * 1024; break;
        case 'g': case 'G': scale = 1024.0 * 1024 * 1024; break;
        case 't': case 'T': scale = 1024.0 * 1024 * 1024 * 1024; break;
        default: return std::nullopt;
        }
    } else if (!suffix.empty()) {
        return std::nullopt;
    }
    if (!std::isfinite(value) || value <= 0)
        return std::nullopt;
    return value * scale;
}

void checkMemoryBudget(const Graph& graph, const MemoryEstimate& estimate, double budget,
                       const std::string& budgetText) {
    if (estimate.bytes <= budget)
        return;
    throw InputError(graph.file + ": error: the run would need " + estimate.describe() +
                     " of memory, more than the budget of " + bytesText(budget) + " (" +
                     budgetText + "); make the scene or the frame smaller, or raise "
                     "--max-memory");
}

} // namespace rf
