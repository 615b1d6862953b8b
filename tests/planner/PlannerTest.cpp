// The planner's rules: where a rule applies the image is byte-identical with and without
// --no-prune and stats.json shows the work skipped; where it does not apply, nothing is skipped.
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rf::test::describe;
using rf::test::rasterflow;
using rf::test::readText;

struct Runs {
    json pruned; ///< stats.json of the normal run
    json full;   ///< stats.json with --no-prune
    bool sameImage = false;
};

// Each test writes in its own folder: ctest runs tests in parallel, and two may run one graph.
class Planner : public rf::test::TempDirTest {};

Runs runBoth(const std::string& name, const fs::path& out,
             const std::vector<std::string>& extra = {}) {
    std::string graph = "tests/planner/graphs/" + name + ".json";
    Runs runs;
    for (bool noPrune : {false, true}) {
        std::string dir = (out / (noPrune ? "full" : "pruned")).string();
        std::vector<std::string> args{"run", graph, "-q", "-o", dir};
        args.insert(args.end(), extra.begin(), extra.end());
        if (noPrune)
            args.push_back("--no-prune");
        auto r = rasterflow(args);
        EXPECT_EQ(r.exitCode, 0) << describe(r);
        std::ifstream in(dir + "/stats.json");
        (noPrune ? runs.full : runs.pruned) = json::parse(in);
    }
    runs.sameImage = readText(out / "pruned" / "image.png") == readText(out / "full" / "image.png");
    return runs;
}

double counter(const json& stats, const std::string& node, const std::string& name) {
    return stats["nodes"][node]["counters"].value(name, -1.0);
}
bool shortcut(const json& stats, const std::string& node) {
    return stats["nodes"][node].contains("shortcut");
}

// The normal run took node's shortcut for `reason`, the --no-prune run did not, and the
// picture is the same.
void expectShortcut(const Runs& r, const std::string& node, const std::string& reason) {
    EXPECT_TRUE(r.sameImage);
    ASSERT_TRUE(shortcut(r.pruned, node));
    EXPECT_EQ(r.pruned["nodes"][node]["shortcut"], reason);
    EXPECT_FALSE(shortcut(r.full, node));
}

// stats.json of tests/planner/graphs/lit.json run into `out` with the `extra` arguments.
json litStats(const fs::path& out, const std::vector<std::string>& extra) {
    fs::remove_all(out);
    std::vector<std::string> args{"run", "tests/planner/graphs/lit.json", "-q", "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto run = rasterflow(args);
    EXPECT_EQ(run.exitCode, 0) << describe(run);
    std::ifstream in(out / "stats.json");
    return json::parse(in);
}

TEST_F(Planner, AmbientOnlySkipsNormalsAndPerPixelLighting) {
    Runs r = runBoth("ambient_only", tmp_);
    EXPECT_TRUE(r.sameImage);
    EXPECT_TRUE(shortcut(r.pruned, "normals"));
    EXPECT_TRUE(shortcut(r.pruned, "lighting"));
    // One evaluation per face (icosphere level 2: 320 faces), none per pixel.
    EXPECT_EQ(counter(r.pruned, "lighting", "evaluations"), 320);
    EXPECT_EQ(counter(r.pruned, "visibility", "pixel_lighting_evaluations"), 0);
    // The full pipeline lights every covered pixel.
    EXPECT_FALSE(shortcut(r.full, "lighting"));
    EXPECT_GT(counter(r.full, "visibility", "pixel_lighting_evaluations"), 320);
}

TEST_F(Planner, LitSceneIsNotShortCut) {
    Runs r = runBoth("lit", tmp_);
    EXPECT_TRUE(r.sameImage);
    EXPECT_FALSE(shortcut(r.pruned, "normals"));
    EXPECT_FALSE(shortcut(r.pruned, "lighting"));
    EXPECT_GT(counter(r.pruned, "lighting", "specular_terms"), 0);
}

// The icosphere comes with normals; geometry.normals (compute: both) computes them anew, so
// the model transform does not transform them, and the picture is the same.
TEST_F(Planner, NormalsTheNextStageComputesAreNotTransformed) {
    expectShortcut(runBoth("lit", tmp_), "model",
                   "vertex normals not transformed: geometry.normals computes them anew");
}

// Where the normals node keeps the vertex normals (compute: face), or a probe reads the model's
// mesh, they are transformed.
TEST_F(Planner, NormalsThatAreReadAfterTheModelAreTransformed) {
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{"--set", "normals.compute=face"},
          std::vector<std::string>{"--probe", "model.mesh"}}) {
        const json stats = litStats(tmp_ / "run", extra);
        EXPECT_FALSE(shortcut(stats, "model")) << extra[1];
        EXPECT_EQ(counter(stats, "model", "vertices"), 162) << extra[1];
    }
}

