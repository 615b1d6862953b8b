// Viewports of 0×0, 1×1 and 100000×100000: the first is refused naming the param, the second
// renders one correct pixel, the third is refused with a message about memory before
// anything is allocated. The same for raster.lines, which sizes its own framebuffer.
#include "tests/bad-input/BadInput.h"

#include "core/io/Png.h"

namespace rf::test {
namespace {

class BadInputViewport : public BadInputTest {};

TEST_F(BadInputViewport, ZeroByZeroIsRefusedNamingWidthAndHeight) {
    const std::string graph = writeGraph("g.json", meshPipeline({{"shape", "cube"}}, 0, 0));
    expectRunRefused(graph, "param \"width\": expected integer >= 1, got 0", "");
    expectRunRefused(graph, "param \"height\": expected integer >= 1, got 0", "");
}

TEST_F(BadInputViewport, OneByOneRendersThePixelAtTheCentre) {
    // A cube of size 2 seen from z = 5 covers the centre of the view; the one pixel's centre
    // is the centre of the view, so it shows the cube, not the background.
    const std::string graph = writeGraph("g.json", meshPipeline({{"shape", "cube"}}, 1, 1));
    expectRuns(graph);
    Image image = readPng(tmp("out/image.png"));
    ASSERT_EQ(image.width, 1);
    ASSERT_EQ(image.height, 1);
    // Background is (0.06, 0.06, 0.08) → (15, 15, 20); the unlit cube is not.
    EXPECT_FALSE(image.rgba[0] == 15 && image.rgba[1] == 15 && image.rgba[2] == 20);

    // Off to the side, nothing covers the pixel centre: background.
    fs::remove_all(tmp("out"));
    expectRuns(graph, {"--set", "camera.target=[100, 0, 0]"});
    image = readPng(tmp("out/image.png"));
    EXPECT_EQ(int(image.rgba[0]), 15);
    EXPECT_EQ(int(image.rgba[1]), 15);
    EXPECT_EQ(int(image.rgba[2]), 20);
}

TEST_F(BadInputViewport, HundredThousandSquaredIsRefusedWithAMessageAboutMemory) {
    const std::string graph =
        writeGraph("g.json", meshPipeline({{"shape", "cube"}}, 100000, 100000));
    expectRunRefused(graph, "viewport 100000x100000", "MiB of framebuffer memory");
    // validate says the same without running anything.
    auto r = cli({"validate", graph});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "memory")) << describe(r);
    // Long and thin is fine as long as it fits: 100000×1 renders.
    fs::remove_all(tmp("out"));
    expectRuns(writeGraph("thin.json", meshPipeline({{"shape", "cube"}}, 100000, 1)));
}

TEST_F(BadInputViewport, HugeIntegersAreRefusedNotWrapped) {
    // 2^32 + 1 would wrap to 1 in a 32-bit int.
    const std::string graph =
        writeGraph("g.json", meshPipeline({{"shape", "cube"}}, 4294967297LL, 1));
    expectRunRefused(graph, "camera", "");
}

json linesGraph(int width, int height) {
    return json{
        {"format", "rasterflow/1"},
        {"nodes",
         {{"lines",
           {{"type", "source.lines"},
            {"params", {{"segments", json::array({json{{"from", {0, 0}}, {"to", {10, 10}}}})}}}}},
          {"raster",
           {{"type", "raster.lines"}, {"params", {{"width", width}, {"height", height}}}}},
          {"image", {{"type", "sink.image"}}}}},
        {"links", json::array({json::array({"lines.lines", "raster.lines"}),
                               json::array({"raster.framebuffer", "image.image"})})}};
}

TEST_F(BadInputViewport, LinesFramebufferTooLargeIsRefusedWithAMessageAboutMemory) {
    // 16384² passes each param's range but is 256 Mpixels: refused before allocating.
    const std::string graph = writeGraph("g.json", linesGraph(16384, 16384));
    expectRunRefused(graph, "raster", "memory");
    fs::remove_all(tmp("out"));
    expectRuns(writeGraph("ok.json", linesGraph(1, 1)));
}

} // namespace
} // namespace rf::test
