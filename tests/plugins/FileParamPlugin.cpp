// A plugin whose node reads a file named by a param (ParamDecl::readsFile), for the tests of
// `rasterflow validate` checking input files and of plugins named by a graph.
#include "core/engine/Registry.h"

#include <fstream>

namespace {

void registerNodes(rf::Registry& registry) {
    rf::NodeDecl d;
    d.type = "testfiles.reader";
    d.brief = "→ nothing: counts the bytes of the file `path` names";
    d.sink = true;
    d.params = {
        rf::ParamDecl::choice("from", "file", {"file", "none"}, "read a file or nothing"),
        rf::ParamDecl::string("path", "", "the file to read, relative to the graph file")
            .readWhen("from", {"file"})
            .readsFile(),
    };
    d.execute = [](rf::NodeContext& ctx) {
        if (ctx.string("from") != "file")
            return;
        std::ifstream in(ctx.resolvePath(ctx.string("path")), std::ios::binary);
        if (!in)
            throw rf::InputError("cannot read " + ctx.string("path"));
        in.seekg(0, std::ios::end);
        ctx.count("bytes", double(in.tellg()));
    };
    registry.add(std::move(d));
}

} // namespace

RASTERFLOW_PLUGIN("testfiles", registerNodes)
