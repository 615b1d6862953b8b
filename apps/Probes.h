// Writing probed values to files: a text description always, PNG for buffers and images,
// and VTK files when built with VTK.
#pragma once

#include "core/Values.h"

#include <filesystem>
#include <string>
#include <vector>

namespace rf::cli {

/// Writes the value probed at `name` ("node.port") into `dir`; returns the files written.
std::vector<std::filesystem::path> writeProbe(const Value& value, const std::string& name,
                                              const std::filesystem::path& dir);

} // namespace rf::cli
