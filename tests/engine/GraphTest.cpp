// Engine tests with fake nodes: loading, validation messages, overrides, planning, execution.
#include "tests/engine/FakeNodes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace rf::test {
namespace {

class GraphTest : public ::testing::Test {
protected:
    void SetUp() override {
        registerFakeNodes(registry);
        executionLog().clear();
    }
    Registry registry;

    bool contains(const std::vector<std::string>& messages, const std::string& text) {
        return std::any_of(messages.begin(), messages.end(),
                           [&](const std::string& m) { return m == text; });
    }
};

const char* kChain = R"({
  "format": "rasterflow/1",
  "nodes": {
    "sink":  {"type": "test.sink"},
    "model": {"type": "test.model", "params": {"scale": 3}},
    "src":   {"type": "test.source", "params": {"value": 2}},
    "spare": {"type": "test.source"}
  },
  "links": [["model.mesh", "sink.in"], ["src.mesh", "model.mesh"]]
})";

TEST_F(GraphTest, RunsInDependencyOrderAndSkipsWhatNothingReads) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(kChain, diagnostics);
    validateGraph(graph, registry, diagnostics);
    ASSERT_TRUE(diagnostics.empty());
    Plan plan = planGraph(graph, registry, {}, false, diagnostics);
    RunResult result = executeGraph(graph, registry, plan, {});
    EXPECT_EQ(executionLog(), (std::vector<std::string>{"src", "model", "sink"}));
    // The model scaled the source's value: data really flowed along the links.
    auto mesh = std::dynamic_pointer_cast<const Mesh>(result.values.at("model.mesh"));
    EXPECT_DOUBLE_EQ(mesh->positions[0].x, 6.0);
    Json stats = statsJson(graph, plan, result);
    EXPECT_FALSE(stats["nodes"]["spare"]["ran"].get<bool>());
    EXPECT_EQ(stats["nodes"]["spare"]["pruned"], "not needed: no sink or probe reads its outputs");
    EXPECT_TRUE(stats["nodes"]["src"]["ran"].get<bool>());
    EXPECT_EQ(stats["nodes"]["src"]["counters"]["vertices"], 1.0);
    EXPECT_EQ(stats["order"], Json::array({"src", "model", "sink"}));
}

TEST_F(GraphTest, ProbeMakesAnUnreadNodeRun) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(kChain, diagnostics);
    Plan plan = planGraph(graph, registry, {"spare.mesh"}, false, diagnostics);
    ASSERT_TRUE(diagnostics.empty());
    EXPECT_TRUE(plan.runs[size_t(graph.findNode("spare"))]);
    // An input port probes the output linked to it.
    plan = planGraph(graph, registry, {"sink.in"}, false, diagnostics);
    ASSERT_EQ(plan.probes.size(), 1u);
    EXPECT_EQ(plan.probes[0].str(), "model.mesh");
    planGraph(graph, registry, {"nope.mesh", "src.nothing"}, false, diagnostics);
    ASSERT_EQ(diagnostics.size(), 2u);
    EXPECT_EQ(diagnostics[0].str(), "--probe nope.mesh: error: no node \"nope\" in the graph");
    EXPECT_EQ(diagnostics[1].str(), "--probe src.nothing: error: node \"src\" (test.source) has "
                                    "no port \"nothing\"; outputs: mesh");
}

TEST_F(GraphTest, NoPruneRunsEverything) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(kChain, diagnostics);
    Plan plan = planGraph(graph, registry, {}, true, diagnostics);
    executeGraph(graph, registry, plan, {});
    // Kahn's order: sources first, then the earliest ready node in file order.
    EXPECT_EQ(executionLog(), (std::vector<std::string>{"src", "spare", "model", "sink"}));
}

