// The built-in stages, registered exactly as a third-party plugin registers its nodes.
#include "nodes/Nodes.h"

namespace {
void registerBuiltins(rf::Registry& registry) {
    rf::nodes::registerImageSink(registry);
}
} // namespace

RASTERFLOW_PLUGIN("builtin", registerBuiltins)
