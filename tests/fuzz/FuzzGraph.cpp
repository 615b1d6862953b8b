// libFuzzer target: graph JSON → loader → validator, with the built-in nodes of the plugin
// rfplugin_nodes.so loaded as the CLI loads it.
#include "tests/fuzz/FuzzTargets.h"

#include <cstdio>
#include <cstdlib>

namespace {
const rf::Registry& registry() {
    static const rf::Registry r = [] {
        rf::Registry reg;
        try {
            rf::loadPlugin(reg, RF_NODES_PLUGIN);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "fuzz_graph: %s\n", e.what());
            std::abort();
        }
        return reg;
    }();
    return r;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    rf::fuzz::graphInput(data, size, registry());
    return 0;
}
