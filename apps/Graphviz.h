// A graph's DOT rendered by Graphviz's `dot` (scripts/install-deps.sh installs graphviz).
#pragma once

#include <filesystem>
#include <string>

namespace rf::cli {

/// Runs `dot -Tsvg -o FILE` on `dot`. Without Graphviz: InputError saying what to install;
/// dot failing: RunError with its exit status (dot prints its own message on stderr).
void writeSvg(const std::string& dot, const std::filesystem::path& file);

} // namespace rf::cli
