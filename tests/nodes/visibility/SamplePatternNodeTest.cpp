// scene.camera's sample_pattern rotated through graphs/tradeoff_antialiasing.json: drawn by
// visibility.zbuffer in N² passes, the same bytes for 1 and 2 threads, and refused, with a
// message, where it cannot be drawn.
#include "core/engine/Engine.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace rf {
namespace {

using json = nlohmann::ordered_json;

class SamplePatternNode : public test::TempDirTest {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    json graph(int n, const std::string& pattern) {
        std::ifstream in(RF_SOURCE_DIR "/graphs/tradeoff_antialiasing.json");
        json g = json::parse(in);
        g["nodes"]["camera"]["params"]["supersample"] = n;
        g["nodes"]["camera"]["params"]["sample_pattern"] = pattern;
        return g;
    }

    /// Runs `g`; the messages of the diagnostics, if any, else "".
    std::string run(const json& g, int threads, RunResult* result = nullptr) {
        std::vector<Diagnostic> diagnostics;
        Graph parsed = loadGraph(writeFile("g.json", g.dump(1)), diagnostics);
        validateGraph(parsed, registry_, diagnostics);
        std::string messages;
        for (const auto& d : diagnostics)
            messages += d.str() + "\n";
        if (!messages.empty())
            return messages;
        Plan plan = planGraph(parsed, registry_, {"resolve.framebuffer"}, false, diagnostics);
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        exec.threads = threads;
        try {
            RunResult r = executeGraph(parsed, registry_, plan, exec);
            if (result)
                *result = std::move(r);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }

    static const Framebuffer& picture(const RunResult& r) {
        return *std::dynamic_pointer_cast<const Framebuffer>(r.values.at("resolve.framebuffer"));
    }

    static Registry registry_;
};
Registry SamplePatternNode::registry_;

TEST_F(SamplePatternNode, TheZBufferDrawsTheRotatedGridInPasses) {
    RunResult ordered, one, two;
    ASSERT_EQ(run(graph(4, "ordered"), 1, &ordered), "");
    ASSERT_EQ(run(graph(4, "rotated"), 1, &one), "");
    ASSERT_EQ(run(graph(4, "rotated"), 2, &two), "");
    EXPECT_EQ(picture(one).color, picture(two).color);
    EXPECT_EQ(picture(one).primId, picture(two).primId);
    EXPECT_NE(picture(one).color, picture(ordered).color); // the samples moved
    // The same triangles come in either way: counted once, not once per pass.
    double orderedIn = -1;
    for (const NodeRun& n : ordered.nodes)
        if (n.id == "visibility")
            orderedIn = n.counters.at("triangles_in");
    for (const NodeRun& n : one.nodes)
        if (n.id == "visibility") {
            EXPECT_EQ(n.counters.at("sample_passes"), 16.0);
            EXPECT_GT(orderedIn, 0.0);
            EXPECT_EQ(n.counters.at("triangles_in"), orderedIn);
        }
}

TEST_F(SamplePatternNode, RefusesWhatCannotDrawIt) {
    EXPECT_NE(run(graph(3, "rotated"), 1).find("power of two"), std::string::npos);
    json g = graph(4, "rotated");
    g["nodes"]["visibility"]["params"]["gbuffer"] = true;
    EXPECT_NE(run(g, 1).find("ordered sample grid only"), std::string::npos);
    g = graph(4, "rotated");
    g["nodes"]["visibility"]["type"] = "visibility.painter";
    EXPECT_NE(run(g, 1).find("drawn by visibility.zbuffer only"), std::string::npos);
    // One sample per pixel: the pattern is the pixel centre either way.
    EXPECT_EQ(run(graph(1, "rotated"), 1), "");
}

} // namespace
} // namespace rf
