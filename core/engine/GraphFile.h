// Reading a graph file (format rasterflow/1) with the location of everything in it.
#pragma once

#include "core/engine/Graph.h"

namespace rf {

/// Parses a graph file. Syntax errors throw InputError; structural problems (unknown keys,
/// wrong shapes) are appended to `diagnostics` so they are reported with the validator's.
Graph loadGraph(const std::string& path, std::vector<Diagnostic>& diagnostics);
Graph parseGraph(const LocatedJson& doc, std::vector<Diagnostic>& diagnostics);

} // namespace rf
