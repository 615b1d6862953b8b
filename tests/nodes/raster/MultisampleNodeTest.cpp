// filter.resolve's shading per_pixel on graphs/tradeoff_antialiasing.json: the same bytes as
// supersampling on its flat-shaded scene, one shader call per pixel per triangle, the same
// bytes with the z-buffer's per-sample colouring off, for 1 and 2 threads.
#include "core/engine/Engine.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>

namespace rf {
namespace {

using json = nlohmann::ordered_json;

class MultisampleNode : public test::TempDirTest {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    /// graphs/tradeoff_antialiasing.json at `n` samples per axis, lighting.shading =
    /// `shading`; multisampled (the z-buffer's G-buffer, resolve.shading per_pixel) when
    /// `msaa`, the z-buffer colouring its samples when `shadeSamples`.
    json graph(int n, const std::string& shading, bool msaa, bool shadeSamples = true) {
        std::ifstream in(RF_SOURCE_DIR "/graphs/tradeoff_antialiasing.json");
        json g = json::parse(in);
        g["nodes"]["camera"]["params"]["supersample"] = n;
        g["nodes"]["lighting"]["params"]["shading"] = shading;
        if (msaa) {
            g["nodes"]["visibility"]["params"]["gbuffer"] = true;
            g["nodes"]["visibility"]["params"]["shade"] = shadeSamples;
            g["nodes"]["resolve"]["params"]["shading"] = "per_pixel";
        }
        return g;
    }

    RunResult run(const json& g, int threads) {
        std::vector<Diagnostic> diagnostics;
        Graph parsed = loadGraph(writeFile("g.json", g.dump(1)), diagnostics);
        validateGraph(parsed, registry_, diagnostics);
        Plan plan = planGraph(parsed, registry_, {"resolve.framebuffer"}, false, diagnostics);
        for (const auto& d : diagnostics)
            ADD_FAILURE() << d.str();
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        exec.threads = threads;
        return executeGraph(parsed, registry_, plan, exec);
    }

    static const Framebuffer& picture(const RunResult& r) {
        return *std::dynamic_pointer_cast<const Framebuffer>(r.values.at("resolve.framebuffer"));
    }
    static const NodeRun& node(const RunResult& r, const std::string& id) {
        for (const NodeRun& n : r.nodes)
            if (n.id == id)
                return n;
        throw std::runtime_error("no node " + id);
    }

    static Registry registry_;
};
Registry MultisampleNode::registry_;

template <class T> bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST_F(MultisampleNode, FlatSceneGivesSupersamplingsBytes) {
    for (const int threads : {1, 2}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const RunResult ss = run(graph(4, "flat", false), threads);
        const RunResult ms = run(graph(4, "flat", true), threads);
        const RunResult unshaded = run(graph(4, "flat", true, false), threads);
        for (const RunResult* r : {&ms, &unshaded}) {
            EXPECT_TRUE(sameBytes(picture(*r).color, picture(ss).color));
            EXPECT_TRUE(sameBytes(picture(*r).depth, picture(ss).depth));
            EXPECT_TRUE(sameBytes(picture(*r).primId, picture(ss).primId));
            EXPECT_TRUE(sameBytes(picture(*r).overflow, picture(ss).overflow));
        }
        const auto& c = node(ms, "resolve").counters;
        EXPECT_EQ(c.at("samples"), 320.0 * 240 * 16);
        EXPECT_GT(c.at("covered_samples"), 100000.0);
        // One evaluation per pixel per triangle: between the covered pixels and their samples.
        EXPECT_GT(c.at("shaded_evaluations"), c.at("covered_samples") / 16);
        EXPECT_LT(c.at("shaded_evaluations"), c.at("covered_samples") / 8);
    }
}

TEST_F(MultisampleNode, PhongLightsEachPixelOnceWhetherTheSamplesAreColouredOrNot) {
    for (const int threads : {1, 2}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const RunResult shaded = run(graph(4, "phong", true, true), threads);
        const RunResult unshaded = run(graph(4, "phong", true, false), threads);
        EXPECT_TRUE(sameBytes(picture(unshaded).color, picture(shaded).color));
        EXPECT_TRUE(sameBytes(picture(unshaded).overflow, picture(shaded).overflow));
        // Per-sample lighting in the z-buffer only when it colours its samples.
        EXPECT_EQ(node(unshaded, "visibility").counters.at("pixel_lighting_evaluations"), 0.0);
        EXPECT_EQ(node(shaded, "visibility").counters.at("pixel_lighting_evaluations"),
                  node(shaded, "resolve").counters.at("covered_samples"));
        const auto& c = node(unshaded, "resolve").counters;
        EXPECT_EQ(c.at("pixel_lighting_evaluations"), c.at("shaded_evaluations"));
        EXPECT_LT(c.at("shaded_evaluations"), c.at("covered_samples") / 8);
    }
}

TEST_F(MultisampleNode, PerPixelShadingNeedsTheGBuffer) {
    json g = graph(2, "flat", true);
    g["nodes"]["visibility"]["params"].erase("gbuffer");
    g["nodes"]["visibility"]["params"].erase("shade");
    try {
        run(g, 1);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("\"gbuffer\": true"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace rf
