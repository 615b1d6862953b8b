// Graphs far larger than anyone writes by hand: a chain of 10,000 nodes validates (and is
// explained) quickly, a cycle through 1,000 nodes is reported, and neither overflows the
// stack (the validator and the planner are iterative).
#include "tests/bad-input/BadInput.h"

namespace rf::test {
namespace {

/// source.mesh → geometry.normals × (n − 1): one long chain of mesh@object.
json chainGraph(int n) {
    json g{{"format", "rasterflow/1"},
           {"nodes", {{"mesh", {{"type", "source.mesh"}}}}},
           {"links", json::array()}};
    std::string prev = "mesh";
    for (int i = 0; i + 1 < n; ++i) {
        std::string id = "n" + std::to_string(i);
        g["nodes"][id] = {{"type", "geometry.normals"}};
        g["links"].push_back(json::array({prev + ".mesh", id + ".mesh"}));
        prev = id;
    }
    return g;
}

/// A ring n0 → n1 → … → n(n−1) → n0 of geometry.normals.
json ringGraph(int n) {
    json g{{"format", "rasterflow/1"}, {"nodes", json::object()}, {"links", json::array()}};
    for (int i = 0; i < n; ++i) {
        g["nodes"]["n" + std::to_string(i)] = {{"type", "geometry.normals"}};
        g["links"].push_back(json::array(
            {"n" + std::to_string(i) + ".mesh", "n" + std::to_string((i + 1) % n) + ".mesh"}));
    }
    return g;
}

// Seconds a 10,000-node graph may take (a sanitizer build is several times slower than
// Release; the quadratic lookups this guards against took minutes there).
constexpr double kQuickSeconds = 20;

class BadInputBigGraph : public BadInputTest {};

TEST_F(BadInputBigGraph, ChainOf10000NodesValidatesQuickly) {
    const std::string file = writeGraph("chain.json", chainGraph(10000));
    auto r = cli({"validate", file});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.out, "10000 nodes, 9999 links")) << describe(r);
    EXPECT_LT(lastSeconds_, kQuickSeconds);
}

TEST_F(BadInputBigGraph, ChainOf10000NodesIsExplained) {
    const std::string file = writeGraph("chain.json", chainGraph(10000));
    auto r = cli({"explain", file});
    EXPECT_EQ(r.exitCode, 0) << describe(r);
    EXPECT_TRUE(contains(r.out, "n9998")) << describe(r);
    EXPECT_LT(lastSeconds_, kQuickSeconds);
}

TEST_F(BadInputBigGraph, CycleThrough1000NodesIsReported) {
    const std::string file = writeGraph("ring.json", ringGraph(1000));
    auto r = cli({"validate", file});
    EXPECT_FALSE(r.timedOut);
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    // The whole cycle is named, from the first node in the file back to it.
    std::string cycle = "error: cycle: n0 -> n1 -> ";
    EXPECT_TRUE(contains(r.err, cycle)) << describe(r);
    EXPECT_TRUE(contains(r.err, "n998 -> n999 -> n0")) << describe(r);
    EXPECT_LT(lastSeconds_, kQuickSeconds);
}

TEST_F(BadInputBigGraph, CycleInsideA10000NodeGraphIsReportedAndNothingRuns) {
    json g = chainGraph(10000);
    // Close a loop through the last 1,000 nodes with a merge: n8999 → … → n9998 → merge → n8999.
    g["nodes"]["merge"] = {{"type", "scene.merge"}};
    auto& links = g["links"];
    for (auto it = links.begin(); it != links.end(); ++it)
        if ((*it)[1] == "n8999.mesh")
            (*it)[1] = "merge.meshes";
    links.push_back(json::array({"n9998.mesh", "merge.meshes"}));
    links.push_back(json::array({"merge.mesh", "n8999.mesh"}));
    const std::string file = writeGraph("loop.json", g);
    auto r = cli({"validate", file});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_TRUE(contains(r.err, "error: cycle: n8999 -> n9000 -> ")) << describe(r);
    EXPECT_TRUE(contains(r.err, "n9998 -> merge -> n8999")) << describe(r);
    EXPECT_LT(lastSeconds_, kQuickSeconds);
    expectRunRefused(file, "loop.json", "cycle");
}

} // namespace
} // namespace rf::test
