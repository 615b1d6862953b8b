// Shared pieces of the bad-input catalogue: a fresh folder per test, graph files written into
// it, the rasterflow CLI run on them as a child process, and the checks every bad input must
// pass (exit 2, a message naming the input and the problem, no output folder left behind,
// no hang, no crash).
#pragma once

#include "tests/cli/RunProcess.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rf::test {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

inline bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// Seconds a single CLI run may take before it counts as a hang (sanitizer builds are slower).
constexpr int kHangSeconds = 60;

/// The smallest full pipeline with clipping (source.mesh → transform.model → view →
/// projection → clip.homogeneous → viewport → z-buffer → sink.image) with `mesh` params.
inline json meshPipeline(const json& meshParams, long long width = 32, long long height = 24) {
    return json{{"format", "rasterflow/1"},
                {"nodes",
                 {{"mesh", {{"type", "source.mesh"}, {"params", meshParams}}},
                  {"model", {{"type", "transform.model"}}},
                  {"camera",
                   {{"type", "scene.camera"}, {"params", {{"width", width}, {"height", height}}}}},
                  {"view", {{"type", "transform.view"}}},
                  {"projection", {{"type", "transform.projection"}}},
                  {"clip", {{"type", "clip.homogeneous"}}},
                  {"viewport", {{"type", "transform.viewport"}}},
                  {"visibility", {{"type", "visibility.zbuffer"}}},
                  {"image", {{"type", "sink.image"}, {"params", {{"file", "image.png"}}}}}}},
                {"links", json::array({json::array({"mesh.mesh", "model.mesh"}),
                                       json::array({"model.mesh", "view.mesh"}),
                                       json::array({"camera.camera", "view.camera"}),
                                       json::array({"view.mesh", "projection.mesh"}),
                                       json::array({"camera.camera", "projection.camera"}),
                                       json::array({"projection.mesh", "clip.mesh"}),
                                       json::array({"clip.mesh", "viewport.mesh"}),
                                       json::array({"camera.camera", "viewport.camera"}),
                                       json::array({"viewport.mesh", "visibility.mesh"}),
                                       json::array({"camera.camera", "visibility.camera"}),
                                       json::array({"visibility.framebuffer", "image.image"})})}};
}

class BadInputTest : public rf::test::TempDirTest {
protected:
    std::string writeGraph(const std::string& name, const json& graph) const {
        return writeFile(name, graph.dump(1));
    }

    /// Runs rasterflow with a hang timeout; records how long it took.
    ProcessResult cli(const std::vector<std::string>& args, int timeoutSeconds = kHangSeconds) {
        auto start = std::chrono::steady_clock::now();
        auto r = runProcess(rasterflowExe(), args, RF_SOURCE_DIR, timeoutSeconds);
        lastSeconds_ =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return r;
    }

    /// `rasterflow run GRAPH -o OUT` must exit 2 naming `inputName` and `problem` (both may be
    /// empty) and leave neither the output folder nor a staging folder.
    void expectRunRefused(const std::string& graph, const std::string& inputName,
                          const std::string& problem, const std::vector<std::string>& extra = {}) {
        const std::string out = tmp("out");
        std::vector<std::string> args{"run", graph, "-o", out, "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        auto r = cli(args);
        EXPECT_FALSE(r.timedOut) << describe(r);
        EXPECT_EQ(r.signal, 0) << describe(r);
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        EXPECT_TRUE(contains(r.err, "error")) << describe(r);
        if (!inputName.empty()) {
            EXPECT_TRUE(contains(r.err, inputName)) << "message does not name " << inputName << "\n"
                                                    << describe(r);
        }
        if (!problem.empty()) {
            EXPECT_TRUE(contains(r.err, problem)) << "message does not say '" << problem << "'\n"
                                                  << describe(r);
        }
        EXPECT_FALSE(contains(r.err, "AddressSanitizer")) << describe(r);
        EXPECT_FALSE(contains(r.err, "runtime error")) << describe(r);
        EXPECT_FALSE(fs::exists(out)) << "a refused run left " << out;
        for (auto& e : fs::directory_iterator(tmp_))
            EXPECT_FALSE(e.path().filename().string().starts_with("."))
                << "a refused run left the staging folder " << e.path();
    }

    /// `rasterflow run GRAPH -o OUT` must succeed and write OUT/image.png.
    ProcessResult expectRuns(const std::string& graph, const std::vector<std::string>& extra = {}) {
        const std::string out = tmp("out");
        std::vector<std::string> args{"run", graph, "-o", out, "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        auto r = cli(args);
        EXPECT_FALSE(r.timedOut) << describe(r);
        EXPECT_EQ(r.exitCode, 0) << describe(r);
        EXPECT_TRUE(fs::exists(fs::path(out) / "image.png")) << describe(r);
        return r;
    }

    double lastSeconds_ = 0;
};

} // namespace rf::test
