// Writing probed values to files: a text description always, PNG for buffers and images,
// and VTK files when built with VTK (.vtp for geometry and cameras, .vti for buffers; see
// vtk/VtkData.h), plus run.pvd in the run folder grouping every VTK file of the run.
#pragma once

#include "core/Values.h"

#include <filesystem>
#include <string>
#include <vector>

namespace rf::cli {

/// Writes the value probed at `name` ("node.port") into `dir` (the run's probes/ folder); with
/// VTK it also rewrites run.pvd in the parent of `dir`. Returns the files written.
std::vector<std::filesystem::path> writeProbe(const Value& value, const std::string& name,
                                              const std::filesystem::path& dir);

/// Whether this build writes VTK files for probes.
bool probesWriteVtk();

} // namespace rf::cli