// After the view, the projection, the clipper and the viewport carry the camera-space normals
// to a z-buffer, which never reads them: the view does not make them, and the picture is the
// same.
TEST_F(Planner, NormalsNothingAfterTheViewReadsAreNotTransformed) {
    expectShortcut(runBoth("lit", tmp_), "view",
                   "normals not transformed: nothing after the view reads them");
}

// A probe on the view's mesh, or on any mesh after it, reads the normals: they are transformed.
TEST_F(Planner, NormalsAProbeReadsAfterTheViewAreTransformed) {
    for (const char* probe : {"view.mesh", "projection.mesh", "viewport.mesh"}) {
        const json stats = litStats(tmp_ / "run", {"--probe", probe});
        EXPECT_FALSE(shortcut(stats, "view")) << probe;
        EXPECT_EQ(counter(stats, "view", "vertices"), 162) << probe;
    }
}

// The colour picture reads no other plane of the framebuffer: the z-buffer's depth, ids and
// overflow flags are not copied into it, and the picture is the same.
TEST_F(Planner, FramebufferPlanesNothingAfterTheVisibilityReadsAreNotWritten) {
    expectShortcut(runBoth("lit", tmp_), "visibility",
                   "planes not written: nothing after the visibility reads depth, primitive id, "
                   "overflow");
}

// The depth picture reads depth and ids (stretched over the pixels an id marks), the id
// picture the ids, the overflow picture the flags, a raw file depth and ids: those are written,
// the same bytes as without the rule. A probe reads every plane.
TEST_F(Planner, FramebufferPlanesThatAreReadAreWritten) {
    const std::pair<const char*, const char*> cases[] = {
        {"image.buffer=depth", "overflow"},
        {"image.buffer=id", "depth, overflow"},
        {"image.buffer=overflow", "depth, primitive id"},
        {"image.raw=true", "overflow"},
    };
    for (const auto& [set, left] : cases) {
        const fs::path out = tmp_ / set;
        const Runs r = runBoth("lit", out, {"--set", set});
        expectShortcut(r, "visibility",
                       std::string("planes not written: nothing after the visibility reads ") +
                           left);
        if (std::string(set) == "image.raw=true") {
            const std::string raw = readText(out / "pruned" / "image.png.raw");
            EXPECT_GT(raw.size(), size_t(1000));
            EXPECT_TRUE(raw == readText(out / "full" / "image.png.raw"));
        }
    }
    const json probed = litStats(tmp_ / "probe", {"--probe", "visibility.framebuffer"});
    EXPECT_FALSE(shortcut(probed, "visibility"));
}

TEST_F(Planner, NoSpecularMaterialEvaluatesNoSpecularTerm) {
    Runs r = runBoth("no_specular", tmp_);
    EXPECT_TRUE(r.sameImage);
    EXPECT_EQ(counter(r.pruned, "lighting", "specular_terms"), 0);
    EXPECT_GT(counter(r.pruned, "lighting", "diffuse_terms"), 0);
    EXPECT_EQ(r.pruned["nodes"]["lighting"]["notes"][0],
              "every material has ks = 0: no specular term evaluated");
}

TEST_F(Planner, MeshInsideTheVolumeIsNotClipped) {
    Runs r = runBoth("inside", tmp_);
    EXPECT_TRUE(r.sameImage);
    EXPECT_TRUE(shortcut(r.pruned, "clip"));
    EXPECT_EQ(counter(r.pruned, "clip", "trivially_accepted"), 320);
    EXPECT_FALSE(shortcut(r.full, "clip"));
}

TEST_F(Planner, MeshCrossingTheVolumeIsClipped) {
    Runs r = runBoth("straddles", tmp_);
    EXPECT_TRUE(r.sameImage);
    EXPECT_FALSE(shortcut(r.pruned, "clip"));
    EXPECT_GT(counter(r.pruned, "clip", "clipped"), 0);
}

TEST_F(Planner, MeshOutsideTheVolumeDrawsNothing) {
    Runs r = runBoth("outside", tmp_);
    EXPECT_TRUE(r.sameImage);
    EXPECT_TRUE(shortcut(r.pruned, "clip"));
    EXPECT_EQ(counter(r.pruned, "clip", "primitives_out"), 0);
    EXPECT_EQ(counter(r.pruned, "visibility", "rasterized"), 0);
    EXPECT_EQ(counter(r.pruned, "visibility", "triangles_in"), 0);
}

TEST_F(Planner, CulledTrianglesNeverReachTheRasterizer) {
    Runs r = runBoth("culled", tmp_);
    EXPECT_TRUE(r.sameImage);
    double culled = counter(r.pruned, "visibility", "culled");
    EXPECT_GT(culled, 0);
    EXPECT_EQ(counter(r.pruned, "visibility", "rasterized") + culled +
                  counter(r.pruned, "visibility", "degenerate") +
                  counter(r.pruned, "visibility", "offscreen"),
              counter(r.pruned, "visibility", "triangles_in"));
}

} // namespace
