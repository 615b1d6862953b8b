// The memory estimate made before a run: the procedural shapes' counts as the generators make
// them, an upper bound on the bytes the run's values really hold, and the budget refusing a
// graph up front with the estimate (exit 2, nothing written); an allocation failure beyond
// it stays a located error under an address-space limit.
#include "core/engine/Engine.h"
#include "core/engine/MemoryEstimate.h"

#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rf {
namespace {

using json = nlohmann::ordered_json;

class MemoryEstimateTest : public test::TempDirTest {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    struct Prepared {
        Graph graph;
        Plan plan;
    };
    Prepared prepare(const std::string& file, const std::vector<std::string>& sets = {}) {
        std::vector<Diagnostic> diagnostics;
        Prepared p{loadGraph(file, diagnostics), {}};
        for (auto& s : sets)
            applySet(p.graph, s, diagnostics);
        validateGraph(p.graph, registry_, diagnostics);
        p.plan = planGraph(p.graph, registry_, {}, false, diagnostics);
        for (const auto& d : diagnostics)
            ADD_FAILURE() << d.str();
        return p;
    }
    /// The source's mesh as the generator made it, and the estimate's bytes for that node.
    std::pair<std::shared_ptr<const Mesh>, double> sourceOnly(const json& params) {
        const json graph{{"format", "rasterflow/1"},
                         {"nodes", {{"mesh", {{"type", "source.mesh"}, {"params", params}}}}},
                         {"links", json::array()}};
        Prepared p = prepare(writeFile("g.json", graph.dump(1)));
        p.plan = planGraph(p.graph, registry_, {"mesh.mesh"}, false, diagnostics_);
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        RunResult result = executeGraph(p.graph, registry_, p.plan, exec);
        const MemoryEstimate estimate = estimateMemory(p.graph, registry_, p.plan);
        return {std::dynamic_pointer_cast<const Mesh>(result.values.at("mesh.mesh")),
                estimate.bytes};
    }

    static Registry registry_;
    std::vector<Diagnostic> diagnostics_;
};
Registry MemoryEstimateTest::registry_;

TEST_F(MemoryEstimateTest, ProceduralShapesAreCountedAsTheGeneratorsMakeThem) {
    for (const json& params :
         {json{{"shape", "cube"}}, json{{"shape", "icosphere"}, {"level", 0}},
          json{{"shape", "icosphere"}, {"level", 5}}, json{{"shape", "grid"}, {"n", 37}},
          json{{"shape", "torus"}, {"segments", {30, 11}}},
          json{{"shape", "soup"}, {"count", 777}}}) {
        SCOPED_TRACE(params.dump());
        auto [mesh, bytes] = sourceOnly(params);
        ASSERT_TRUE(mesh);
        const double exact = double(mesh->vertexCount()) * kMeshBytesPerVertex +
                             double(mesh->triangleCount()) * kMeshBytesPerTriangle;
        EXPECT_EQ(bytes, exact) << mesh->vertexCount() << " vertices, "
                                << mesh->triangleCount() << " triangles";
    }
}

TEST_F(MemoryEstimateTest, TheEstimateBoundsWhatTheRunsValuesHold) {
    // Every value the run keeps, by its own byte count, against the estimate: an upper bound
    // (stages share arrays, the estimate counts each output whole), and not a loose one.
    for (const std::string graph : {"graphs/default.json", "graphs/instancing.json",
                                    "graphs/shading_flat_gouraud_phong.json",
                                    "graphs/clip_near_plane.json", "graphs/model.json"}) {
        SCOPED_TRACE(graph);
        Prepared p = prepare(std::string(RF_SOURCE_DIR) + "/" + graph);
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        RunResult result = executeGraph(p.graph, registry_, p.plan, exec);
        double held = 0;
        for (auto& [port, value] : result.values)
            held += double(value->bytes());
        const MemoryEstimate estimate = estimateMemory(p.graph, registry_, p.plan);
        EXPECT_GE(estimate.bytes, held);
        EXPECT_LE(estimate.bytes, 12 * held);
    }
}

TEST_F(MemoryEstimateTest, ByteSizesParseWithBinarySuffixes) {
    EXPECT_EQ(parseByteSize("4096"), 4096.0);
    EXPECT_EQ(parseByteSize("512M"), 512.0 * 1024 * 1024);
    EXPECT_EQ(parseByteSize("2G"), 2.0 * 1024 * 1024 * 1024);
    EXPECT_EQ(parseByteSize("2GiB"), 2.0 * 1024 * 1024 * 1024);
    EXPECT_EQ(parseByteSize("1.5k"), 1536.0);
    for (const char* bad : {"", "G", "-1G", "0", "2X", "2 G", "nan", "1GG"})
        EXPECT_EQ(parseByteSize(bad), std::nullopt) << bad;
}

TEST_F(MemoryEstimateTest, ABudgetTooSmallRefusesTheRunBeforeAnythingRuns) {
    const std::string out = tmp("out");
    auto r = test::rasterflow({"run", "graphs/default.json", "-o", out, "--max-memory", "1M"});
    EXPECT_EQ(r.exitCode, 2) << test::describe(r);
    EXPECT_NE(r.err.find("graphs/default.json: error: the run would need about "),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("more than the budget of 1.0 MiB (--max-memory 1M)"), std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));

