// The validator: every problem of a graph against the node declarations, all at once, before
// anything runs; and the params a node runs with.
#pragma once

#include "core/engine/Graph.h"

#include <map>

namespace rf {

/// Checks types, params, links, spaces, required inputs and cycles; appends every problem.
void validateGraph(const Graph& graph, const Registry& registry,
                   std::vector<Diagnostic>& diagnostics);

/// Every file a node will read (a param declared ParamDecl::readsFile that the node reads with
/// its params, not empty) exists, is a file and can be read; resolved against the graph's
/// folder. Assumes the graph validated; appends a problem per file, with its full path.
void checkInputFiles(const Graph& graph, const Registry& registry,
                     std::vector<Diagnostic>& diagnostics);

/// The params of a node with every default filled in (assumes the graph validated).
Json effectiveParams(const GraphNode& node, const NodeDecl& decl);

/// Resolved type of every output port, by "node.port" (spaces of `@any` outputs resolved).
std::map<std::string, PortType> resolveOutputTypes(const Graph& graph, const Registry& registry);

/// Throws InputError when `diagnostics` is not empty.
void throwIfAny(std::vector<Diagnostic>& diagnostics);

} // namespace rf
