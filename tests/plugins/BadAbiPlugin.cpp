// A plugin that claims another ABI version: the loader must refuse it without calling it.
#include "core/engine/Registry.h"

#include <cstdlib>

namespace {
void registerNodes(rf::Registry&) { std::abort(); }
} // namespace

extern "C" __attribute__((visibility("default"))) const rf::PluginInfo* rasterflow_plugin() {
    static const rf::PluginInfo info{rf::kPluginAbiVersion + 41, "bad-abi", registerNodes};
    return &info;
}
