// rasterflow compare: every variant of a graph on the same inputs, timed, and measured
// against a reference variant.
#pragma once

#include "apps/Commands.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace rf::cli {

struct CompareOptions {
    std::string graph;
    std::vector<std::string> swaps;    ///< NODE=TYPE_A,TYPE_B,...
    std::vector<std::string> sets;     ///< NODE.PARAM=V1,V2,...
    std::vector<std::string> plugins;
    std::string reference = "exact";   ///< "exact", a variant number (1-based) or label
    std::string outDir;
    std::string metric = "auto";       ///< y axis of tradeoff.png
    int repeat = 3;
    int threads = 1;
};

/// One variant: the overrides that make it, and its label ("vis=visibility.painter").
struct Variant {
    std::string label;
    std::vector<std::string> swaps;    ///< NODE=TYPE
    std::vector<std::string> sets;     ///< NODE.PARAM=JSON
};

/// Splits "a,b,[1,2],{"k":3}" at the commas that are not inside brackets or strings.
std::vector<std::string> splitTopLevel(const std::string& text);

/// The product of every --swap and --set list, in order (the last option varies fastest).
std::vector<Variant> expandVariants(const std::vector<std::string>& swaps,
                                    const std::vector<std::string>& sets,
                                    std::vector<Diagnostic>& diagnostics);

/// The exact variant of a graph: float64 everywhere, analytic clipping (clip.none and
/// clip.guardband become clip.homogeneous), ray-cast visibility when that node is available
/// (else a float32 z-buffer with 16 subpixel bits), per-pixel (Phong) shading.
Variant exactVariant(const Graph& graph, const Registry& registry);

int compareCommand(const CompareOptions& options, std::ostream& out);

} // namespace rf::cli
