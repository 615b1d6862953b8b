// Mesa as a second opinion: scenes rendered by RasterFlow and by Mesa's fixed-function GL
// (OSMesa) from the same world-space triangles, camera, light and material. The visible face
// must agree on at least 99.99 % of the pixels (background included), and where both show the
// same face of a Gouraud-lit scene with Blinn's N·H (GL's model) the 8-bit colour must agree
// within 1/255. RasterFlow runs with fill_rule opengl, GL's tie rule. The pixels that still
// differ are on edges, where the two disagree about which triangle covers a centre that
// float32 vertices (GL's) and float64 ones (RasterFlow's) put on different sides of an edge.
#include "../../bench/GlPeer.h"

#include "core/io/Png.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

namespace rf {
namespace {

Registry& registry() {
    static Registry r = [] {
        Registry reg;
        loadPlugin(reg, RF_BIN_DIR "/rfplugin_nodes.so");
        loadPlugin(reg, RF_BIN_DIR "/rfplugin_bench.so");
        return reg;
    }();
    return r;
}

GraphNode& node(Graph& graph, const std::string& id) {
    for (GraphNode& n : graph.nodes)
        if (n.id == id)
            return n;
    throw InputError("no node " + id);
}

struct Agreement {
    size_t pixels = 0, idAgree = 0, sameFace = 0, colourWithin1 = 0;
    int worstColour = 0;
};

// Renders `scene` (a file in bench/scenes) at 960×540, changed by `edit`, through both.
Agreement renderBoth(const std::string& scene, const std::function<void(Graph&)>& edit) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = loadGraph(std::string(RF_SOURCE_DIR) + "/bench/scenes/" + scene, diagnostics);
    throwIfAny(diagnostics);
    node(graph, "camera").params["width"] = 960;
    node(graph, "camera").params["height"] = 540;
    node(graph, "visibility").params["fill_rule"] = "opengl";
    edit(graph);
    validateGraph(graph, registry(), diagnostics);
    throwIfAny(diagnostics);

    std::vector<std::string> probes;
    const Graph noSinks = glpeer::withoutSinks(registry(), graph, probes);
    ExecOptions options;
    options.outputDir = std::filesystem::temp_directory_path();
    const RunResult run = glpeer::execute(registry(), noSinks, probes, options);
    auto fb = std::dynamic_pointer_cast<const Framebuffer>(run.values.at(probes.at(0)));
    if (!fb)
        throw RunError(scene + ": the sink does not read a framebuffer");
    const Image rfImage = imageFromFramebuffer(*fb, FramebufferPlane::Color);

    const glpeer::PeerScene peer = glpeer::peerScene(registry(), graph);
    glpeer::OsMesa gl(peer.camera.width, peer.camera.height);
    glpeer::glFrame(glpeer::setUpGl(peer));
    glpeer::glCheck("drawing");
    const std::vector<uint8_t> glColour = glpeer::topDown(gl);
    const std::vector<int32_t> glIds = glpeer::drawFaceIds(peer, gl);

    Agreement a;
    a.pixels = fb->primId.size();
    const bool compareColour = peer.shading == "gouraud" && peer.model == "blinn";
    for (size_t i = 0; i < a.pixels; ++i) {
        if (fb->primId[i] != glIds[i])
            continue;
        ++a.idAgree;
        if (fb->primId[i] < 0 || !compareColour)
            continue;
        ++a.sameFace;
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(rfImage.rgba[4 * i + size_t(c)]) -
                                             int(glColour[4 * i + size_t(c)])));
        a.colourWithin1 += worst <= 1;
        a.worstColour = std::max(a.worstColour, worst);
    }
    std::printf("%s: ids agree on %zu of %zu pixels (%.4f %%); same face %zu, colour within "
                "1/255 on %zu, worst %d/255\n",
                scene.c_str(), a.idAgree, a.pixels, 100.0 * double(a.idAgree) / double(a.pixels),
                a.sameFace, a.colourWithin1, a.worstColour);
    return a;
}

void expectAgreement(const Agreement& a, bool colour) {
    EXPECT_GE(double(a.idAgree), 0.9999 * double(a.pixels));
    if (colour) {
        EXPECT_GT(a.sameFace, a.pixels / 20); // the scene is not mostly background
        EXPECT_EQ(a.colourWithin1, a.sameFace);
    }
}

TEST(MesaAgreement, CulledSphere) {
    expectAgreement(renderBoth("sphere82k.json", [](Graph&) {}), true);
}

TEST(MesaAgreement, TiltedGridPartlyOffScreen) {
    expectAgreement(renderBoth("grid131k.json", [](Graph&) {}), true);
}

TEST(MesaAgreement, OverdrawnSoup) {
    expectAgreement(renderBoth("soup100k.json", [](Graph&) {}), true);
}

TEST(MesaAgreement, GridCrossingTheNearPlane) {
    // The grid reaches to 1.9 from the eye; a near plane at 2.6 cuts off its lower part.
    expectAgreement(
        renderBoth("grid131k.json", [](Graph& g) { node(g, "camera").params["near"] = 2.6; }),
        true);
}

TEST(MesaAgreement, FlatShadedSphereShowsTheSameFaces) {
    // Flat shading lights each face once in RasterFlow and at its last vertex in GL, so only
    // the faces are compared.
    expectAgreement(renderBoth("sphere82k.json",
                               [](Graph& g) { node(g, "lighting").params["shading"] = "flat"; }),
                    false);
}

} // namespace
} // namespace rf
