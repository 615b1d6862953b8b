// The value cache and the planner's shortcuts: a cached value is reused only when everything
// its computation read is the same (inputs, params and the planner's decision), keys are
// compared in full, and the cache keeps to its memory bound.
#include "tests/engine/FakeNodes.h"

#include <gtest/gtest.h>

namespace rf {
namespace {

std::shared_ptr<Mesh> marker(Space space, double x) {
    auto mesh = std::make_shared<Mesh>();
    mesh->space = space;
    mesh->positions.push_back(Vec4(x, 0, 0, 1));
    return mesh;
}

double markerOf(const RunResult& r, const std::string& endpoint) {
    return std::dynamic_pointer_cast<const Mesh>(r.values.at(endpoint))->positions[0].x;
}

/// test.lazy multiplies x by 10, unless every reader says it ignores its input (reader.skip):
/// then a shortcut outputs 0 without doing the work. test.reader passes x on (or 0 if skip).
void registerLazyNodes(Registry& registry) {
    NodeDecl lazy;
    lazy.type = "test.lazy";
    lazy.brief = "mesh@object → mesh@object";
    lazy.inputs = {inPort("mesh", "mesh@object", "input")};
    lazy.outputs = {outPort("mesh", "mesh@object", "x · 10")};
    lazy.execute = [](NodeContext& ctx) {
        ctx.setOutput("mesh", marker(Space::Object, ctx.input<Mesh>("mesh")->positions[0].x * 10));
    };
    lazy.shortcut = [](const NodeContext&,
                       const std::vector<Consumer>& consumers) -> std::optional<Shortcut> {
        for (auto& c : consumers)
            if (!c.params["skip"].get<bool>())
                return std::nullopt;
        return Shortcut{"every reader ignores its input",
                        [](NodeContext& ctx) { ctx.setOutput("mesh", marker(Space::Object, 0)); }};
    };
    registry.add(lazy);

    NodeDecl reader;
    reader.type = "test.reader";
    reader.brief = "mesh@object → mesh@world";
    reader.inputs = {inPort("mesh", "mesh@object", "input")};
    reader.outputs = {outPort("mesh", "mesh@world", "x, or 0 when skip")};
    reader.params = {ParamDecl::boolean("skip", false, "ignore the input")};
    reader.execute = [](NodeContext& ctx) {
        ctx.setOutput("mesh",
                      marker(Space::World,
                             ctx.boolean("skip") ? 0.0 : ctx.input<Mesh>("mesh")->positions[0].x));
    };
    registry.add(reader);
}

class CacheTest : public ::testing::Test {
protected:
    void SetUp() override {
        test::registerFakeNodes(registry_);
        registerLazyNodes(registry_);
    }
    Graph graph(bool skip) {
        std::vector<Diagnostic> d;
        Graph g = test::graphFromText(std::string(R"({"format": "rasterflow/1", "nodes": {
            "src": {"type": "test.source", "params": {"value": 2}},
            "lazy": {"type": "test.lazy"},
            "reader": {"type": "test.reader", "params": {"skip": )") +
                                          (skip ? "true" : "false") + R"(}},
            "out": {"type": "test.sink"}},
          "links": [["src.mesh", "lazy.mesh"], ["lazy.mesh", "reader.mesh"],
                    ["reader.mesh", "out.in"]]})",
                                      d);
        validateGraph(g, registry_, d);
        EXPECT_TRUE(d.empty()) << (d.empty() ? "" : d[0].str());
        return g;
    }
    RunResult run(const Graph& g, ValueCache& cache) {
        std::vector<Diagnostic> d;
        Plan plan = planGraph(g, registry_, {}, false, d);
        ExecOptions options;
        options.cache = &cache;
        return executeGraph(g, registry_, plan, options);
    }
    const NodeRun& node(const RunResult& r, const std::string& id) {
        for (auto& n : r.nodes)
            if (n.id == id)
                return n;
        throw std::runtime_error("no node " + id);
    }
    Registry registry_;
};

TEST_F(CacheTest, AValueComputedUnderAShortcutIsNotReusedWhereTheShortcutDoesNotApply) {
    ValueCache cache;
    RunResult skipped = run(graph(true), cache);
    EXPECT_EQ(node(skipped, "lazy").shortcut, "every reader ignores its input");
    EXPECT_EQ(markerOf(skipped, "lazy.mesh"), 0.0);
    // The same inputs and params for lazy, but now its reader reads: lazy must run in full.
    RunResult full = run(graph(false), cache);
    EXPECT_FALSE(node(full, "lazy").cached);
    EXPECT_TRUE(node(full, "lazy").shortcut.empty());
    EXPECT_EQ(markerOf(full, "lazy.mesh"), 20.0);
    EXPECT_EQ(markerOf(full, "reader.mesh"), 20.0);
    // The source read nothing the readers decide: shared.
    EXPECT_TRUE(node(full, "src").cached);
    // A third run like the second reuses the second's lazy, and one like the first the first's.
    EXPECT_TRUE(node(run(graph(false), cache), "lazy").cached);
    RunResult again = run(graph(true), cache);
    EXPECT_TRUE(node(again, "lazy").cached);
    EXPECT_EQ(node(again, "lazy").shortcut, "every reader ignores its input");
}

TEST_F(CacheTest, TheCacheGivesTheSameValuesAsRunsWithoutIt) {
    for (bool firstSkip : {true, false}) {
        ValueCache cache;
        run(graph(firstSkip), cache);
        RunResult cached = run(graph(!firstSkip), cache);
        ValueCache fresh;
        RunResult alone = run(graph(!firstSkip), fresh);
        for (const char* endpoint : {"src.mesh", "lazy.mesh", "reader.mesh"})
            EXPECT_EQ(markerOf(cached, endpoint), markerOf(alone, endpoint)) << endpoint;
    }
}

TEST(ValueCache, KeysAreComparedInFull) {
    ValueCache cache;
    const uint64_t a = cache.intern("type\n{\"x\":1}\n"), b = cache.intern("type\n{\"x\":2}\n");
    EXPECT_NE(a, b);
    EXPECT_EQ(cache.intern("type\n{\"x\":1}\n"), a);
    cache.store(a, {});
    EXPECT_NE(cache.find(a), nullptr);
    EXPECT_EQ(cache.find(b), nullptr);
}

TEST(ValueCache, KeepsToItsMemoryBoundDroppingTheLeastRecentlyUsed) {
    auto entry = [](int pixels) {
        CachedNode node;
        node.outputs["fb"] = std::make_shared<Framebuffer>(pixels, 1);
        return node;
    };
    const size_t one = entry(1000).outputs["fb"]->bytes();
    ASSERT_GT(one, 1000u * (12 + 8 + 4)); // colour, depth and id per pixel at least
    ValueCache cache(3 * one);
    cache.store(cache.intern("a"), entry(1000));
    cache.store(cache.intern("b"), entry(1000));
    cache.store(cache.intern("c"), entry(1000));
    EXPECT_EQ(cache.entryCount(), 3u);
    EXPECT_NE(cache.find(cache.intern("a")), nullptr); // a is now the most recent
    cache.store(cache.intern("d"), entry(1000));       // over the bound: b goes
    EXPECT_LE(cache.bytes(), 3 * one);
    EXPECT_EQ(cache.find(cache.intern("b")), nullptr);
    EXPECT_NE(cache.find(cache.intern("a")), nullptr);
    EXPECT_NE(cache.find(cache.intern("c")), nullptr);
    EXPECT_NE(cache.find(cache.intern("d")), nullptr);
    // An entry larger than the whole bound is not kept (and evicts nothing).
    cache.store(cache.intern("huge"), entry(4000));
    EXPECT_EQ(cache.find(cache.intern("huge")), nullptr);
    EXPECT_EQ(cache.entryCount(), 3u);
}

} // namespace
} // namespace rf
