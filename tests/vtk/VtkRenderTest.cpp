// The viewer's screenshots (run under xvfb-run by ctest): written, not blank, and different
// for different stages.
#include "core/io/Png.h"
#include "tests/cli/RunProcess.h"

#include "tests/Requires.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>

namespace {

namespace fs = std::filesystem;
using rf::test::describe;
using rf::test::rasterflow;

const std::string kDefault = "graphs/default.json";

class VtkRenderTest : public rf::test::TempDirTest {
protected:
    void SetUp() override {
        RF_REQUIRE(!std::getenv("RF_NO_XVFB"), "xvfb-run not found: install xvfb (and xauth) to "
                                               "run the rendering tests headless");
        RF_REQUIRE(std::getenv("DISPLAY"), "no X display: run this suite under xvfb-run -a");
        TempDirTest::SetUp();
    }
};

size_t distinctColors(const rf::Image& image) {
    std::set<uint32_t> colors;
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4)
        colors.insert(uint32_t(image.rgba[i]) << 16 | uint32_t(image.rgba[i + 1]) << 8 |
                      image.rgba[i + 2]);
    return colors.size();
}

/// Fraction of pixels whose colour differs by more than 8 in some channel.
double differingFraction(const rf::Image& a, const rf::Image& b) {
    if (a.width != b.width || a.height != b.height)
        return 1.0;
    size_t differ = 0;
    for (size_t i = 0; i + 3 < a.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c)
            if (std::abs(int(a.rgba[i + size_t(c)]) - int(b.rgba[i + size_t(c)])) > 8) {
                ++differ;
                break;
            }
    return double(differ) / double(a.rgba.size() / 4);
}

TEST_F(VtkRenderTest, InspectScreenshotIsWrittenAtTheAskedSizeAndIsNotBlank) {
    auto shot = tmp_ / "inspect.png";
    auto r = rasterflow({"inspect", kDefault, "--screenshot", shot.string(), "--size", "1200x400"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(rf::test::describe(r).find("mesh.mesh") != std::string::npos) << describe(r);
    rf::Image image = rf::readPng(shot);
    EXPECT_EQ(image.width, 1200);
    EXPECT_EQ(image.height, 400);
    EXPECT_GT(distinctColors(image), size_t(2000)) << "a blank or flat screenshot";
}

TEST_F(VtkRenderTest, ViewScreenshotsOfDifferentStagesDiffer) {
    auto run = rasterflow({"run", kDefault, "-q", "-o", (tmp_ / "run").string(), "--probe",
                           "mesh.mesh", "--probe", "projection.mesh", "--probe", "viewport.mesh",
                           "--probe", "visibility.framebuffer", "--probe", "camera.camera"});
    ASSERT_EQ(run.exitCode, 0) << describe(run);
    std::vector<std::string> files{"mesh.mesh.vtp", "projection.mesh.vtp", "viewport.mesh.vtp",
                                   "visibility.framebuffer.vti", "camera.camera.vtp"};
    std::vector<rf::Image> shots;
    for (auto& f : files) {
        SCOPED_TRACE(f);
        auto shot = tmp_ / (f + ".png");
        auto r = rasterflow({"view", (tmp_ / "run/probes" / f).string(), "--screenshot",
                             shot.string(), "--size", "480x360"});
        ASSERT_EQ(r.exitCode, 0) << describe(r);
        shots.push_back(rf::readPng(shot));
        EXPECT_EQ(shots.back().width, 480);
        EXPECT_GT(distinctColors(shots.back()), size_t(300)) << "blank screenshot";
    }
    for (size_t i = 0; i < shots.size(); ++i)
        for (size_t j = i + 1; j < shots.size(); ++j)
            EXPECT_GT(differingFraction(shots[i], shots[j]), 0.02)
                << files[i] << " and " << files[j] << " look the same";
    // The whole run folder (through run.pvd) in one window.
    auto folder = rasterflow({"view", (tmp_ / "run").string(), "--screenshot",
                              (tmp_ / "run.png").string(), "--size", "1200x400"});
    ASSERT_EQ(folder.exitCode, 0) << describe(folder);
    EXPECT_GT(distinctColors(rf::readPng(tmp_ / "run.png")), size_t(1000));
    // No world or camera space panel to draw the frustum in: the camera is a panel of its own,
    // last, after the stages in pipeline order.
    EXPECT_NE(folder.out.find(": mesh.mesh projection.mesh viewport.mesh visibility.framebuffer "
                              "camera.camera)"),
              std::string::npos)
        << folder.out;
}

TEST_F(VtkRenderTest, InspectOfSwappedStagesGivesADifferentPicture) {
    auto a = rasterflow(
        {"inspect", kDefault, "--screenshot", (tmp_ / "a.png").string(), "--size", "800x400"});
    auto b = rasterflow({"inspect", kDefault, "--set", "model.rotate_deg=[0,90,0]", "--screenshot",
                         (tmp_ / "b.png").string(), "--size", "800x400"});
    ASSERT_EQ(a.exitCode, 0) << describe(a);
    ASSERT_EQ(b.exitCode, 0) << describe(b);
    EXPECT_GT(differingFraction(rf::readPng(tmp_ / "a.png"), rf::readPng(tmp_ / "b.png")), 0.02);
}

// A graph with several sinks: --sink picks the branch shown; the others are named on stderr,
// and a wrong name is a bad input with the sinks listed.
TEST_F(VtkRenderTest, InspectShowsTheBranchOfTheSinkAsked) {
    const std::string graph = "graphs/shading_flat_gouraud_phong.json";
    auto flat = rasterflow({"inspect", graph, "--sink", "flat_image", "--screenshot",
                            (tmp_ / "flat.png").string(), "--size", "800x400"});
    ASSERT_EQ(flat.exitCode, 0) << describe(flat);
    EXPECT_NE(flat.out.find("flat_visibility.framebuffer"), std::string::npos) << flat.out;
    EXPECT_EQ(flat.out.find("phong_"), std::string::npos) << flat.out;
    EXPECT_NE(flat.err.find("the others (gouraud_image, phong_image) with --sink NODE"),
              std::string::npos)
        << flat.err;
    auto phong = rasterflow(
        {"inspect", graph, "--screenshot", (tmp_ / "phong.png").string(), "--size", "800x400"});
    ASSERT_EQ(phong.exitCode, 0) << describe(phong);
    EXPECT_NE(phong.out.find("phong_visibility.framebuffer"), std::string::npos) << phong.out;
    EXPECT_GT(differingFraction(rf::readPng(tmp_ / "flat.png"), rf::readPng(tmp_ / "phong.png")),
              0.005);
    auto wrong = rasterflow(
        {"inspect", graph, "--sink", "flat_imag", "--screenshot", (tmp_ / "never.png").string()});
    EXPECT_EQ(wrong.exitCode, 2) << describe(wrong);
    EXPECT_NE(wrong.err.find("--sink flat_imag: no such sink (did you mean \"flat_image\"?); "
                             "the graph's sinks: flat_image, gouraud_image, phong_image"),
              std::string::npos)
        << wrong.err;
    EXPECT_FALSE(fs::exists(tmp_ / "never.png"));
}

} // namespace
