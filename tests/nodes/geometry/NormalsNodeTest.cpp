// geometry.normals through the engine: a mesh file's normals are kept unless `recompute`, and
// `crease_angle` splits a cube read with 8 shared corners into 24 vertices with its face normals.
#include "core/engine/Engine.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace rf {
namespace {

using json = nlohmann::ordered_json;

class NormalsNode : public test::TempDirTest {
protected:
    static void SetUpTestSuite() { loadPlugin(registry_, RF_BIN_DIR "/rfplugin_nodes.so"); }

    /// source.mesh reading `meshFile` → geometry.normals with `params`: the node's run and its
    /// output mesh.
    std::shared_ptr<const Mesh> normals(const std::string& meshFile, const json& params,
                                        NodeRun* run = nullptr) {
        const json graph{
            {"format", "rasterflow/1"},
            {"nodes",
             {{"mesh",
               {{"type", "source.mesh"}, {"params", {{"shape", "file"}, {"path", meshFile}}}}},
              {"normals", {{"type", "geometry.normals"}, {"params", params}}}}},
            {"links", json::array({json::array({"mesh.mesh", "normals.mesh"})})}};
        std::vector<Diagnostic> diagnostics;
        Graph g = loadGraph(writeFile("g.json", graph.dump(1)), diagnostics);
        validateGraph(g, registry_, diagnostics);
        Plan plan = planGraph(g, registry_, {"normals.mesh"}, false, diagnostics);
        for (const auto& d : diagnostics)
            ADD_FAILURE() << d.str();
        ExecOptions exec;
        exec.outputDir = tmp_ / "out";
        RunResult result = executeGraph(g, registry_, plan, exec);
        if (run)
            for (const auto& n : result.nodes)
                if (n.id == "normals")
                    *run = n;
        return std::dynamic_pointer_cast<const Mesh>(result.values.at("normals.mesh"));
    }

    static Registry registry_;
};
Registry NormalsNode::registry_;

const std::string kTriangleWithNormals =
    "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0.1 0.2 0.3\nvn 0 0 1\nf 1//1 2//2 3//1\n";

TEST_F(NormalsNode, TheFilesNormalsAreKept) {
    writeFile("n.obj", kTriangleWithNormals);
    NodeRun run;
    auto mesh = normals("n.obj", json::object(), &run);
    ASSERT_TRUE(mesh);
    ASSERT_EQ(mesh->normals.size(), 3u);
    // Kept exactly as written: not normalized, not replaced by (0, 0, 1).
    EXPECT_EQ(mesh->normals[0], Vec3(0.1, 0.2, 0.3));
    EXPECT_EQ(mesh->normals[1], Vec3(0.0, 0.0, 1.0));
    EXPECT_EQ(mesh->normals[2], Vec3(0.1, 0.2, 0.3));
    EXPECT_TRUE(mesh->normalsGiven);
    EXPECT_EQ(mesh->faceNormals.size(), 1u); // compute "both": face normals are still computed
    ASSERT_EQ(run.notes.size(), 1u);
    EXPECT_NE(run.notes[0].find("the mesh file's, kept"), std::string::npos);
}

TEST_F(NormalsNode, RecomputeReplacesTheFilesNormals) {
    writeFile("n.obj", kTriangleWithNormals);
    auto mesh = normals("n.obj", {{"recompute", true}});
    ASSERT_EQ(mesh->normals.size(), 3u);
    for (const Vec3& n : mesh->normals)
        EXPECT_EQ(n, Vec3(0, 0, 1));
    EXPECT_FALSE(mesh->normalsGiven);
}

TEST_F(NormalsNode, CreaseAngle30GivesACubeItsFaceNormals) {
    NodeRun run;
    auto mesh = normals(RF_SOURCE_DIR "/graphs/meshes/cube.obj", {{"crease_angle", 30}}, &run);
    ASSERT_EQ(mesh->vertexCount(), 24u);
    EXPECT_EQ(run.counters.at("crease_copies"), 16.0);
    const std::vector<Vec3> axes{{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (size_t f = 0; f < mesh->triangleCount(); ++f)
        for (int k = 0; k < 3; ++k) {
            const Vec3 n = mesh->normals[mesh->indices[3 * f + size_t(k)]];
            EXPECT_NE(std::find(axes.begin(), axes.end(), n), axes.end());
            EXPECT_EQ(n, mesh->faceNormals[f]); // the face normal, exactly
        }
    EXPECT_EQ(mesh->faceIds.vec(), (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
}

TEST_F(NormalsNode, CreaseAngle180IsTheSmoothAverage) {
    auto mesh = normals(RF_SOURCE_DIR "/graphs/meshes/cube.obj",
                        {{"crease_angle", 180}, {"weighting", "angle"}});
    ASSERT_EQ(mesh->vertexCount(), 8u);
    const double c = 1.0 / std::sqrt(3.0);
    for (size_t v = 0; v < 8; ++v) {
        const Vec4 p = mesh->positions[v];
        EXPECT_EQ(mesh->normals[v], Vec3(p.x * c, p.y * c, p.z * c));
    }
}

TEST_F(NormalsNode, CreaseAngleIsUsedWhenTheFileHasNoNormals) {
    // The same cube with vn per corner but recompute: the file's normals give way to creases.
    writeFile("cube.obj", "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\n"
                          "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\nvn 0 1 0\n"
                          "f 1//1 3//1 4//1 2//1\nf 5//1 6//1 8//1 7//1\nf 1//1 2//1 6//1 5//1\n"
                          "f 3//1 7//1 8//1 4//1\nf 1//1 5//1 7//1 3//1\nf 2//1 4//1 8//1 6//1\n");
    auto kept = normals("cube.obj", {{"crease_angle", 30}});
    EXPECT_EQ(kept->vertexCount(), 8u);
    EXPECT_EQ(kept->normals[0], Vec3(0, 1, 0));
    auto creased = normals("cube.obj", {{"crease_angle", 30}, {"recompute", true}});
    EXPECT_EQ(creased->vertexCount(), 24u);
}

} // namespace
} // namespace rf
