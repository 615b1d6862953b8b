// Normals and texture coordinates of mesh files (OBJ vn/vt with v/vt/vn corners, PLY nx ny nz
// and u v), read exactly and split into one vertex per distinct (v, vt, vn); line and point
// elements (OBJ l and p, PLY edge, PLY point clouds); and the errors of each.
#include "core/geometry/MeshIO.h"

#include "core/Error.h"

#include "tests/TempDirTest.h"

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>
#include <vector>

namespace rf {
namespace {

using MeshAttributes = test::TempDirTest;

void expectSameBits(double got, double want, const std::string& what) {
    EXPECT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(want))
        << what << ": got " << std::hexfloat << got << ", want " << want << std::defaultfloat;
}

/// The message of the InputError `read` throws ("" and a failure when it throws none).
template <class Read> std::string errorOf(Read read) {
    try {
        read();
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError";
    return "";
}

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

// ---- OBJ normals and texture coordinates ----------------------------------------------------

TEST_F(MeshAttributes, ObjNormalsAndTexcoordsAreTheDoublesOfTheirText) {
    const Mesh mesh =
        readMeshFile(writeFile("n.obj", kTriangle + "vn 0.1 0.2 0.3\n"
                                                    "vn -0.30000000000000004 1e-400 0x1.8p1\n"
                                                    "vn 0 0 1\n"
                                                    "vt 0.1 0.7\nvt 1000000.515625 -2.5\n"
                                                    "vt 0.25\n"
                                                    "f 1/1/1 2/2/2 3/3/3\n"));
    ASSERT_EQ(mesh.vertexCount(), 3u);
    ASSERT_EQ(mesh.normals.size(), 3u);
    ASSERT_EQ(mesh.texcoords.size(), 3u);
    EXPECT_TRUE(mesh.normalsGiven);
    expectSameBits(mesh.normals[0].x, 0.1, "0.1");
    expectSameBits(mesh.normals[0].y, 0.2, "0.2");
    expectSameBits(mesh.normals[0].z, 0.3, "0.3");
    expectSameBits(mesh.normals[1].x, -0x1.3333333333334p-2, "-0.30000000000000004");
    expectSameBits(mesh.normals[1].y, 0.0, "1e-400");
    expectSameBits(mesh.normals[1].z, 3.0, "0x1.8p1");
    EXPECT_EQ(mesh.normals[2], Vec3(0, 0, 1));
    expectSameBits(mesh.texcoords[0].x, 0.1, "0.1");
    expectSameBits(mesh.texcoords[0].y, 0.7, "0.7");
    expectSameBits(mesh.texcoords[1].x, 1000000.515625, "1000000.515625");
    expectSameBits(mesh.texcoords[1].y, -2.5, "-2.5");
    EXPECT_EQ(mesh.texcoords[2], Vec2(0.25, 0.0)); // "vt u": v defaults to 0
}

TEST_F(MeshAttributes, ObjGeneralPathReadsTheSameAsTheFastPath) {
    // Tabs, comments and "vt u v w"; relative indices go through the general path.
    const Mesh mesh = readMeshFile(
        writeFile("general.obj", kTriangle + "vn\t0.1 0.2 0.3 # a comment\nvt 0.5 0.25 7\nvt 1 1\n"
                                             "f -3/-2/-1 -2/-1/-1 -1/-1/-1\n"));
    ASSERT_EQ(mesh.vertexCount(), 3u);
    EXPECT_EQ(mesh.normals[0], Vec3(0.1, 0.2, 0.3));
    EXPECT_EQ(mesh.normals[2], Vec3(0.1, 0.2, 0.3));
    EXPECT_EQ(mesh.texcoords[0], Vec2(0.5, 0.25));
    EXPECT_EQ(mesh.texcoords[1], Vec2(1.0, 1.0));
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(MeshAttributes, VtOnlyAndVnOnlyCorners) {
    const Mesh uv = readMeshFile(writeFile("uv.obj", kTriangle + "vt 0 0\nvt 1 0\nvt 0 1\n"
                                                                 "f 1/1 2/2 3/3\n"));
    EXPECT_TRUE(uv.normals.empty());
    EXPECT_FALSE(uv.normalsGiven);
    EXPECT_EQ(uv.texcoords.vec(), (std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}));
    const Mesh n = readMeshFile(writeFile("n.obj", kTriangle + "vn 0 0 1\nf 1//1 2//1 3//1\n"));
    EXPECT_TRUE(n.texcoords.empty());
    EXPECT_EQ(n.normals.vec(), (std::vector<Vec3>(3, Vec3(0, 0, 1))));
}

// Without vt/vn in the faces (vn lines alone do not count), the vertices are the file's.
TEST_F(MeshAttributes, FacesWithoutVtVnKeepTheVertexCountAndOrder) {
    const Mesh mesh =
        readMeshFile(writeFile("plain.obj", kTriangle + "v 5 5 5\nvn 0 0 1\nvt 0 0\nf 3 1 2\n"));
    EXPECT_EQ(mesh.vertexCount(), 4u);
    EXPECT_TRUE(mesh.normals.empty());
    EXPECT_TRUE(mesh.texcoords.empty());
    EXPECT_EQ(mesh.positions[3], Vec4(5, 5, 5, 1));
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{2, 0, 1}));
}