    auto v = test::rasterflow({"validate", "graphs/default.json", "--max-memory", "1M"});
    EXPECT_EQ(v.exitCode, 2) << test::describe(v);
    auto bad = test::rasterflow({"validate", "graphs/default.json", "--max-memory", "lots"});
    EXPECT_EQ(bad.exitCode, 2) << test::describe(bad);
    EXPECT_NE(bad.err.find("--max-memory lots: error: expected a size"), std::string::npos)
        << bad.err;
    auto c = test::rasterflow({"compare", "graphs/tradeoff_depth.json", "--set",
                               "visibility.depth_format=unorm16", "--max-memory", "1M", "-o",
                               tmp("c")});
    EXPECT_EQ(c.exitCode, 2) << test::describe(c);
    EXPECT_FALSE(std::filesystem::exists(tmp("c")));

    // The default budget (three quarters of physical memory) lets the graphs in graphs/ run.
    auto ok = test::rasterflow({"validate", "graphs/default.json"});
    EXPECT_EQ(ok.exitCode, 0) << test::describe(ok);
}

TEST_F(MemoryEstimateTest, AnAllocationFailureUnderAnAddressSpaceLimitIsALocatedError) {
    // An icosphere of level 8 (1.3M triangles) through the default graph needs a few hundred
    // MiB; under a 600 MiB address space (the process maps about 250 MiB before it runs) an
    // allocation fails: the node that failed is named, exit 1, no crash, nothing written.
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer reserves terabytes of address space for its shadow memory: under any
    // RLIMIT_AS the sanitized executable cannot start. The normal build runs this test.
    GTEST_SKIP() << "not under AddressSanitizer (its shadow memory needs the address space)";
#endif
    const std::string out = tmp("out");
    auto r = test::runProcess(test::rasterflowExe(),
                              {"run", "graphs/default.json", "-o", out, "--set",
                               "mesh.shape=icosphere", "--set", "mesh.level=8", "--set",
                               "camera.width=3000", "--set", "camera.height=3000"},
                              RF_SOURCE_DIR, 120, -1, 600ll << 20);
    EXPECT_EQ(r.signal, 0) << test::describe(r);
    EXPECT_EQ(r.exitCode, 1) << test::describe(r);
    EXPECT_NE(r.err.find("out of memory"), std::string::npos) << test::describe(r);
    EXPECT_NE(r.err.find("node \""), std::string::npos) << test::describe(r);
    EXPECT_FALSE(std::filesystem::exists(out));
}

} // namespace
} // namespace rf
