// The verbs that need VTK: `view` (a window on .vtp / .vti / .pvd files or a run folder) and
// `inspect` (run a graph and show every stage side by side). Without VTK they print that they
// need it and return 2.
#pragma once

#include "apps/Commands.h"

#include <iosfwd>
#include <string>

namespace rf::cli {

/// Window options shared by view and inspect.
struct WindowArgs {
    std::string screenshot; ///< render off-screen into this PNG and exit
    std::string size;       ///< "WxH"; "" for the verb's default
};

struct ViewOptions : WindowArgs {
    std::string path;
};

struct InspectOptions : GraphOptions, WindowArgs {
    std::string sink; ///< the branch that ends in this sink ("" = the last sink)
};

/// Whether this build has the VTK viewer.
bool haveVtkViewer();

int viewCommand(const ViewOptions& options, std::ostream& out, std::ostream& err);
int inspectCommand(const InspectOptions& options, std::ostream& out, std::ostream& err);

} // namespace rf::cli