// Each distinct (v, vt, vn) is one vertex: v keeps its index with its first corner's tuple,
// the others follow the file's vertices in order of first appearance.
TEST_F(MeshAttributes, EachDistinctTupleIsOneVertex) {
    // A unit square as two triangles, flat normal; the second triangle gives v1 and v3 other
    // texture coordinates (a seam), and v3 is named with two tuples.
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                            "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
                            "vn 0 0 1\nvn 0 0 -1\n"
                            "f 1/1/1 2/2/1 3/3/1\n"
                            "f 1/5/1 3/3/1 4/4/1\n"
                            "f 3/3/2 1/1/1 2/2/1\n";
    const Mesh mesh = readMeshFile(writeFile("tuples.obj", obj));
    // Tuples: 1/1/1 2/2/1 3/3/1 keep 0 1 2; 1/5/1 → 4; 4/4/1 keeps 3; 3/3/2 → 5.
    ASSERT_EQ(mesh.vertexCount(), 6u);
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 4, 2, 3, 5, 0, 1}));
    EXPECT_EQ(mesh.positions[4], mesh.positions[0]);
    EXPECT_EQ(mesh.positions[5], mesh.positions[2]);
    EXPECT_EQ(mesh.texcoords[4], Vec2(0.5, 0.5));
    EXPECT_EQ(mesh.texcoords[3], Vec2(0, 1));
    EXPECT_EQ(mesh.normals[5], Vec3(0, 0, -1));
    EXPECT_EQ(mesh.normals[2], Vec3(0, 0, 1));
    EXPECT_EQ(mesh.faceIds, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(MeshAttributes, CopiesCarryTheVertexColour) {
    const Mesh mesh = readMeshFile(writeFile("c.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\n"
                                                      "v 0 1 0 0 0 1\nvn 0 0 1\nvn 1 0 0\n"
                                                      "f 1//1 2//1 3//1\nf 1//2 3//2 2//2\n"));
    ASSERT_EQ(mesh.vertexCount(), 6u);
    ASSERT_EQ(mesh.colors.size(), 6u);
    EXPECT_EQ(mesh.colors[3], Vec3(1, 0, 0));
    EXPECT_EQ(mesh.colors[4], Vec3(0, 0, 1));
    EXPECT_EQ(mesh.colors[5], Vec3(0, 1, 0));
}

// A cube whose file gives one normal per face: 8 positions, 24 (v, vn) vertices.
TEST_F(MeshAttributes, CubeWithFaceNormalsHas24Vertices) {
    const std::string obj = "v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\n"
                            "v -1 -1 1\nv 1 -1 1\nv -1 1 1\nv 1 1 1\n"
                            "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
                            "f 1//1 3//1 4//1 2//1\nf 5//2 6//2 8//2 7//2\nf 1//3 2//3 6//3 5//3\n"
                            "f 3//4 7//4 8//4 4//4\nf 1//5 5//5 7//5 3//5\nf 2//6 4//6 8//6 6//6\n";
    const Mesh mesh = readMeshFile(writeFile("cube.obj", obj));
    EXPECT_EQ(mesh.vertexCount(), 24u);
    EXPECT_EQ(mesh.triangleCount(), 12u);
    for (size_t f = 0; f < mesh.triangleCount(); ++f)
        for (int k = 0; k < 3; ++k) // every corner has the normal of its face
            EXPECT_EQ(mesh.normals[mesh.indices[3 * f + size_t(k)]],
                      mesh.normals[mesh.indices[3 * f]]);
}

TEST_F(MeshAttributes, AVertexNoFaceUsesGetsZeroAttributes) {
    const Mesh mesh = readMeshFile(
        writeFile("unused.obj", kTriangle + "v 9 9 9\nvn 0 0 1\nvt 1 1\nf 1/1/1 2/1/1 3/1/1\n"));
    ASSERT_EQ(mesh.vertexCount(), 4u);
    EXPECT_EQ(mesh.normals[3], Vec3(0.0));
    EXPECT_EQ(mesh.texcoords[3], Vec2(0.0));
}

// A polygon with tuples is triangulated on its positions; repeated positions (with different
// tuples) in a row are one corner.
TEST_F(MeshAttributes, PolygonCornersAreComparedByPosition) {
    const Mesh mesh =
        readMeshFile(writeFile("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 1\n"
                                           "f 1/1 2/1 2/2 3/1 4/1\n"));
    EXPECT_EQ(mesh.triangleCount(), 2u); // the quad 1 2 3 4
    // 2/2 is a vertex of its own (the file names it), which the face, naming position 2 twice
    // in a row, does not use: it keeps 2/1.
    EXPECT_EQ(mesh.vertexCount(), 5u);
    for (uint32_t i : mesh.indices)
        EXPECT_LT(i, 4u);
}

TEST_F(MeshAttributes, ObjAttributeErrorsNameFileAndLine) {
    struct Case {
        std::string text, message;
    };
    const std::vector<Case> cases{
        {kTriangle + "vn 0 0 1\nf 1//1 2//1 3//2\n",
         "bad.obj:5: normal index 2 is out of range (the file has 1 normals)"},
        {kTriangle + "vt 0 0\nf 1/1 2/1 3/9\n",
         "bad.obj:5: texture coordinate index 9 is out of range (the file has 1 texture "
         "coordinates)"},
        {kTriangle + "vn 0 0 1\nf 1//1 2//0 3//1\n", "bad.obj:5: normal index 0 is invalid"},
        {kTriangle + "vn 0 0 1\nf 1//1 2//-2 3//1\n",
         "bad.obj:5: relative normal index -2 points before the first normal (1 read so far)"},
        {kTriangle + "vt 0 0\nf 1/x 2/1 3/1\n",
         "bad.obj:5: texture coordinate index 'x' in '1/x' is not an integer"},
        {kTriangle + "f 1/1/1/1 2 3\n", "bad.obj:4: face corner '1/1/1/1' has more than 3 parts"},
        {kTriangle + "vn 0 nan 1\nf 1//1 2//1 3//1\n",
         "bad.obj:4: normal 1 has a non-finite component (nan)"},
        {kTriangle + "vn 0 zero 1\n", "bad.obj:4: normal 1: component 'zero' is not a number"},
        {kTriangle + "vn 0 1\n", "bad.obj:4: normal 1 needs 3 components (vn x y z), got 2"},
        {kTriangle + "vt inf 0\n", "bad.obj:4: texture coordinate 1 has a non-finite component"},
        {kTriangle + "vt\n", "bad.obj:4: texture coordinate 1 needs 1 to 3 components"},
        {kTriangle + "v 1 1 1\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 4\n",
         "bad.obj:7: a face corner without a normal index, but the face on line 6 has one: give "
         "every face corner a normal (v//vn or v/vt/vn) or none"},
        {kTriangle + "vt 0 0\nf 1/1 2 3/1\n",
         "bad.obj:5: a face corner without a texture coordinate index, but the face on line 5 "
         "has one"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const std::string path = writeFile("bad.obj", c.text);
        const std::string message = errorOf([&] { readMeshFile(path); });
        EXPECT_EQ(message.rfind(path, 0), 0u) << message;
        EXPECT_NE(message.find(c.message), std::string::npos) << message;
    }
}

// ---- PLY normals and texture coordinates ----------------------------------------------------

const std::string kPlyVertexHeader = "ply\nformat ascii 1.0\nelement vertex 3\n"
                                     "property double x\nproperty double y\nproperty double z\n";
const std::string kPlyFace = "element face 1\nproperty list uchar int vertex_indices\n";

TEST_F(MeshAttributes, PlyAsciiNormalsAndTexcoordsAreExact) {
    for (const auto& [u, v] : {std::pair{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}}) {
        SCOPED_TRACE(u);
        const std::string ply = kPlyVertexHeader +
                                "property double nx\nproperty double ny\nproperty double nz\n"
                                "property float " +
                                u + "\nproperty float " + v + "\n" + kPlyFace +
                                "end_header\n"
                                "0 0 0 0.1 0.2 0.3 0.1 0.9\n"
                                "1 0 0 0 0 1 1 0\n"
                                "0 1 0 0 0 1 0 1\n"
                                "3 0 1 2\n";
        const Mesh mesh = readMeshFile(writeFile("n.ply", ply));
        ASSERT_EQ(mesh.normals.size(), 3u);
        ASSERT_EQ(mesh.texcoords.size(), 3u);
        EXPECT_TRUE(mesh.normalsGiven);
        expectSameBits(mesh.normals[0].x, 0.1, "0.1");
        expectSameBits(mesh.normals[0].y, 0.2, "0.2");
        expectSameBits(mesh.normals[0].z, 0.3, "0.3");
        // Ascii values are the doubles of their text whatever type the header declares.
        expectSameBits(mesh.texcoords[0].x, 0.1, "0.1");
        expectSameBits(mesh.texcoords[0].y, 0.9, "0.9");
        EXPECT_EQ(mesh.texcoords[2], Vec2(0, 1));
    }
}

TEST_F(MeshAttributes, PlyBinaryFloatNormalsWidenExactly) {
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n"
                      "property float x\nproperty float y\nproperty float z\n"
                      "property float nx\nproperty float ny\nproperty float nz\n"
                      "property double u\nproperty double v\n" +
                      kPlyFace + "end_header\n";
    const float n[3] = {0.1f, 0.2f, 0.3f};
    const double uv[2] = {0.1, 1.0 / 3.0};
    for (int i = 0; i < 3; ++i) {
        const float p[3] = {float(i == 1), float(i == 2), 0.0f};
        ply.append(reinterpret_cast<const char*>(p), sizeof p);
        ply.append(reinterpret_cast<const char*>(n), sizeof n);
        ply.append(reinterpret_cast<const char*>(uv), sizeof uv);
    }
    ply += char(3);
    const int32_t face[3] = {0, 1, 2};
    ply.append(reinterpret_cast<const char*>(face), sizeof face);
    const Mesh mesh = readMeshFile(writeFile("b.ply", ply));
    ASSERT_EQ(mesh.normals.size(), 3u);
    expectSameBits(mesh.normals[2].x, double(0.1f), "0.1f");
    expectSameBits(mesh.normals[2].z, double(0.3f), "0.3f");
    expectSameBits(mesh.texcoords[1].y, 1.0 / 3.0, "1/3");
}

TEST_F(MeshAttributes, PlyAttributeErrors) {
    struct Case {
        std::string text, message;
    };
    const std::vector<Case> cases{
        {kPlyVertexHeader + "property float nx\nproperty float ny\n" + kPlyFace +
             "end_header\n0 0 0 0 0\n1 0 0 0 0\n0 1 0 0 0\n3 0 1 2\n",
         "the vertex element has normal properties nx, ny: give one each of nx, ny and nz"},
        {kPlyVertexHeader + "property float u\n" + kPlyFace +
             "end_header\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n",
         "texture coordinate properties u: give one u"},
        {kPlyVertexHeader + "property float nx\nproperty float ny\nproperty float nz\n" + kPlyFace +
             "end_header\n0 0 0 0 0 1\n1 0 0 0 nan 1\n0 1 0 0 0 1\n3 0 1 2\n",
         "vertex 1 has a non-finite normal component (ny)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.message);
        const std::string path = writeFile("bad.ply", c.text);
        const std::string message = errorOf([&] { readMeshFile(path); });
        EXPECT_EQ(message.rfind(path, 0), 0u) << message;
        EXPECT_NE(message.find(c.message), std::string::npos) << message;
    }
}

// ---- line and point elements -----------------------------------------------------------------

TEST_F(MeshAttributes, ObjPolylineGivesConsecutiveSegments) {
    const Lines lines = readLinesFile(
        writeFile("polyline.obj", "v 0 0 0\nv 1 0.5 0\nv 2.25 0.1 -1\nv 0.1 0.2 0.3\nl 1 2 3 4\n"));
    EXPECT_EQ(lines.space, Space::Object);
    ASSERT_EQ(lines.segmentCount(), 3u);
    const std::vector<Vec4> expected{{0, 0, 0, 1},       {1, 0.5, 0, 1},     {1, 0.5, 0, 1},
                                     {2.25, 0.1, -1, 1}, {2.25, 0.1, -1, 1}, {0.1, 0.2, 0.3, 1}};
    EXPECT_EQ(lines.points, expected);
    EXPECT_EQ(lines.ids, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(MeshAttributes, SeveralObjLinesRelativeIndicesAndTexcoords) {
    const Lines lines = readLinesFile(
        writeFile("lines.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\nvt 1 0\nl 1/1 2/2\nv 1 1 0\nl -1 -3\n"));
    ASSERT_EQ(lines.segmentCount(), 2u);
    EXPECT_EQ(lines.points[2], Vec4(1, 1, 0, 1));
    EXPECT_EQ(lines.points[3], Vec4(0, 0, 0, 1));
}

TEST_F(MeshAttributes, PlyEdgesAreSegments) {
    const std::string ply = kPlyVertexHeader +
                            "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
                            "end_header\n0 0 0\n0.5 0 0\n0 0.25 0\n0 1\n2 0\n";
    const Lines lines = readLinesFile(writeFile("edges.ply", ply));
    ASSERT_EQ(lines.segmentCount(), 2u);
    EXPECT_EQ(lines.points,
              (std::vector<Vec4>{{0, 0, 0, 1}, {0.5, 0, 0, 1}, {0, 0.25, 0, 1}, {0, 0, 0, 1}}));
    const std::string bad =
        writeFile("bad_edge.ply", kPlyVertexHeader + "element edge 1\nproperty int vertex1\n"
                                                     "property int vertex2\nend_header\n"
                                                     "0 0 0\n1 0 0\n0 1 0\n0 3\n");
    EXPECT_NE(errorOf([&] { readLinesFile(bad); }).find("edge 0: vertex index 3"),
              std::string::npos);
}

TEST_F(MeshAttributes, ObjPointElementsAndPointClouds) {
    const Points p =
        readPointsFile(writeFile("p.obj", "v 0 0 0 1 0 0\nv 1 2 3 0 1 0\nv 4 5 6 0 0 1\np 3 1\n"));
    EXPECT_EQ(p.positions, (std::vector<Vec4>{{4, 5, 6, 1}, {0, 0, 0, 1}}));
    EXPECT_EQ(p.colors, (std::vector<Vec3>{{0, 0, 1}, {1, 0, 0}}));
    EXPECT_EQ(p.ids, (std::vector<uint32_t>{0, 1}));
    // Without p elements, every vertex; a PLY with vertices only is a point cloud.
    const Points all = readPointsFile(writeFile("v.obj", "v 0.1 0 0\nv 0 0.2 0\n"));
    EXPECT_EQ(all.positions, (std::vector<Vec4>{{0.1, 0, 0, 1}, {0, 0.2, 0, 1}}));
    EXPECT_TRUE(all.colors.empty());
    const Points cloud = readPointsFile(
        writeFile("cloud.ply", kPlyVertexHeader + "end_header\n0.1 0.2 0.3\n1 1 1\n-1 0 2\n"));
    ASSERT_EQ(cloud.positions.size(), 3u);
    expectSameBits(cloud.positions[0].z, 0.3, "0.3");
}

TEST_F(MeshAttributes, FilesOfLinesOrPointsTellWhichSourceReadsThem) {
    const std::string lines = writeFile("l.obj", kTriangle + "l 1 2 3\n");
    EXPECT_NE(errorOf([&] { readMeshFile(lines); })
                  .find("mesh has no faces, only line elements (2 segments): read the file with "
                        "source.lines"),
              std::string::npos);
    const std::string points = writeFile("p.obj", kTriangle + "p 1 2 3\n");
    EXPECT_NE(errorOf([&] {
                  readMeshFile(points);
              }).find("only point elements (3 points): read the file with source.points"),
              std::string::npos);
    const std::string cloud =
        writeFile("cloud.ply", kPlyVertexHeader + "end_header\n0 0 0\n1 0 0\n0 1 0\n");
    EXPECT_NE(errorOf([&] {
                  readMeshFile(cloud);
              }).find("the file is a point cloud of 3 vertices: read it with source.points"),
              std::string::npos);
    const std::string mesh = writeFile("f.obj", kTriangle + "f 1 2 3\n");
    EXPECT_NE(errorOf([&] { readLinesFile(mesh); })
                  .find("no line elements (OBJ 'l', PLY 'edge'), only faces (1): read it with "
                        "source.mesh"),
              std::string::npos);
}

TEST_F(MeshAttributes, LineAndPointElementErrorsNameTheLine) {
    struct Case {
        std::string text, message;
    };
    const std::vector<Case> cases{
        {kTriangle + "l 1 5\n", "bad.obj:4: line element index 5 is out of range (the file has 3 "
                                "vertices)"},
        {kTriangle + "l 1\n", "bad.obj:4: line element has 1 vertices, needs at least 2"},
        {kTriangle + "l 1 -4\n", "bad.obj:4: relative line element index -4 points before the "
                                 "first vertex"},
        {kTriangle + "l 1/2 2\n", "bad.obj:4: texture coordinate index 2 is out of range"},
        {kTriangle + "p 0\n", "bad.obj:4: point element index 0 is invalid"},
        {kTriangle + "p\n", "bad.obj:4: point element names no vertex"},
        {kTriangle + "p 4\n", "bad.obj:4: point element index 4 is out of range"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const std::string path = writeFile("bad.obj", c.text);
        const std::string message = errorOf([&] { readLinesFile(path); });
        EXPECT_EQ(message.rfind(path, 0), 0u) << message;
        EXPECT_NE(message.find(c.message), std::string::npos) << message;
    }
}

} // namespace
} // namespace rf