TEST_F(GraphTest, ReportsEveryProblemWithItsLocation) {
    auto messages = problems(registry, R"({
  "format": "rasterflow/1",
  "nodes": {
    "a": {"type": "test.sourse"},
    "b": {"type": "test.source", "params": {"valeu": 1, "count": 0, "mode": "c"}},
    "c": {"type": "test.model"},
    "s": {"type": "test.sink"}
  },
  "links": [["b.mesh", "s.in"], ["b.mesh", "s.in"], ["b.mesh", "c.mush"]]
})");
    EXPECT_TRUE(contains(messages, "test.json:4:19: error: node \"a\": unknown node type "
                                   "\"test.sourse\" (did you mean \"test.source\"?)"));
    EXPECT_TRUE(contains(messages, "test.json:5:45: error: node \"b\": unknown param \"valeu\" "
                                   "for test.source (did you mean \"value\"?)"));
    EXPECT_TRUE(contains(messages, "test.json:5:66: error: node \"b\": param \"count\": expected "
                                   "integer >= 1, got 0"));
    EXPECT_TRUE(contains(messages, "test.json:5:77: error: node \"b\": param \"mode\": expected "
                                   "one of \"a\", \"b\", got \"c\""));
    EXPECT_TRUE(contains(messages, "test.json:9:33: error: link \"b.mesh\" -> \"s.in\": input "
                                   "\"s.in\" is already connected (at test.json:9:13); it takes "
                                   "one link"));
    EXPECT_TRUE(contains(messages, "test.json:9:53: error: link \"b.mesh\" -> \"c.mush\": node "
                                   "\"c\" (test.model) has no input \"mush\" (did you mean "
                                   "\"mesh\"?); inputs: mesh"));
    EXPECT_TRUE(contains(messages, "test.json:6:5: error: node \"c\": required input \"mesh\" "
                                   "(mesh@object) is not connected"));
    EXPECT_EQ(messages.size(), 7u);
}

TEST_F(GraphTest, SpaceMismatchNamesBothEndsAndBothSpaces) {
    auto messages = problems(registry, R"({"format": "rasterflow/1",
  "nodes": {"a": {"type": "test.source"}, "b": {"type": "test.model"},
            "c": {"type": "test.model"}, "s": {"type": "test.sink"}},
  "links": [["a.mesh", "b.mesh"], ["b.mesh", "c.mesh"], ["c.mesh", "s.in"]]})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0], "test.json:4:35: error: link \"b.mesh\" -> \"c.mesh\": type mismatch: "
                           "\"b.mesh\" gives mesh@world but \"c.mesh\" takes mesh@object");
}

TEST_F(GraphTest, AnySpaceOutputTakesTheSpaceOfItsInput) {
    auto messages = problems(registry, R"({"format": "rasterflow/1",
  "nodes": {"a": {"type": "test.source"}, "n": {"type": "test.any"},
            "c": {"type": "test.model"}, "s": {"type": "test.sink"}},
  "links": [["a.mesh", "n.mesh"], ["n.mesh", "c.mesh"], ["c.mesh", "s.in"]]})");
    EXPECT_TRUE(messages.empty());
    messages = problems(registry, R"({"format": "rasterflow/1",
  "nodes": {"a": {"type": "test.source"}, "m": {"type": "test.model"}, "n": {"type": "test.any"},
            "c": {"type": "test.model"}, "s": {"type": "test.sink"}},
  "links": [["a.mesh", "m.mesh"], ["m.mesh", "n.mesh"], ["n.mesh", "c.mesh"], ["c.mesh", "s.in"]]})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_NE(messages[0].find("\"n.mesh\" gives mesh@world but \"c.mesh\" takes mesh@object"),
              std::string::npos);
}

TEST_F(GraphTest, CycleIsReportedWithItsPath) {
    auto messages = problems(registry, R"({"format": "rasterflow/1",
  "nodes": {"x": {"type": "test.any"}, "y": {"type": "test.any"}, "z": {"type": "test.any"},
            "s": {"type": "test.sink"}},
  "links": [["x.mesh", "y.mesh"], ["y.mesh", "z.mesh"], ["z.mesh", "x.mesh"], ["z.mesh", "s.in"]]})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0], "test.json:2:13: error: cycle: x -> y -> z -> x");
}

TEST_F(GraphTest, DuplicateNodeIdIsAnError) {
    auto messages = problems(registry, R"({"format": "rasterflow/1",
  "nodes": {"a": {"type": "test.source"},
            "a": {"type": "test.sink"}}})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0], "test.json:3:13: error: duplicate node id \"a\" (first at 2:13)");
}

TEST_F(GraphTest, CrossParamCheckRuns) {
    auto messages = problems(registry, R"({"format": "rasterflow/1",
  "nodes": {"cam": {"type": "test.camera", "params": {"near": 5, "far": 1}},
            "s": {"type": "test.sink"}, "a": {"type": "test.source"}},
  "links": [["a.mesh", "s.in"], ["cam.camera", "s.camera"]]})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0], "test.json:2:13: error: node \"cam\": near must be less than far");
}

