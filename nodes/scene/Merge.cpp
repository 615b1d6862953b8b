// world → world: several meshes concatenated into one batch (face ids kept unique).
#include "nodes/scene/Merge.h"

#include "core/geometry/Transform.h"

namespace rf::nodes {

void registerMerge(Registry& registry) {
    NodeDecl d;
    d.type = "scene.merge";
    d.brief = "mesh@world… → mesh@world: one batch, materials kept per face, face ids offset";
    d.inputs = {repeatableIn("meshes", "mesh@world", "meshes to merge, in link order")};
    d.outputs = {outPort("mesh", "mesh@world", "all of them")};
    d.execute = [](NodeContext& ctx) {
        auto meshes = ctx.inputs<Mesh>("meshes");
        std::vector<const Mesh*> pointers;
        for (auto& m : meshes)
            pointers.push_back(m.get());
        Mesh out = mergeMeshes(pointers);
        ctx.count("inputs", double(pointers.size()));
        ctx.count("triangles", double(out.triangleCount()));
        ctx.setOutput("mesh", std::make_shared<Mesh>(std::move(out)));
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
