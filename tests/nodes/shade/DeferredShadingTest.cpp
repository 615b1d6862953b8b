// Shading after visibility: with the z-buffer's G-buffer, shadeGBuffer and shade.deferred give
// back every colour and overflow flag the z-buffer computed itself, byte for byte, for flat,
// Gouraud and Phong shading, with near-plane clipping (split triangles, one id for several
// screen triangles), 1 and 2 threads.
#include "core/engine/Engine.h"
#include "core/raster/SurfaceShader.h"
#include "core/shade/Deferred.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>

namespace rf {
namespace {

using json = nlohmann::ordered_json;

class DeferredShading : public test::TempDirTest {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    /// graphs/default.json with a near plane through the torus (clip.homogeneous between
    /// projection and viewport), lighting.shading = `shading`, the z-buffer with a G-buffer,
    /// and shade.deferred after it.
    json graph(const std::string& shading) {
        std::ifstream in(RF_SOURCE_DIR "/graphs/default.json");
        json g = json::parse(in);
        g["nodes"]["lighting"]["params"]["shading"] = shading;
        g["nodes"]["camera"]["params"]["near"] = 3.6;
        g["nodes"]["clip"] = {{"type", "clip.homogeneous"}};
        g["nodes"]["visibility"]["params"]["gbuffer"] = true;
        g["nodes"]["deferred"] = {{"type", "shade.deferred"}};
        json links = json::array();
        for (auto& l : g["links"])
            if (l[0] == "projection.mesh" && l[1] == "viewport.mesh") {
                links.push_back({"projection.mesh", "clip.mesh"});
                links.push_back({"clip.mesh", "viewport.mesh"});
            } else if (l[1] != "image.image") {
                links.push_back(l);
            }
        links.push_back({"visibility.framebuffer", "deferred.framebuffer"});
        links.push_back({"viewport.mesh", "deferred.mesh"});
        links.push_back({"deferred.framebuffer", "image.image"});
        g["links"] = links;
        return g;
    }

    RunResult run(const json& g, int threads) {
        std::vector<Diagnostic> diagnostics;
        Graph parsed = loadGraph(writeFile("g.json", g.dump(1)), diagnostics);
        validateGraph(parsed, registry_, diagnostics);
        Plan plan = planGraph(parsed, registry_,
                              {"deferred.framebuffer", "visibility.framebuffer", "viewport.mesh"},
                              false, diagnostics);
        for (const auto& d : diagnostics)
            ADD_FAILURE() << d.str();
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        exec.threads = threads;
        return executeGraph(parsed, registry_, plan, exec);
    }

    static Registry registry_;
};
Registry DeferredShading::registry_;

template <class T> bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST_F(DeferredShading, GivesTheZBuffersColoursBack) {
    for (const std::string shading : {"flat", "gouraud", "phong"})
        for (const int threads : {1, 2}) {
            SCOPED_TRACE(shading + ", " + std::to_string(threads) + " threads");
            const RunResult result = run(graph(shading), threads);
            auto drawn = std::dynamic_pointer_cast<const Framebuffer>(
                result.values.at("visibility.framebuffer"));
            auto deferred = std::dynamic_pointer_cast<const Framebuffer>(
                result.values.at("deferred.framebuffer"));
            auto mesh = std::dynamic_pointer_cast<const Mesh>(result.values.at("viewport.mesh"));
            ASSERT_TRUE(drawn && deferred && mesh);
            ASSERT_EQ(drawn->triangle.size(), drawn->primId.size());
            size_t covered = 0, split = 0;
            for (size_t i = 0; i < drawn->triangle.size(); ++i) {
                const int32_t t = drawn->triangle[i];
                EXPECT_EQ(t < 0, drawn->primId[i] < 0) << "pixel " << i;
                if (t < 0)
                    continue;
                ++covered;
                const int32_t id = mesh->faceIds.empty() ? t : int32_t(mesh->faceIds[size_t(t)]);
                EXPECT_EQ(id, drawn->primId[i]) << "pixel " << i;
                split += id != t;
            }
            EXPECT_GT(covered, 10000u);
            EXPECT_GT(split, 0u); // clipped triangles have an index of their own
            // shade.deferred's output: the same planes.
            EXPECT_TRUE(sameBytes(deferred->color, drawn->color));
            EXPECT_TRUE(sameBytes(deferred->overflow, drawn->overflow));
            EXPECT_TRUE(sameBytes(deferred->depth, drawn->depth));
            EXPECT_TRUE(sameBytes(deferred->primId, drawn->primId));
            // From scratch: colours and flags scrambled first, everything comes back.
            Framebuffer fb = *drawn;
            for (size_t i = 0; i < fb.color.size(); ++i)
                if (fb.triangle[i] >= 0) {
                    fb.color[i] = Vec3f(-7.0f);
                    fb.overflow[i] = 1;
                }
            DeferredCounters counters;
            shadeGBuffer(fb, *mesh, surfaceShader(*mesh), threads, counters);
            EXPECT_EQ(counters.shaded, covered);
            EXPECT_EQ(counters.empty, fb.color.size() - covered);
            EXPECT_TRUE(sameBytes(fb.color, drawn->color));
            EXPECT_TRUE(sameBytes(fb.overflow, drawn->overflow));
        }
}

TEST_F(DeferredShading, WithoutAGBufferItSaysSo) {
    json g = graph("phong");
    g["nodes"]["visibility"]["params"]["gbuffer"] = false;
    try {
        run(g, 1);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("\"gbuffer\": true"), std::string::npos) << e.what();
    }
    // A triangle index beyond the mesh is named.
    Framebuffer fb(2, 1);
    fb.triangle = {-1, 5};
    Mesh m;
    m.space = Space::Screen;
    DeferredCounters c;
    try {
        shadeGBuffer(fb, m, defaultFragmentShader(m), 1, c);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("triangle 5 at pixel (1, 0)"), std::string::npos)
            << e.what();
    }
}

} // namespace
} // namespace rf
