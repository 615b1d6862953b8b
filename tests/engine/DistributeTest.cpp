// The plan of a sort-last run, without MPI: where each visibility node's mesh is cut, which
// visibility methods are composited and with which rule, what runs on rank 0 alone.
#include "core/engine/Distribute.h"
#include "core/engine/Engine.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace rf {
namespace {

class DistributeTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    DistributedPlan plan(const std::string& file, const std::vector<std::string>& sets = {},
                         const std::vector<std::string>& probes = {}) {
        std::vector<Diagnostic> diagnostics;
        graph_ = loadGraph(std::string(RF_SOURCE_DIR) + "/" + file, diagnostics);
        for (auto& s : sets)
            applySet(graph_, s, diagnostics);
        validateGraph(graph_, registry_, diagnostics);
        const Plan p = planGraph(graph_, registry_, probes, false, diagnostics);
        for (const auto& d : diagnostics)
            ADD_FAILURE() << d.str();
        return planDistribution(graph_, registry_, p, 4);
    }
    std::vector<std::string> cutIds(const DistributedPlan::Chain& chain) const {
        std::vector<std::string> ids;
        for (auto& cut : chain.cuts)
            ids.push_back(graph_.nodes[size_t(cut.node)].id);
        return ids;
    }
    bool everyRank(const DistributedPlan& d, const std::string& id) const {
        return d.everyRank[size_t(graph_.findNode(id))];
    }
    static inline Registry registry_;
    Graph graph_;
};

TEST_F(DistributeTest, TheDefaultGraphIsCutAtLightingAndTheSinkRunsOnRankZero) {
    const DistributedPlan d = plan("graphs/default.json");
    ASSERT_EQ(d.chains.size(), 1u);
    // Lighting first (when its mesh has normals), else below it.
    EXPECT_EQ(cutIds(d.chains[0]),
              (std::vector<std::string>{"lighting", "view", "projection", "viewport",
                                        "visibility"}));
    EXPECT_TRUE(d.chains[0].cuts[0].conditional);
    EXPECT_EQ(d.chains[0].rule.kind, CompositeRule::Kind::DepthTest);
    EXPECT_EQ(d.chains[0].rule.compare, DepthCompare::Less);
    for (auto id : {"mesh", "model", "normals", "lighting", "visibility", "camera"})
        EXPECT_TRUE(everyRank(d, id)) << id;
    EXPECT_FALSE(everyRank(d, "image"));
    // The torus is made whole and each rank keeps its share (and halo) at the source.
    ASSERT_EQ(d.notes.size(), 1u);
    EXPECT_NE(d.notes[0].find("share"), std::string::npos);
    EXPECT_EQ(graph_.nodes[size_t(d.chains[0].shareSource)].id, "mesh");
}

TEST_F(DistributeTest, AProbeBetweenTheCutAndTheVisibilityMovesTheCutBelowIt) {
    const DistributedPlan d = plan("graphs/default.json", {}, {"view.mesh"});
    ASSERT_EQ(d.chains.size(), 1u);
    EXPECT_EQ(cutIds(d.chains[0]), (std::vector<std::string>{"projection", "viewport", "visibility"}));
}

TEST_F(DistributeTest, CompareAndDepthWritesMakeTheRule) {
    const DistributedPlan d = plan("graphs/default.json", {"visibility.compare=gequal",
                                                           "visibility.depth_write=false"});
    ASSERT_EQ(d.chains.size(), 1u);
    EXPECT_EQ(d.chains[0].rule.compare, DepthCompare::GreaterEqual);
    EXPECT_FALSE(d.chains[0].rule.depthWrite);
}

