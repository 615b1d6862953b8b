// view and inspect in a build without VTK (RASTERFLOW_WITH_VTK=OFF): they say what they need.
#include "apps/VtkCommands.h"

#include <ostream>

namespace rf::cli {

namespace {
int needVtk(const char* verb, std::ostream& err) {
    err << "error: rasterflow " << verb << " needs VTK, and this build has none "
        << "(install libvtk9-dev and configure with -DRASTERFLOW_WITH_VTK=ON)\n";
    return 2;
}
} // namespace

bool haveVtkViewer() { return false; }

int viewCommand(const ViewOptions&, std::ostream&, std::ostream& err) {
    return needVtk("view", err);
}

int inspectCommand(const InspectOptions&, std::ostream&, std::ostream& err) {
    return needVtk("inspect", err);
}

} // namespace rf::cli
