// The memory a run will need, estimated from the graph before anything runs, and the budget
// it must fit in.
#pragma once

#include "core/engine/Graph.h"
#include "core/engine/Planner.h"
#include "core/engine/Registry.h"

#include <string>
#include <vector>

namespace rf {

/// Bytes the estimate counts per element of a value kept while the graph runs: every array a
/// mesh can carry (position, normal, colour, texture coordinates, the world position and
/// normal for per-pixel lighting; three indices, face id, normal, colour, material), a
/// framebuffer's colour, depth, id and overflow planes and its G-buffer, an image's RGBA8.
constexpr double kMeshBytesPerVertex = 32 + 24 + 24 + 16 + 24 + 24;
constexpr double kMeshBytesPerTriangle = 12 + 4 + 24 + 24 + 4;
constexpr double kFramebufferBytesPerPixel = 25 + 4;
constexpr double kImageBytesPerPixel = 4;

/// One node's share of the estimate.
struct NodeMemory {
    std::string id;
    double bytes = 0;
};

/// Peak memory of a run: every value a running node outputs is kept until the run ends (sinks
/// and probes read them), so the estimate is their sum, an upper bound where stages share
/// arrays (a transform replaces positions and keeps the rest). Largest nodes first.
struct MemoryEstimate {
    double bytes = 0;
    std::vector<NodeMemory> nodes;
    /// "about 1.2 GiB (visibility 800 MiB, mesh 300 MiB, ...)" for messages.
    std::string describe() const;
};

MemoryEstimate estimateMemory(const Graph& graph, const Registry& registry, const Plan& plan);

/// The default budget: three quarters of the machine's physical memory.
double defaultMemoryBudget();

/// Parses a size for --max-memory: a number of bytes with an optional K, M, G or T suffix
/// (binary: 1K = 1024), e.g. "512M", "2G", "1.5G". nullopt when it is not one.
std::optional<double> parseByteSize(const std::string& text);

/// "1.2 GiB", "300 MiB", "12 KiB", "800 bytes".
std::string bytesText(double bytes);

/// Throws InputError naming the graph, the estimate and the budget when the estimate exceeds
/// `budget` bytes (budgetText says where the budget comes from).
void checkMemoryBudget(const Graph& graph, const MemoryEstimate& estimate, double budget,
                       const std::string& budgetText);

} // namespace rf
