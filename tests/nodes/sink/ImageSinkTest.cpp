// sink.image through the engine: colour written linear (round(255·c), as GL writes) unless
// `srgb` asks for the sRGB transfer function; depth and id planes are never encoded.
#include "core/engine/Engine.h"
#include "core/io/Png.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

namespace rf {
namespace {

class ImageSinkTest : public test::TempDirTest {
protected:
    void SetUp() override {
        TempDirTest::SetUp();
        loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so");
        // A 4×1 framebuffer of known linear greys: 0, 0.001, 0.5, 1.
        NodeDecl source;
        source.type = "test.greys";
        source.outputs = {outPort("fb", "framebuffer", "four greys")};
        source.execute = [](NodeContext& ctx) {
            auto fb = std::make_shared<Framebuffer>(4, 1, Vec3f(0.0f));
            const float greys[4] = {0.0f, 0.001f, 0.5f, 1.0f};
            for (int i = 0; i < 4; ++i) {
                fb->color[size_t(i)] = Vec3f(greys[i]);
                fb->depth[size_t(i)] = 0.25 * i;
                fb->primId[size_t(i)] = i;
            }
            ctx.setOutput("fb", fb);
        };
        registry_.add(source);
    }

    /// Runs greys → sink.image with `params` and returns the PNG's red channel.
    std::vector<int> red(const std::string& params) {
        std::vector<Diagnostic> diagnostics;
        Graph graph = parseGraph(parseLocatedJson(R"({"format": "rasterflow/1",
          "nodes": {"g": {"type": "test.greys"},
                    "image": {"type": "sink.image", "params": )" +
                                                      params +
                                                      R"(}},
          "links": [["g.fb", "image.image"]]})",
                                                  "sink.json"),
                                 diagnostics);
        validateGraph(graph, registry_, diagnostics);
        EXPECT_TRUE(diagnostics.empty()) << (diagnostics.empty() ? "" : diagnostics[0].str());
        Plan plan = planGraph(graph, registry_, {}, false, diagnostics);
        ExecOptions exec;
        exec.outputDir = tmp_;
        executeGraph(graph, registry_, plan, exec);
        Image image = readPng(tmp_ / "image.png");
        std::vector<int> out;
        for (int i = 0; i < image.width; ++i)
            out.push_back(image.rgba[size_t(i) * 4]);
        return out;
    }

    Registry registry_;
};

TEST_F(ImageSinkTest, ColourIsLinearByDefault) {
    // round(255·c): 0.255 → 0, 127.5 → 128.
    EXPECT_EQ(red("{}"), (std::vector<int>{0, 0, 128, 255}));
    EXPECT_EQ(red(R"({"srgb": false})"), (std::vector<int>{0, 0, 128, 255}));
}

TEST_F(ImageSinkTest, SrgbAppliesTheTransferFunctionBeforeQuantising) {
    // 0.001 → 12.92 · 0.001 = 0.01292 → 3.29 → 3; 0.5 → 0.7353570 → 187.52 → 188.
    EXPECT_EQ(red(R"({"srgb": true})"), (std::vector<int>{0, 3, 188, 255}));
}

TEST_F(ImageSinkTest, SrgbLeavesTheDepthAndIdPlanesAloneAndIsNotReadThere) {
    EXPECT_EQ(red(R"({"buffer": "overflow", "srgb": true})"), (std::vector<int>{0, 3, 188, 255}));
    std::vector<Diagnostic> diagnostics;
    Graph graph = parseGraph(parseLocatedJson(R"({"format": "rasterflow/1",
      "nodes": {"g": {"type": "test.greys"},
                "image": {"type": "sink.image", "params": {"buffer": "depth", "srgb": true}}},
      "links": [["g.fb", "image.image"]]})",
                                              "depth.json"),
                             diagnostics);
    validateGraph(graph, registry_, diagnostics);
    ASSERT_EQ(diagnostics.size(), 1u);
    EXPECT_EQ(diagnostics[0].str(),
              "depth.json:3:79: error: node \"image\": param \"srgb\" is not read: only read "
              "when buffer is \"color\" or \"overflow\" (buffer is \"depth\")");
}

} // namespace
} // namespace rf
