// Reading mesh files: valid OBJ/OFF/PLY/STL load exactly; every kind of bad file gives an
// InputError that names the file and the problem, and nothing is printed.
#include "core/geometry/MeshIO.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"

#include "tests/Requires.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace rf {
namespace {

std::string dataPath(const std::string& name) {
    return std::string(RF_SOURCE_DIR) + "/tests/data/meshes/" + name;
}

const char* kAssimpModels = "/usr/share/assimp/models";

/// Every face id is its index, every w is 1, every index is in range.
void expectWellFormed(const Mesh& mesh) {
    EXPECT_EQ(mesh.space, Space::Object);
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    ASSERT_EQ(mesh.faceIds.size(), mesh.triangleCount());
    for (size_t f = 0; f < mesh.faceIds.size(); ++f)
        EXPECT_EQ(mesh.faceIds[f], f);
    for (uint32_t i : mesh.indices)
        EXPECT_LT(i, mesh.vertexCount());
    for (const Vec4& p : mesh.positions) {
        EXPECT_TRUE(isFinite(p));
        EXPECT_EQ(p.w, 1.0);
    }
    EXPECT_TRUE(mesh.colors.empty() || mesh.colors.size() == mesh.vertexCount());
}

/// The tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) of the test files: volume 1/6, outward.
void expectTetra(const Mesh& mesh) {
    expectWellFormed(mesh);
    EXPECT_EQ(mesh.vertexCount(), 4u);
    EXPECT_EQ(mesh.triangleCount(), 4u);
    EXPECT_NEAR(signedVolume(mesh), 1.0 / 6.0, 1e-7); // float32 files: 1e-7 is ample
}

TEST(MeshIO, ObjQuadIsFanTriangulated) {
    Mesh mesh = readMeshFile(dataPath("pyramid.obj"));
    expectWellFormed(mesh);
    EXPECT_EQ(mesh.vertexCount(), 5u);
    EXPECT_EQ(mesh.triangleCount(), 6u); // quad → 2, plus 4 triangles
    // The fan of "f 1 4 3 2" is (1,4,3), (1,3,2) in file numbering: 0-based (0,3,2), (0,2,1).
    EXPECT_EQ(mesh.indices[0], 0u);
    EXPECT_EQ(mesh.indices[1], 3u);
    EXPECT_EQ(mesh.indices[2], 2u);
    EXPECT_EQ(mesh.indices[3], 0u);
    EXPECT_EQ(mesh.indices[4], 2u);
    EXPECT_EQ(mesh.indices[5], 1u);
    // Pyramid of base 1 and height 1: volume 1/3, positive = counter-clockwise from outside.
    EXPECT_NEAR(signedVolume(mesh), 1.0 / 3.0, 1e-12);
    EXPECT_EQ(mesh.positions[4], Vec4(0.5, 0.5, 1.0, 1.0));
}

TEST(MeshIO, ObjRelativeIndices) {
    Mesh mesh = readMeshFile(dataPath("relative.obj"));
    ASSERT_EQ(mesh.triangleCount(), 1u);
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(MeshIO, OffWithComment) { expectTetra(readMeshFile(dataPath("tetra.off"))); }
TEST(MeshIO, PlyBinary) { expectTetra(readMeshFile(dataPath("tetra_binary.ply"))); }
TEST(MeshIO, StlAscii) { expectTetra(readMeshFile(dataPath("tetra_ascii.stl"))); }
TEST(MeshIO, StlBinary) {
    Mesh mesh = readMeshFile(dataPath("tetra_binary.stl"));
    expectTetra(mesh); // the 12 STL corners are merged into 4 vertices
    EXPECT_TRUE(mesh.colors.empty());
}

TEST(MeshIO, PlyVertexColoursScaledToUnit) {
    Mesh mesh = readMeshFile(dataPath("tetra_colored.ply"));
    expectTetra(mesh);
    ASSERT_EQ(mesh.colors.size(), 4u);
    EXPECT_EQ(mesh.colors[0], Vec3(1, 0, 0));
    EXPECT_EQ(mesh.colors[1], Vec3(0, 1, 0));
    EXPECT_EQ(mesh.colors[2], Vec3(0, 0, 1));
    EXPECT_EQ(mesh.colors[3], Vec3(1, 1, 1));
}

TEST(MeshIO, DegenerateFaceIsDroppedSilently) {
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    Mesh mesh = readMeshFile(dataPath("degenerate_face.off"));
    const std::string err = testing::internal::GetCapturedStderr();
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_EQ(mesh.triangleCount(), 1u);
    EXPECT_EQ(err, "");
    EXPECT_EQ(out, "");
}

struct BadFile {
    const char* name;
    const char* reason; ///< expected part of the message
};

class MeshIOBadFile : public testing::TestWithParam<BadFile> {};

TEST_P(MeshIOBadFile, ThrowsInputErrorNamingPathAndReason) {
    const std::string path = dataPath(GetParam().name);
    testing::internal::CaptureStderr();
    std::string message;
    try {
        readMeshFile(path);
        ADD_FAILURE() << "no error for " << path;
    } catch (const InputError& e) {
        message = e.what();
    }
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_EQ(message.rfind(path, 0), 0u) << message; // starts with the path
    EXPECT_NE(message.find(GetParam().reason), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Files, MeshIOBadFile,
    testing::Values(
        BadFile{"does_not_exist.obj", "file not found"},
        BadFile{"bad_format.xyz", "unknown mesh format '.xyz'"},
        BadFile{"bad_empty.obj", "file is empty"}, BadFile{"bad_no_faces.obj", "no faces"},
        BadFile{"bad_index.obj", ":5: face index 7 is out of range"},
        BadFile{"bad_zero_index.obj", "index 0 is invalid"},
        BadFile{"bad_negative_index.obj", "relative face index -4"},
        BadFile{"bad_nan.obj", ":2: vertex 2 has a non-finite coordinate"},
        BadFile{"bad_malformed.obj", "'zero' is not a number"},
        BadFile{"bad_short_face.obj", "face has 2 vertices"},
        BadFile{"bad_truncated.off", "truncated"},
        BadFile{"bad_index.off", "vertex index 3 is out of range"},
        BadFile{"bad_negative_index.off", "vertex index -1 is out of range"},
        BadFile{"bad_inf.off", "vertex 1 has a non-finite coordinate"},
        BadFile{"bad_header.off", "not an OFF file"}, BadFile{"bad_index.ply", "out of range"},
        BadFile{"bad_index_binary.ply", "face 1: vertex index 9"},
        BadFile{"bad_nan.ply", "vertex 2 has a non-finite coordinate"},
        BadFile{"bad_nan_binary.ply", "vertex 2 has a non-finite coordinate"},
        BadFile{"bad_truncated.ply", "truncated"}, BadFile{"bad_truncated_binary.ply", "truncated"},
        BadFile{"bad_no_end_header.ply", "end_header"}, BadFile{"bad_nan.stl", "non-finite"},
        BadFile{"bad_nan_binary.stl", "triangle 1 has a non-finite"},
        BadFile{"bad_truncated.stl", "malformed STL"},
        BadFile{"bad_truncated_binary.stl", "truncated"}),
    [](const testing::TestParamInfo<BadFile>& p) {
        std::string n = p.param.name;
        for (char& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return n;
    });

TEST(MeshIO, DirectoryIsNotAFile) {
    EXPECT_THROW(readMeshFile(std::string(RF_SOURCE_DIR) + "/tests/data/meshes"), InputError);
}

// ---- assimp's test models (Debian package assimp-testmodels) ---------------------------------

class AssimpModels : public testing::Test {
protected:
    void SetUp() override {
        RF_REQUIRE(std::filesystem::exists(kAssimpModels),
                   "assimp-testmodels is not installed (" << kAssimpModels << ")");
    }
    static std::string model(const std::string& rel) {
        return std::string(kAssimpModels) + "/" + rel;
    }
};

TEST_F(AssimpModels, InvalidOnesGiveInputError) {
    for (const char* rel :
         {"invalid/empty.obj", "invalid/empty.off", "invalid/empty.ply", "invalid/malformed.obj",
          "invalid/malformed2.obj", "invalid/OutOfMemory.off", "OFF/invalid.off"}) {
        testing::internal::CaptureStderr();
        EXPECT_THROW(readMeshFile(model(rel)), InputError) << rel;
        EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << rel;
    }
}

TEST_F(AssimpModels, RegularOnesLoad) {
    struct Expect {
        const char* rel;
        size_t vertices, triangles;
    };
    for (Expect e :
         {Expect{"OBJ/box.obj", 8, 12}, Expect{"OBJ/spider.obj", 780, 1368},
          Expect{"OFF/Cube.off", 8, 12}, Expect{"PLY/cube.ply", 8, 12},
          Expect{"PLY/cube_binary.ply", 8, 12}, Expect{"STL/triangle.stl", 3, 1},
          Expect{"STL/Spider_binary.stl", 740, 1312}, Expect{"STL/Spider_ascii.stl", 740, 1312}}) {
        Mesh mesh = readMeshFile(model(e.rel));
        expectWellFormed(mesh);
        EXPECT_EQ(mesh.vertexCount(), e.vertices) << e.rel;
        EXPECT_EQ(mesh.triangleCount(), e.triangles) << e.rel;
    }
}

TEST_F(AssimpModels, ObjVertexColours) {
    Mesh mesh = readMeshFile(model("OBJ/cube_with_vertexcolors.obj"));
    ASSERT_EQ(mesh.colors.size(), mesh.vertexCount());
    for (const Vec3& c : mesh.colors)
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(c[k], 0.0);
            EXPECT_LE(c[k], 1.0);
        }
}

TEST_F(AssimpModels, ClosedCubesAreOutward) {
    // box.obj and Cube.off are unit cubes; volume 1 once oriented outward.
    for (const char* rel : {"OBJ/box.obj", "OFF/Cube.off"}) {
        Mesh mesh = readMeshFile(model(rel));
        orientOutward(mesh);
        EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-6) << rel;
    }
}

} // namespace
} // namespace rf
