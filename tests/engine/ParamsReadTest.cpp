// Params are read or refused: each declares when the node reads it, and the validator refuses
// one written where it would not be read, naming why (pbrt's unused-parameter rule).
#include "tests/engine/FakeNodes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace rf {
namespace {

void registerShape(Registry& registry) {
    NodeDecl d;
    d.type = "test.shape";
    d.brief = "→ mesh@object";
    d.inputs = {optionalIn("camera", "camera", "gives the size when connected")};
    d.outputs = {outPort("mesh", "mesh@object", "nothing much")};
    d.params = {
        ParamDecl::choice("shape", "box", {"box", "ball"}, "which shape"),
        ParamDecl::number("size", 1.0, "edge of the box").above(0).readWhen("shape", {"box"}),
        ParamDecl::number("radius", 1.0, "of the ball").above(0).readWhen("shape", {"ball"}),
        ParamDecl::json("window", nullptr, "null | [l, r]", "a window",
                        [](const Json&) { return std::string(); })
            .readIf("shape is ball",
                    [](const Json& p) -> std::string {
                        return p["shape"] == "ball" ? "" : "only read for a ball";
                    }),
        ParamDecl::integer("width", 4, "without a camera").atLeast(1).readUnlessConnected("camera"),
    };
    d.execute = [](NodeContext& ctx) { ctx.setOutput("mesh", std::make_shared<Mesh>()); };
    registry.add(std::move(d));
}

class ParamsRead : public ::testing::Test {
protected:
    void SetUp() override {
        test::registerFakeNodes(registry_);
        registerShape(registry_);
    }
    std::vector<std::string> problemsOf(const std::string& params, bool camera = false,
                                        const std::vector<std::string>& sets = {}) {
        std::string text = R"({"format": "rasterflow/1", "nodes": {
  "n": {"type": "test.shape", "params": )" +
                           params + R"(},
  "cam": {"type": "test.camera"},
  "s": {"type": "test.sink"}},
 "links": [["n.mesh", "s.in"])" +
                           std::string(camera ? R"(, ["cam.camera", "n.camera"])" : "") + "]}";
        std::vector<Diagnostic> d;
        Graph g = test::graphFromText(text, d);
        for (auto& s : sets)
            applySet(g, s, d);
        validateGraph(g, registry_, d);
        std::vector<std::string> messages;
        for (auto& diagnostic : d)
            messages.push_back(diagnostic.message);
        return messages;
    }
    Registry registry_;
};

TEST_F(ParamsRead, AParamWrittenWhereItIsNotReadIsRefusedWithTheReason) {
    EXPECT_EQ(problemsOf(R"({"shape": "ball", "size": 2})"),
              std::vector<std::string>{"node \"n\": param \"size\" is not read: only read when "
                                       "shape is \"box\" (shape is \"ball\")"});
    EXPECT_EQ(problemsOf(R"({"radius": 2})"),
              std::vector<std::string>{"node \"n\": param \"radius\" is not read: only read when "
                                       "shape is \"ball\" (shape is \"box\")"});
    EXPECT_EQ(
        problemsOf(R"({"window": [0, 1]})"),
        std::vector<std::string>{"node \"n\": param \"window\" is not read: only read for a ball"});
    EXPECT_EQ(problemsOf(R"({"width": 8})", true),
              std::vector<std::string>{"node \"n\": param \"width\" is not read: input "
                                       "\"camera\" is connected and supplies it"});
}

TEST_F(ParamsRead, ParamsThatAreReadPass) {
    EXPECT_TRUE(problemsOf(R"({"shape": "box", "size": 2, "width": 8})").empty());
    EXPECT_TRUE(problemsOf(R"({"shape": "ball", "radius": 2, "window": [0, 1]})", true).empty());
    // null is "not given".
    EXPECT_TRUE(problemsOf(R"({"window": null})").empty());
}

TEST_F(ParamsRead, AnOverrideThatMakesAFileParamUnreadLeavesItOutWithANote) {
    // The file's size was read for the box; --set n.shape=ball makes it unread: no error.
    EXPECT_TRUE(problemsOf(R"({"size": 2})", false, {"n.shape=ball"}).empty());
    // But a param the command line itself sets where it is not read is refused.
    EXPECT_EQ(problemsOf(R"({})", false, {"n.size=3", "n.shape=ball"}).size(), 1u);
    std::vector<Diagnostic> d;
    Graph g = test::graphFromText(R"({"format": "rasterflow/1", "nodes": {
  "n": {"type": "test.shape", "params": {"size": 2}}, "s": {"type": "test.sink"}},
 "links": [["n.mesh", "s.in"]]})",
                                  d);
    applySet(g, "n.shape=ball", d);
    validateGraph(g, registry_, d);
    ASSERT_TRUE(d.empty());
    Plan plan = planGraph(g, registry_, {}, false, d);
    RunResult r = executeGraph(g, registry_, plan, {});
    const auto& notes = r.nodes[0].notes;
    EXPECT_NE(std::find(notes.begin(), notes.end(),
                        "param \"size\" left out: only read when shape is \"box\" (shape is "
                        "\"ball\")"),
              notes.end());
}

TEST_F(ParamsRead, AMisspeltChoiceGetsASuggestion) {
    auto messages = problemsOf(R"({"shape": "bal"})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0], "node \"n\": param \"shape\": expected one of \"box\", \"ball\", got "
                           "\"bal\" (did you mean \"ball\"?)");
    // No suggestion for a word nothing is close to.
    messages = problemsOf(R"({"shape": "pyramid"})");
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_EQ(messages[0].find("did you mean"), std::string::npos) << messages[0];
}

TEST_F(ParamsRead, ANodeReadsOnlyParamsItDeclares) {
    // precision() is the `precision` param: a node that does not declare it cannot read it.
    NodeDecl d;
    d.type = "test.noprecision";
    NodeContext ctx("x", d, Json::object(), {}, 1, ".", ".");
    EXPECT_THROW((void)ctx.precision(), RunError);
}

} // namespace
} // namespace rf
