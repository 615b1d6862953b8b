// Tiny no-op nodes for engine tests: they move a counter along instead of geometry.
#pragma once

#include "core/engine/Engine.h"

#include <string>
#include <vector>

namespace rf::test {

/// The ids of the fake nodes in the order they ran.
std::vector<std::string>& executionLog();

/// Registers test.source (→ mesh@object), test.model (mesh@object → mesh@world),
/// test.any (mesh@any → mesh@same), test.merge (mesh@world… → mesh@world),
/// test.camera (→ camera), test.sink (any, sink) and test.fail (throws).
void registerFakeNodes(Registry& registry);

/// Parses a graph given as text; structural problems are appended to diagnostics.
Graph graphFromText(const std::string& text, std::vector<Diagnostic>& diagnostics);

/// Every message of parse + validate for a graph text (parse errors included).
std::vector<std::string> problems(const Registry& registry, const std::string& text);

} // namespace rf::test