TEST_F(GraphTest, SetAndSwapAreAppliedAndValidated) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(kChain, diagnostics);
    applySet(graph, "src.value=7", diagnostics);
    applySet(graph, "src.mode=b", diagnostics); // a bare word is a string
    ASSERT_TRUE(diagnostics.empty());
    EXPECT_EQ(graph.nodes[size_t(graph.findNode("src"))].params["value"], 7);
    EXPECT_EQ(graph.nodes[size_t(graph.findNode("src"))].params["mode"], "b");
    applySet(graph, "src.value=-1", diagnostics);
    applySet(graph, "nowhere.value=1", diagnostics);
    applySet(graph, "src.value=[1,", diagnostics);
    validateGraph(graph, registry, diagnostics);
    ASSERT_EQ(diagnostics.size(), 3u);
    EXPECT_EQ(diagnostics[0].str(),
              "--set nowhere.value=1: error: no node \"nowhere\" in the graph");
    EXPECT_EQ(diagnostics[1].str(), "--set src.value=[1,: error: value [1, is not valid JSON");
    EXPECT_EQ(diagnostics[2].str(), "--set src.value=-1: error: node \"src\": param \"value\": "
                                    "expected number >= 0 and <= 10, got -1");

    diagnostics.clear();
    graph = graphFromText(kChain, diagnostics);
    applySwap(graph, registry, "model=test.any", diagnostics);
    ASSERT_TRUE(diagnostics.empty());
    EXPECT_EQ(graph.nodes[size_t(graph.findNode("model"))].type, "test.any");
    // test.any has no "scale": the param is dropped, and the drop is noted.
    EXPECT_EQ(graph.nodes[size_t(graph.findNode("model"))].swapNotes.size(), 1u);
    validateGraph(graph, registry, diagnostics);
    EXPECT_TRUE(diagnostics.empty());
    applySwap(graph, registry, "model=test.camera", diagnostics);
    applySwap(graph, registry, "model=test.modle", diagnostics);
    validateGraph(graph, registry, diagnostics);
    ASSERT_EQ(diagnostics.size(), 3u);
    EXPECT_EQ(diagnostics[0].str(), "--swap model=test.modle: error: unknown node type "
                                    "\"test.modle\" (did you mean \"test.model\"?)");
    EXPECT_EQ(diagnostics[1].str(), "test.json:9:13: error: link \"model.mesh\" -> \"sink.in\": "
                                    "node \"model\" (test.camera) has no output \"mesh\"; outputs: "
                                    "camera");
    EXPECT_EQ(diagnostics[2].str(), "test.json:9:40: error: link \"src.mesh\" -> \"model.mesh\": "
                                    "node \"model\" (test.camera) has no input \"mesh\"; inputs: "
                                    "none");
}

TEST_F(GraphTest, NodeFailuresNameTheNode) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(R"({"format": "rasterflow/1",
  "nodes": {"a": {"type": "test.source"}, "f": {"type": "test.fail"}},
  "links": [["a.mesh", "f.in"]]})",
                                diagnostics);
    Plan plan = planGraph(graph, registry, {}, false, diagnostics);
    try {
        executeGraph(graph, registry, plan, {});
        FAIL() << "expected RunError";
    } catch (const RunError& e) {
        EXPECT_STREQ(e.what(), "test.json:2:43: error: node \"f\" (test.fail): it broke");
    }
    graph.nodes[1].params["bad_input"] = true;
    EXPECT_THROW(executeGraph(graph, registry, plan, {}), InputError);
}

TEST_F(GraphTest, RepeatableInputCollectsEveryLink) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(R"({"format": "rasterflow/1",
  "nodes": {"a": {"type": "test.source", "params": {"value": 1}}, "b": {"type": "test.source", "params": {"value": 2}},
            "ma": {"type": "test.model"}, "mb": {"type": "test.model"},
            "m": {"type": "test.merge"}, "s": {"type": "test.sink"}},
  "links": [["a.mesh", "ma.mesh"], ["b.mesh", "mb.mesh"], ["ma.mesh", "m.meshes"],
            ["mb.mesh", "m.meshes"], ["m.mesh", "s.in"]]})",
                                diagnostics);
    validateGraph(graph, registry, diagnostics);
    ASSERT_TRUE(diagnostics.empty());
    Plan plan = planGraph(graph, registry, {}, false, diagnostics);
    RunResult result = executeGraph(graph, registry, plan, {});
    auto mesh = std::dynamic_pointer_cast<const Mesh>(result.values.at("m.mesh"));
    EXPECT_DOUBLE_EQ(mesh->positions[0].x, 6.0); // 1·2 + 2·2
}

TEST_F(GraphTest, CanonicalFormFillsDefaults) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = graphFromText(kChain, diagnostics);
    Json canonical = graph.canonical(registry);
    EXPECT_EQ(canonical["nodes"]["spare"]["params"]["value"], 1.0);
    EXPECT_EQ(canonical["nodes"]["model"]["params"]["scale"], 3);
    EXPECT_EQ(canonical["links"][0], Json::array({"model.mesh", "sink.in"}));
    EXPECT_NE(graph.dot().find("\"src\" -> \"model\""), std::string::npos);
}

} // namespace
} // namespace rf::test
