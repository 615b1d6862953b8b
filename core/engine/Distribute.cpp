#include "core/engine/Distribute.h"

#include "core/engine/Topology.h"
#include "core/engine/Validate.h"

#include <set>

namespace rf {

namespace {

// Stages that map each triangle on its own and keep the triangles' order and face ids, whatever
// mesh comes in: a share through them is the same triangles as the whole mesh's.
const std::set<std::string>& faceLocalTypes() {
    static const std::set<std::string> types{
        "transform.view",  "transform.projection", "transform.viewport", "clip.homogeneous",
        "clip.frustum",    "clip.guardband",       "clip.none"};
    return types;
}

// Whether a stage may lie between a source making shares and the first cut: it maps the
// vertices and faces one to one and keeps their order (the halo's place stays where the mark
// says), and what it computes for a share's own vertices needs at most the faces around them.
// Not transform.model's centring, fitting (the whole mesh's bounds) or instances (copies), nor
// geometry.normals' creases (copies of vertices numbered across the mesh).
bool haloSafe(const std::string& type, const Json& params) {
    if (type == "transform.model")
        return !params.at("center").get<bool>() && params.at("fit").get<double>() == 0.0 &&
               params.at("instances").empty();
    if (type == "geometry.normals")
        return params.at("crease_angle").get<double>() >= 180.0 ||
               params.at("compute").get<std::string>() == "face";
    return type == "transform.view" || type == "transform.projection" ||
           type == "transform.viewport";
}

// Conditionally face-local: lighting computes vertex normals (over every face that has the
// vertex) when the mesh has none.
bool conditionalType(const std::string& type) { return type == "shade.lighting"; }

} // namespace

bool acceptsCut(const std::string& type, const Mesh& mesh) {
    if (!conditionalType(type))
        return true;
    return mesh.vertexCount() > 0 && mesh.normals.size() == mesh.vertexCount() &&
           mesh.faceMaterials.empty();
}

DistributedPlan planDistribution(const Graph& graph, const Registry& registry, const Plan& plan,
                                 int ranks) {
    DistributedPlan out;
    const size_t n = graph.nodes.size();
    out.everyRank.assign(n, false);
    const LinkIndex links = indexLinks(graph);
    std::set<std::string> probed;
    for (const Endpoint& p : plan.probes)
        probed.insert(p.node);
    auto meshInput = [&](int node) -> const IndexedLink* {
        const IndexedLink* found = nullptr;
        for (const IndexedLink& in : links.incoming[size_t(node)])
            if (in.link->to.port == "mesh") {
                if (found)
                    return nullptr; // several meshes in: not one chain
                found = &in;
            }
        return found;
    };
    auto label = [&](int node) {
        return "node \"" + graph.nodes[size_t(node)].id + "\" (" + graph.nodes[size_t(node)].type +
               ")";
    };
    for (int i : plan.order) {
        if (!plan.runs[size_t(i)])
            continue;
        const GraphNode& node = graph.nodes[size_t(i)];
        const NodeDecl* decl = registry.find(node.type);
        if (!decl)
            continue;
        DistributedPlan::Chain chain;
        chain.visibility = i;
        if (node.type == "visibility.zbuffer") {
            const Json params = effectiveParams(node, *decl);
            chain.rule.kind = CompositeRule::Kind::DepthTest;
            chain.rule.compare = *parseDepthCompare(params.at("compare").get<std::string>());
            chain.rule.depthWrite = params.at("depth_write").get<bool>();
            if (params.at("gbuffer").get<bool>()) {
                out.notes.push_back(label(i) + ": its G-buffer indexes the whole screen mesh: "
                                               "runs whole on rank 0");
                continue;
            }
            if (const std::string why = whyNotCompositable(chain.rule); !why.empty()) {
                out.notes.push_back(label(i) + ": " + why + ": runs whole on rank 0");
                continue;
            }
        } else if (node.type == "visibility.raycast") {
            chain.rule.kind = CompositeRule::Kind::RayNearest;
        } else {
            bool drawsMesh = false;
            for (const PortDecl& p : decl->outputs)
                drawsMesh = drawsMesh || p.type.kind == PayloadKind::Framebuffer;
            if (drawsMesh && meshInput(i) && node.type.rfind("visibility.", 0) == 0)
                out.notes.push_back(label(i) + ": draws in an order of its own that no depth "
                                               "composite reproduces: runs whole on rank 0");
            continue;
        }
        const IndexedLink* in = meshInput(i);
        if (!in)
            continue;
        chain.cuts.push_back({i, "mesh", false});
        // Up through the stages that map each face on their own and feed only this chain.
        for (int u = in->from;;) {
            const GraphNode& up = graph.nodes[size_t(u)];
            const bool local = faceLocalTypes().count(up.type) > 0;
            const bool conditional = conditionalType(up.type);
            const IndexedLink* upIn = meshInput(u);
            if ((!local && !conditional) || !plan.runs[size_t(u)] ||
                links.outgoing[size_t(u)].size() != 1 || probed.count(up.id) || !upIn)
                break;
            chain.cuts.insert(chain.cuts.begin(), {u, "mesh", conditional});
            if (conditional)
                break; // what is above a conditional cut must stay whole when it declines
            u = upIn->from;
        }
        // Above the first cut: up through per-vertex stages to a source that makes shares.
        if (ranks > 1)
            for (int u = meshInput(chain.cuts.front().node)->from;;) {
                const GraphNode& up = graph.nodes[size_t(u)];
                const NodeDecl* upDecl = registry.find(up.type);
                if (!upDecl || !plan.runs[size_t(u)] || links.outgoing[size_t(u)].size() != 1 ||
                    probed.count(up.id))
                    break;
                const Json params = effectiveParams(up, *upDecl);
                if (upDecl->faceShares) {
                    const FaceShareSupport support = upDecl->faceShares(params);
                    bool fits = support.shares && links.incoming[size_t(u)].empty();
                    for (int h : chain.haloPath) // an orientation walk needs the whole mesh
                        if (graph.nodes[size_t(h)].type == "geometry.normals" && !support.outward &&
                            effectiveParams(graph.nodes[size_t(h)],
                                            *registry.find(graph.nodes[size_t(h)].type))
                                .at("orient")
                                .get<bool>())
                            fits = false;
                    if (fits) {
                        chain.shareSource = u;
                        out.notes.push_back(label(u) +
                                            ": gives each rank its share of the faces, with the "
                                            "faces around it that the vertex normals need (dropped "
                                            "at the cut), before anything else runs; its counters "
                                            "are the whole mesh's");
                    } else {
                        chain.haloPath.clear();
                    }
                    break;
                }
                const IndexedLink* upIn = meshInput(u);
                if (!upIn || !haloSafe(up.type, params)) {
                    chain.haloPath.clear();
                    break;
                }
                chain.haloPath.insert(chain.haloPath.begin(), u);
                u = upIn->from;
            }
        if (chain.shareSource < 0)
            chain.haloPath.clear();
        out.chains.push_back(std::move(chain));
    }
    // Every rank runs what the composited nodes read, and those nodes.
    std::vector<int> stack;
    for (const auto& chain : out.chains)
        stack.push_back(chain.visibility);
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        if (out.everyRank[size_t(v)])
            continue;
        out.everyRank[size_t(v)] = true;
        for (const IndexedLink& in : links.incoming[size_t(v)])
            stack.push_back(in.from);
    }
    if (ranks > 1 && out.chains.empty())
        out.notes.push_back("no visibility stage to composite: the whole graph runs on rank 0");
    return out;
}

} // namespace rf