TEST_F(DistributeTest, WhatCannotBeCompositedRunsWholeOnRankZero) {
    const DistributedPlan notEqual = plan("graphs/default.json", {"visibility.compare=notequal"});
    EXPECT_TRUE(notEqual.chains.empty());
    ASSERT_FALSE(notEqual.notes.empty());
    EXPECT_NE(notEqual.notes[0].find("notequal"), std::string::npos);
    EXPECT_FALSE(everyRank(notEqual, "visibility"));

    const DistributedPlan gbuffer = plan("graphs/default.json", {"visibility.gbuffer=true"});
    EXPECT_TRUE(gbuffer.chains.empty());
    EXPECT_NE(gbuffer.notes[0].find("G-buffer"), std::string::npos);

    // Four methods on one screen mesh: z-buffer and ray casting composited, each cut at its own
    // input (the viewport feeds all four), painter's and BSP on rank 0.
    const DistributedPlan ab = plan("graphs/visibility_ab.json");
    ASSERT_EQ(ab.chains.size(), 2u);
    EXPECT_EQ(cutIds(ab.chains[0]), (std::vector<std::string>{"zbuffer"}));
    EXPECT_EQ(ab.chains[1].rule.kind, CompositeRule::Kind::RayNearest);
    EXPECT_EQ(ab.notes.size(), 2u);
    EXPECT_FALSE(everyRank(ab, "painter"));
    EXPECT_FALSE(everyRank(ab, "bsp"));
}

TEST_F(DistributeTest, LightingAcceptsACutOnlyWithNormalsAndOneMaterialPerVertex) {
    Mesh m;
    m.positions = std::vector<Vec4>(3, Vec4(0.0, 0.0, 0.0, 1.0));
    m.indices = std::vector<uint32_t>{0, 1, 2};
    EXPECT_FALSE(acceptsCut("shade.lighting", m));
    m.normals = std::vector<Vec3>(3, Vec3(0.0, 0.0, 1.0));
    EXPECT_TRUE(acceptsCut("shade.lighting", m));
    m.faceMaterials = std::vector<uint32_t>{0};
    EXPECT_FALSE(acceptsCut("shade.lighting", m));
    EXPECT_TRUE(acceptsCut("transform.view", m));
}

TEST_F(DistributeTest, TheSourceMakesEachRanksShareThroughPerVertexStages) {
    // source → model → normals → lighting (the first cut): the grid makes its shares.
    const DistributedPlan grid = plan("bench/scenes/grid131k.json");
    ASSERT_EQ(grid.chains.size(), 1u);
    EXPECT_EQ(cutIds(grid.chains[0]).front(), "lighting");
    ASSERT_GE(grid.chains[0].shareSource, 0);
    EXPECT_EQ(graph_.nodes[size_t(grid.chains[0].shareSource)].id, "mesh");
    std::vector<std::string> halo;
    for (int h : grid.chains[0].haloPath)
        halo.push_back(graph_.nodes[size_t(h)].id);
    EXPECT_EQ(halo, (std::vector<std::string>{"model", "normals"}));
    ASSERT_EQ(grid.notes.size(), 1u);
    EXPECT_NE(grid.notes[0].find("share"), std::string::npos);
    // The grid is wound outward by construction: an orientation walk is skipped, so it may ask.
    EXPECT_GE(plan("bench/scenes/grid131k.json", {"normals.orient=true"}).chains[0].shareSource, 0);

    EXPECT_GE(plan("tests/cli/graphs/share_soup.json").chains[0].shareSource, 0);
    // A soup is not outward by construction: walking it needs the whole mesh.
    EXPECT_LT(
        plan("tests/cli/graphs/share_soup.json", {"normals.orient=true"}).chains[0].shareSource, 0);
}

TEST_F(DistributeTest, TheSourceStaysWholeWhenAShareCouldNotBeTheWholeMeshsSlice) {
    auto share = [&](const std::vector<std::string>& sets,
                     const std::vector<std::string>& probes = {}) {
        const DistributedPlan d = plan("bench/scenes/grid131k.json", sets, probes);
        EXPECT_EQ(d.chains.size(), 1u);
        return d.chains.empty() ? -2 : d.chains[0].shareSource;
    };
    EXPECT_GE(share({"mesh.shape=icosphere"}), 0);    // made whole, its share kept
    EXPECT_LT(share({"normals.crease_angle=60"}), 0); // creases append vertices of their own
    EXPECT_LT(share({}, {"model.mesh"}), 0);          // the probe shows the whole mesh
    EXPECT_LT(share({"model.center=true"}), 0);       // the whole mesh's bounds
    EXPECT_LT(share({"model.fit=2"}), 0);
    EXPECT_LT(share({"model.instances=[{\"translate\": [1, 0, 0]}]"}), 0); // copies
    // scene.merge joins meshes (ids offset, several inputs): the sources stay whole.
    const DistributedPlan merged = plan("graphs/instancing.json");
    for (const auto& chain : merged.chains)
        EXPECT_LT(chain.shareSource, 0);
}

} // namespace
} // namespace rf
