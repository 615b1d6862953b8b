// Stages share every array they do not change with their input, and a write to a copy never
// reaches the original (copy-on-write).
#include "core/clip/BatchClip.h"
#include "core/geometry/Normals.h"
#include "core/geometry/Procedural.h"
#include "core/geometry/Transform.h"
#include "core/geometry/Viewport.h"
#include "core/shade/Lighting.h"

#include <gtest/gtest.h>

#include <utility>

namespace rf {
namespace {

/// An icosphere with every attribute a stage may carry.
Mesh fullMesh() {
    Mesh m = makeIcosphere(2, 1.0);
    std::vector<Vec3> colors(m.vertexCount(), Vec3(0.5, 0.25, 1.0));
    m.colors = std::move(colors);
    computeFaceNormals(m);
    m.faceMaterials.assign(m.triangleCount(), 0u);
    m.space = Space::World;
    return m;
}

Mat4 cameraFromWorld() { return glm::lookAt(Vec3(0.0, 0.5, 4.0), Vec3(0.0), Vec3(0.0, 1.0, 0.0)); }

TEST(MeshSharing, CopyingAMeshCopiesNoArray) {
    const Mesh a = fullMesh();
    const Mesh b = a;
    EXPECT_TRUE(b.positions.sharesWith(a.positions));
    EXPECT_TRUE(b.normals.sharesWith(a.normals));
    EXPECT_TRUE(b.colors.sharesWith(a.colors));
    EXPECT_TRUE(b.indices.sharesWith(a.indices));
    EXPECT_TRUE(b.faceIds.sharesWith(a.faceIds));
    EXPECT_TRUE(b.faceNormals.sharesWith(a.faceNormals));
    EXPECT_TRUE(b.faceMaterials.sharesWith(a.faceMaterials));
}

TEST(MeshSharing, WritingACopyLeavesTheOriginal) {
    const Mesh a = fullMesh();
    const Vec4 p0 = a.positions[0];
    const uint32_t i0 = a.indices[0];
    Mesh b = a;
    b.positions[0] = Vec4(9.0);
    std::swap(b.indices[1], b.indices[2]);
    EXPECT_EQ(a.positions[0], p0);
    EXPECT_EQ(a.indices[0], i0);
    EXPECT_EQ(std::as_const(b).positions[0], Vec4(9.0));
    EXPECT_FALSE(b.positions.sharesWith(a.positions));
    EXPECT_FALSE(b.indices.sharesWith(a.indices));
    // The arrays not written to are still shared.
    EXPECT_TRUE(b.normals.sharesWith(a.normals));
    EXPECT_TRUE(b.faceIds.sharesWith(a.faceIds));
}

TEST(MeshSharing, ViewTransformReplacesPositionsAndNormalsOnly) {
    const Mesh world = fullMesh();
    const Mesh camera = transformMesh(world, cameraFromWorld(), Space::Camera, Precision::Float32);
    EXPECT_FALSE(camera.positions.sharesWith(world.positions));
    EXPECT_FALSE(camera.normals.sharesWith(world.normals));
    EXPECT_FALSE(camera.faceNormals.sharesWith(world.faceNormals));
    EXPECT_EQ(camera.indices.data(), world.indices.data());
    EXPECT_EQ(camera.faceIds.data(), world.faceIds.data());
    EXPECT_EQ(camera.colors.data(), world.colors.data());
    EXPECT_EQ(camera.faceMaterials.data(), world.faceMaterials.data());
}

TEST(MeshSharing, MirrorRewritesIndicesToo) {
    const Mesh world = fullMesh();
    const Mesh mirrored =
        transformMesh(world, scaleMatrix(Vec3(-1, 1, 1)), Space::World, Precision::Float64);
    EXPECT_FALSE(mirrored.indices.sharesWith(world.indices));
    EXPECT_EQ(mirrored.faceIds.data(), world.faceIds.data());
    EXPECT_EQ(mirrored.indices[1], world.indices[2]);
}

TEST(MeshSharing, ProjectionAndViewportReplacePositionsOnly) {
    const Mesh camera =
        transformMesh(fullMesh(), cameraFromWorld(), Space::Camera, Precision::Float32);
    Mesh clip = camera;
    clip.space = Space::Clip;
    clip.positions = transformPoints(
        camera.positions, glm::perspective(0.8, 16.0 / 9.0, 0.1, 100.0), Precision::Float32);
    const Mesh screen = viewportMesh(clip, 320, 180, Precision::Float32);
    EXPECT_FALSE(screen.positions.sharesWith(clip.positions));
    EXPECT_EQ(screen.indices.data(), camera.indices.data());
    EXPECT_EQ(screen.faceIds.data(), camera.faceIds.data());
    EXPECT_EQ(screen.normals.data(), camera.normals.data());
    EXPECT_EQ(screen.colors.data(), camera.colors.data());
    EXPECT_EQ(screen.faceNormals.data(), camera.faceNormals.data());
}

TEST(MeshSharing, ClipPassThroughSharesEverything) {
    Mesh input = fullMesh();
    input.space = Space::Clip;
    std::vector<Vec4> inside;
    for (const Vec4& p : std::as_const(input).positions)
        inside.push_back(Vec4(Vec3(p) * 0.5, 1.0));
    input.positions = std::move(inside);
    // Read through a const reference: data() of a non-const array asks for write access and
    // would detach it from the output it shares with.
    const Mesh& clip = input;
    ClipCounters counters;
    const Mesh out =
        clipMeshHomogeneous(clip, ClipMethod::SutherlandHodgman, 1.0, Precision::Float32, counters);
    EXPECT_EQ(counters.triviallyAccepted, clip.triangleCount());
    EXPECT_EQ(out.positions.data(), clip.positions.data());
    EXPECT_EQ(out.normals.data(), clip.normals.data());
    EXPECT_EQ(out.colors.data(), clip.colors.data());
    EXPECT_EQ(out.indices.data(), clip.indices.data());
    EXPECT_EQ(out.faceIds.data(), clip.faceIds.data());
    EXPECT_EQ(out.faceNormals.data(), clip.faceNormals.data());
}

TEST(MeshSharing, NormalsAndLightingReplaceWhatTheyCompute) {
    const Mesh world = fullMesh();
    Mesh withNormals = world;
    computeVertexNormals(withNormals, true);
    EXPECT_FALSE(withNormals.normals.sharesWith(world.normals));
    EXPECT_TRUE(withNormals.positions.sharesWith(world.positions));
    EXPECT_TRUE(withNormals.indices.sharesWith(world.indices));
    EXPECT_TRUE(withNormals.faceNormals.sharesWith(world.faceNormals));

    LightSet lights;
    lights.lights.push_back(Light{LightType::Point, Vec3(2, 3, 4), Vec3(0, 0, -1), Vec3(1)});
    LightingCounters counters;
    const Mesh phong = shadeMesh(world, lights, Vec3(0, 0, 5), ShadingMode::Phong,
                                 ReflectionModel::Phong, true, false, Precision::Float32, counters);
    EXPECT_TRUE(phong.shadeNormals.sharesWith(world.normals));
    EXPECT_TRUE(phong.positions.sharesWith(world.positions));
    EXPECT_TRUE(phong.indices.sharesWith(world.indices));
    const Mesh gouraud =
        shadeMesh(world, lights, Vec3(0, 0, 5), ShadingMode::Gouraud, ReflectionModel::Phong, true,
                  false, Precision::Float32, counters);
    EXPECT_FALSE(gouraud.colors.sharesWith(world.colors));
    EXPECT_TRUE(gouraud.normals.sharesWith(world.normals));
    EXPECT_TRUE(gouraud.faceIds.sharesWith(world.faceIds));
}

TEST(MeshSharing, SingleInstanceAndSingleMergeShare) {
    const Mesh world = fullMesh();
    const Mat4 m = translationMatrix(Vec3(1, 0, 0));
    const Mesh one =
        instanceMesh(world, std::span<const Mat4>(&m, 1), Space::World, Precision::Float64);
    EXPECT_EQ(one.indices.data(), world.indices.data());
    EXPECT_EQ(one.faceIds.data(), world.faceIds.data());
    EXPECT_EQ(one.colors.data(), world.colors.data());
    const Mesh* list[] = {&world};
    const Mesh merged = mergeMeshes(list);
    EXPECT_EQ(merged.positions.data(), world.positions.data());
    EXPECT_EQ(merged.indices.data(), world.indices.data());
    EXPECT_TRUE(merged.faceMaterials.empty()); // one material: implicit, as for several meshes
}

TEST(OutwardMark, ProceduralShapesAreOutwardAsOrientOutwardLeavesThem) {
    // The mark is honest: without it, the walk flips nothing on any marked shape.
    for (Mesh m :
         {makeCube(1.0), makeIcosphere(3, 2.0), makeTorus(1.0, 0.3, 24, 12), makeGrid(6, 1.0)}) {
        EXPECT_TRUE(m.orientedOutward());
        m.outwardMark = {};
        EXPECT_EQ(orientOutward(m), 0u);
        EXPECT_TRUE(m.orientedOutward());
    }
    EXPECT_FALSE(makeTriangleSoup(10, 1, 1.0).orientedOutward());
}

TEST(OutwardMark, AnyWriteToPositionsOrIndicesDropsIt) {
    Mesh m = makeCube(1.0);
    std::swap(m.indices[1], m.indices[2]); // one triangle turned inward
    EXPECT_FALSE(m.orientedOutward());
    EXPECT_EQ(orientOutward(m), 1u);
    Mesh s = makeIcosphere(1, 1.0);
    s.positions[0] = Vec4(0.0, 0.0, 0.0, 1.0);
    EXPECT_FALSE(s.orientedOutward());
    Mesh c = makeCube(1.0);
    c.normals.assign(c.vertexCount(), Vec3(0, 0, 1)); // other arrays do not matter
    EXPECT_TRUE(c.orientedOutward());
}

TEST(OutwardMark, AffineTransformsKeepItMirrorsIncluded) {
    const Mesh cube = makeCube(1.0);
    EXPECT_TRUE(transformMesh(cube, modelMatrix(Vec3(1, 2, 3), Vec3(10, 20, 30), Vec3(1, 2, 3)),
                              Space::World, Precision::Float64)
                    .orientedOutward());
    Mesh mirrored =
        transformMesh(cube, scaleMatrix(Vec3(1, -1, 1)), Space::World, Precision::Float64);
    EXPECT_TRUE(mirrored.orientedOutward());
    mirrored.outwardMark = {};
    EXPECT_EQ(orientOutward(mirrored), 0u);
    EXPECT_FALSE(
        transformMesh(cube, glm::perspective(0.8, 1.0, 0.1, 10.0), Space::Clip, Precision::Float64)
            .orientedOutward());
}

} // namespace
} // namespace rf
