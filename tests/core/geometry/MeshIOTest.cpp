// Reading mesh files: valid OBJ/OFF/PLY/STL load exactly; every kind of bad file gives an
// InputError that names the file and the problem, and nothing is printed.
#include "core/geometry/MeshIO.h"

#include "core/Error.h"
#include "core/geometry/Normals.h"

#include "core/geometry/Polygon.h"
#include "core/geometry/Procedural.h"

#include "tests/Requires.h"
#include "tests/TempDirTest.h"
#include "tests/core/geometry/PolygonChecks.h"

#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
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
        BadFile{"bad_truncated_binary.stl", "truncated"},
        BadFile{"bad_binary.off", ":1: binary OFF is not supported; convert the file to text OFF"},
        BadFile{"bad_noff.off", ":1: nOFF (vertices of any dimension) is not supported"},
        BadFile{"bad_partial_colours.obj",
                ":3: vertex 3 has no colour, but vertex 1 has one: give every vertex a colour"},
        BadFile{"bad_colour_word.obj", ":1: vertex 1: colour component 'zero' is not a number"}),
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

// ---- exact reading ---------------------------------------------------------------------------

using MeshIOFile = test::TempDirTest;

/// The double std::from_chars makes of `text` (correctly rounded by the standard).
double fromChars(const std::string& text) {
    double value = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
    EXPECT_EQ(r.ec, std::errc()) << text;
    return value;
}

void expectSameBits(double got, double want, const std::string& what) {
    EXPECT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(want))
        << what << ": got " << std::hexfloat << got << ", want " << want << std::defaultfloat;
}

// Each literal, its correctly rounded double as a hex-float literal. float32 (OpenMesh's
// readers) would give 1000000.5 for the first and 0.100000001490116 for the second.
struct Literal {
    const char* text;
    double value;
};
const Literal kLiterals[] = {
    {"1000000.515625", 0xF4240.84p0},
    {"0.1", 0x1.999999999999ap-4},
    {"0", 0.0},
    {"0.30000000000000004", 0x1.3333333333334p-2},
    {"9007199254740993", 0x1p53},                   // halfway between two doubles: to even
    {"-123456789.98765432", -0x1.d6f3457f35ba7p26}, // 17 significant digits
    {"4.9406564584124654e-324", 0x1p-1074},         // the smallest subnormal
    {"1e-400", 0.0},                                // below it: rounds to zero, finite
    {"+2.5E+3", 2500.0},
    {"-0", -0.0},
    {"0x1.8p1", 3.0}, // C hexadecimal, as strtod reads it
    {"1.7976931348623157e308", 0x1.fffffffffffffp1023},
};

TEST_F(MeshIOFile, ObjCoordinatesAreTheCorrectlyRoundedDoubles) {
    std::string obj;
    for (const Literal& l : kLiterals)
        obj += std::string("v ") + l.text + " " + l.text + " " + l.text + "\n";
    obj += "f 1 2 3\n";
    const Mesh mesh = readMeshFile(writeFile("exact.obj", obj));
    ASSERT_EQ(mesh.vertexCount(), std::size(kLiterals));
    for (size_t i = 0; i < std::size(kLiterals); ++i) {
        const std::string text = kLiterals[i].text;
        for (int k = 0; k < 3; ++k)
            expectSameBits(mesh.positions[i][k], kLiterals[i].value, text);
        expectSameBits(mesh.positions[i].x, std::strtod(text.c_str(), nullptr), text);
        if (text[0] != '+' && text.find('x') == std::string::npos && text != "1e-400")
            expectSameBits(mesh.positions[i].x, fromChars(text), text);
    }
    EXPECT_EQ(mesh.positions[0].x, 1000000.515625);
    EXPECT_EQ(mesh.positions[1].y, 0.1);
}

// OFF, ascii PLY and ascii STL parse their numbers the same way.
TEST_F(MeshIOFile, EveryTextFormatReadsTheSameDoubles) {
    std::string off = "OFF\n" + std::to_string(std::size(kLiterals)) + " 1 0\n";
    std::string ply = "ply\nformat ascii 1.0\nelement vertex " +
                      std::to_string(std::size(kLiterals)) +
                      "\nproperty double x\nproperty double y\nproperty double z\nelement face 1\n"
                      "property list uchar int vertex_indices\nend_header\n";
    std::string stl = "solid exact\n";
    for (size_t i = 0; i < std::size(kLiterals); ++i) {
        const std::string t = kLiterals[i].text;
        // Distinct points, so the STL corners are not welded: (t, i, t).
        const std::string line = t + " " + std::to_string(i) + " " + t + "\n";
        off += line;
        ply += line;
        if (i % 3 == 0)
            stl += "facet normal 0 0 1\nouter loop\n";
        stl += "vertex " + line;
        if (i % 3 == 2)
            stl += "endloop\nendfacet\n";
    }
    off += "3 0 1 2\n";
    ply += "3 0 1 2\n";
    stl += "endsolid exact\n";
    static_assert(std::size(kLiterals) % 3 == 0);
    for (const std::string& file :
         {writeFile("exact.off", off), writeFile("exact.ply", ply), writeFile("exact.stl", stl)}) {
        SCOPED_TRACE(file);
        const Mesh mesh = readMeshFile(file);
        ASSERT_EQ(mesh.vertexCount(), std::size(kLiterals));
        for (size_t i = 0; i < std::size(kLiterals); ++i) {
            expectSameBits(mesh.positions[i].x, kLiterals[i].value, kLiterals[i].text);
            EXPECT_EQ(mesh.positions[i].y, double(i));
            expectSameBits(mesh.positions[i].z, kLiterals[i].value, kLiterals[i].text);
        }
    }
}

/// A binary PLY of `xyz` (3 per vertex) stored as T in the byte order given, one triangle
/// (0, 1, 2), optionally with uchar colours.
template <class T>
std::string binaryPly(const std::vector<T>& xyz, bool bigEndian, const char* type,
                      const std::vector<uint8_t>& rgb = {}) {
    const size_t n = xyz.size() / 3;
    std::string s =
        std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
        " 1.0\ncomment written by MeshIOTest\nelement vertex " + std::to_string(n) + "\nproperty " +
        type + " x\nproperty " + type + " y\nproperty " + type + " z\n" +
        (rgb.empty() ? "" : "property uchar red\nproperty uchar green\nproperty uchar blue\n") +
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    auto append = [&](const void* value, size_t size) {
        char bytes[8];
        std::memcpy(bytes, value, size);
        if (bigEndian != (std::endian::native == std::endian::big))
            std::reverse(bytes, bytes + size);
        s.append(bytes, size);
    };
    for (size_t v = 0; v < n; ++v) {
        for (int k = 0; k < 3; ++k)
            append(&xyz[3 * v + size_t(k)], sizeof(T));
        if (!rgb.empty())
            s.append(reinterpret_cast<const char*>(&rgb[3 * v]), 3);
    }
    s += char(3);
    for (int32_t i : {0, 1, 2})
        append(&i, 4);
    return s;
}

TEST_F(MeshIOFile, BinaryPlyDoublesAreTakenBitForBit) {
    const std::vector<double> xyz = {0.1,
                                     std::nextafter(1.0, 2.0),
                                     -1e300,
                                     0x1p-1074,
                                     std::acos(-1.0),
                                     -0.0,
                                     1000000.515625,
                                     0x1.fffffffffffffp1023,
                                     1.0 / 3.0};
    for (bool bigEndian : {false, true}) {
        SCOPED_TRACE(bigEndian ? "big endian" : "little endian");
        const Mesh mesh =
            readMeshFile(writeFile("doubles.ply", binaryPly(xyz, bigEndian, "double")));
        expectWellFormed(mesh);
        ASSERT_EQ(mesh.vertexCount(), 3u);
        for (size_t v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k)
                expectSameBits(mesh.positions[v][k], xyz[3 * v + size_t(k)], "coordinate");
        EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
        EXPECT_TRUE(mesh.colors.empty());
    }
}

TEST_F(MeshIOFile, BinaryPlyFloatsAreWidenedExactly) {
    const std::vector<float> xyz = {0.1f,  1.0f + 0x1p-23f, -3.4e38f, 0x1p-149f,  16777215.0f,
                                    -0.0f, 1e-3f,           2.5f,     1.0f / 3.0f};
    // uchar colours b are b/255 exactly (51/255 is the double nearest 0.2).
    const std::vector<uint8_t> rgb = {255, 0, 51, 1, 128, 254, 0, 0, 0};
    for (bool bigEndian : {false, true}) {
        SCOPED_TRACE(bigEndian ? "big endian" : "little endian");
        const Mesh mesh =
            readMeshFile(writeFile("floats.ply", binaryPly(xyz, bigEndian, "float", rgb)));
        expectWellFormed(mesh);
        ASSERT_EQ(mesh.vertexCount(), 3u);
        ASSERT_EQ(mesh.colors.size(), 3u);
        for (size_t v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k) {
                expectSameBits(mesh.positions[v][k], double(xyz[3 * v + size_t(k)]), "coordinate");
                EXPECT_EQ(mesh.colors[v][k], rgb[3 * v + size_t(k)] / 255.0);
            }
        EXPECT_EQ(mesh.colors[0].z, 0.2);
    }
}

TEST_F(MeshIOFile, ObjColoursAreReadAsWritten) {
    const Mesh mesh = readMeshFile(
        writeFile("colours.obj", "v 0 0 0 0.1 0.2 0.3\nv 1 0 0 1 0 0\nv 0 1 0 0 0.7 1\nf 1 2 3\n"));
    ASSERT_EQ(mesh.colors.size(), 3u);
    EXPECT_EQ(mesh.colors[0], Vec3(0.1, 0.2, 0.3));
    EXPECT_EQ(mesh.colors[2], Vec3(0, 0.7, 1));
    // "v x y z w": a weight, no colour.
    EXPECT_TRUE(readMeshFile(writeFile("w.obj", "v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n"))
                    .colors.empty());
}

// Vertex i of the file is vertex i of the mesh, faces stay in file order, nothing is split:
// the edge 1–2 is shared by three faces (not a manifold, which OpenMesh split), vertex 6 is
// used by no face.
TEST_F(MeshIOFile, ObjKeepsVertexAndFaceOrder) {
    const Mesh mesh = readMeshFile(writeFile("order.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                          "v 0 0 1\nv 0 -1 0\nv 9 9 9\n"
                                                          "f 5 3 1\nf 4 2 1\nf 1 2 3\n"
                                                          "f 2 1 5\nf -3 -5 -6\n"));
    expectWellFormed(mesh);
    ASSERT_EQ(mesh.vertexCount(), 6u);
    const Vec4 expected[] = {{0, 0, 0, 1}, {1, 0, 0, 1},  {0, 1, 0, 1},
                             {0, 0, 1, 1}, {0, -1, 0, 1}, {9, 9, 9, 1}};
    for (size_t i = 0; i < 6; ++i)
        EXPECT_EQ(mesh.positions[i], expected[i]) << i;
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{4, 2, 0, 3, 1, 0, 0, 1, 2, 1, 0, 4, 3, 1, 0}));
}

// Repeated vertices: once in a row is once; a cycle listed twice is listed once; what is left
// with fewer than three vertices is dropped.
TEST_F(MeshIOFile, RepeatedVerticesInAFace) {
    const Mesh mesh = readMeshFile(writeFile(
        "repeated.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                        "f 1 2 3 3\nf 1 1 2\nf 4 4 4\nf 1 2 3 4 1 2 3 4\nf 2 3 3 2\nf 4 1 2 4\n"));
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2, 0, 2, 3, 3, 0, 1}));
}

// 4OFF vertices are homogeneous.
TEST_F(MeshIOFile, HomogeneousOffIsDividedByW) {
    const Mesh mesh =
        readMeshFile(writeFile("w.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 2\n0 3 0 -4\n3 0 1 2\n"));
    EXPECT_EQ(mesh.positions[1], Vec4(0.5, 0, 0, 1));
    EXPECT_EQ(mesh.positions[2], Vec4(0, -0.75, 0, 1));
}

/// The triangles of faces [first, first + count) of `mesh` as integer points (x, y).
std::vector<test::ITriangle> triangles2d(const Mesh& mesh, size_t first, size_t count) {
    std::vector<test::ITriangle> out;
    for (size_t t = first; t < first + count; ++t) {
        test::ITriangle tri;
        for (int k = 0; k < 3; ++k) {
            const Vec4& p = mesh.positions[mesh.indices[3 * t + size_t(k)]];
            tri[size_t(k)] = {static_cast<long long>(p.x), static_cast<long long>(p.y)};
        }
        out.push_back(tri);
    }
    return out;
}

// A U-shaped octagon and an L-shaped hexagon, each written once per start corner: the
// triangles of every face tile it exactly (area, orientation, each sample inside covered
// once, none in the notch). The plain fan of some of these faces would cover the notch.
TEST_F(MeshIOFile, ConcavePolygonsAreTiledExactly) {
    const std::vector<test::IPoint> u = {{0, 0}, {3, 0}, {3, 3}, {2, 3},
                                         {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    const std::vector<test::IPoint> l = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}};
    for (const auto* shape : {&u, &l}) {
        const size_t n = shape->size();
        std::string obj;
        for (const auto& p : *shape)
            obj += "v " + std::to_string(p.x) + " " + std::to_string(p.y) + " 0\n";
        for (size_t k = 0; k < n; ++k) {
            obj += "f";
            for (size_t i = 0; i < n; ++i)
                obj += " " + std::to_string((k + i) % n + 1);
            obj += "\n";
        }
        const Mesh mesh = readMeshFile(writeFile("concave.obj", obj));
        expectWellFormed(mesh);
        ASSERT_EQ(mesh.triangleCount(), n * (n - 2));
        for (size_t k = 0; k < n; ++k) {
            SCOPED_TRACE((n == 8 ? "U from corner " : "L from corner ") + std::to_string(k));
            std::vector<test::IPoint> ring;
            for (size_t i = 0; i < n; ++i)
                ring.push_back((*shape)[(k + i) % n]);
            const auto tris = triangles2d(mesh, k * (n - 2), n - 2);
            EXPECT_EQ(test::expectTiles(ring, tris), n == 8 ? 7 : 6);
            // The notch: (1.5, 2) for the U, (2, 2) for the L.
            const test::Sample notch = n == 8 ? test::Sample{1.5, 2.0} : test::Sample{2.0, 2.0};
            for (const auto& t : tris)
                EXPECT_FALSE(test::strictlyInside(t, notch));
        }
    }
}

// STL corners are welded into vertices numbered by first appearance (−0 and +0 are one).
TEST(MeshIO, StlCornersAreWeldedInOrderOfFirstAppearance) {
    for (const char* name : {"tetra_ascii.stl", "tetra_binary.stl"}) {
        SCOPED_TRACE(name);
        const Mesh mesh = readMeshFile(dataPath(name));
        ASSERT_EQ(mesh.vertexCount(), 4u);
        EXPECT_EQ(mesh.positions[0], Vec4(0, 0, 0, 1));
        EXPECT_EQ(mesh.positions[1], Vec4(0, 1, 0, 1));
        EXPECT_EQ(mesh.positions[2], Vec4(1, 0, 0, 1));
        EXPECT_EQ(mesh.positions[3], Vec4(0, 0, 1, 1));
        EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 1, 2, 1, 3}));
    }
}

TEST_F(MeshIOFile, StlSignedZerosAreOnePoint) {
    const Mesh mesh = readMeshFile(writeFile(
        "zeros.stl", "solid z\nfacet normal 0 0 1\nouter loop\nvertex -0 0 0\nvertex 1 0 0\n"
                     "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 -1\nouter loop\n"
                     "vertex 0 -0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid z\n"));
    EXPECT_EQ(mesh.vertexCount(), 3u);
    EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 1}));
    EXPECT_TRUE(std::signbit(mesh.positions[0].x)); // the first appearance, as written
}

// A level-5 icosphere (10 242 vertices, 20 480 triangles) written with %.17g reads back bit
// for bit, in the same order.
TEST_F(MeshIOFile, IcosphereRoundTripIsBitIdentical) {
    const Mesh sphere = makeIcosphere(5, 1.5);
    const std::string path = tmp("sphere.obj");
    std::FILE* out = std::fopen(path.c_str(), "w");
    ASSERT_NE(out, nullptr);
    for (const Vec4& p : sphere.positions)
        std::fprintf(out, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
    for (size_t t = 0; t < sphere.triangleCount(); ++t)
        std::fprintf(out, "f %u %u %u\n", sphere.indices[3 * t] + 1, sphere.indices[3 * t + 1] + 1,
                     sphere.indices[3 * t + 2] + 1);
    ASSERT_EQ(std::fclose(out), 0);
    const Mesh mesh = readMeshFile(path);
    expectWellFormed(mesh);
    ASSERT_EQ(mesh.vertexCount(), sphere.vertexCount());
    size_t different = 0;
    for (size_t i = 0; i < mesh.vertexCount(); ++i)
        for (int k = 0; k < 4; ++k)
            different += std::bit_cast<uint64_t>(mesh.positions[i][k]) !=
                         std::bit_cast<uint64_t>(sphere.positions[i][k]);
    EXPECT_EQ(different, 0u);
    EXPECT_EQ(mesh.indices.vec(), sphere.indices.vec());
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

// The vertex counts are the files' own: spider.obj has 762 "v" lines, the STL spiders 722
// distinct points (OpenMesh split vertices where the surface is not a manifold: 780 and 740).
TEST_F(AssimpModels, RegularOnesLoad) {
    struct Expect {
        const char* rel;
        size_t vertices, triangles;
    };
    for (Expect e :
         {Expect{"OBJ/box.obj", 8, 12},
          // 762 "v" lines; its faces name 974 distinct (v, vt, vn) tuples, one vertex each.
          Expect{"OBJ/spider.obj", 974, 1368}, Expect{"OFF/Cube.off", 8, 12},
          Expect{"PLY/cube.ply", 8, 12}, Expect{"PLY/cube_binary.ply", 8, 12},
          Expect{"STL/triangle.stl", 3, 1}, Expect{"STL/Spider_binary.stl", 722, 1312},
          Expect{"STL/Spider_ascii.stl", 722, 1312}}) {
        Mesh mesh = readMeshFile(model(e.rel));
        expectWellFormed(mesh);
        EXPECT_EQ(mesh.vertexCount(), e.vertices) << e.rel;
        EXPECT_EQ(mesh.triangleCount(), e.triangles) << e.rel;
    }
}

TEST_F(AssimpModels, ObjNormalsAndTexcoordsAreThoseOfTheCorners) {
    const Mesh mesh = readMeshFile(model("OBJ/spider.obj"));
    ASSERT_EQ(mesh.normals.size(), mesh.vertexCount());
    ASSERT_EQ(mesh.texcoords.size(), mesh.vertexCount());
    EXPECT_TRUE(mesh.normalsGiven);
    // The first 762 vertices are the file's "v" lines, in order; the copies repeat them.
    size_t copies = 0;
    for (size_t v = 762; v < mesh.vertexCount(); ++v)
        for (size_t w = 0; w < 762; ++w)
            if (mesh.positions[w] == mesh.positions[v]) {
                ++copies;
                break;
            }
    EXPECT_EQ(copies, mesh.vertexCount() - 762);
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

// concave_polygon.obj is one 66-corner face in the plane x = −1.146: a ring with a hole, joined
// by a bridge walked both ways (corners 31 and 32 appear twice). Its 64 triangles all wind like
// the face and add up to its area (OpenMesh dropped the repeated corners and fanned the rest).
TEST_F(AssimpModels, KeyholePolygonIsTiled) {
    const std::string path = model("OBJ/concave_polygon.obj");
    const Mesh mesh = readMeshFile(path);
    expectWellFormed(mesh);
    ASSERT_EQ(mesh.vertexCount(), 64u);
    ASSERT_EQ(mesh.triangleCount(), 64u);
    std::ifstream in(path);
    std::vector<uint32_t> ring;
    for (std::string line; std::getline(in, line);)
        if (line.rfind("f ", 0) == 0) {
            std::istringstream words(line.substr(2));
            for (std::string w; words >> w;)
                ring.push_back(uint32_t(std::stoul(w.substr(0, w.find('/')))) - 1);
        }
    ASSERT_EQ(ring.size(), 66u);
    auto yz = [&](uint32_t v) { return Vec2(mesh.positions[v].y, mesh.positions[v].z); };
    long double ringArea = 0;
    for (size_t i = 0; i < ring.size(); ++i) {
        const Vec2 a = yz(ring[i]), b = yz(ring[(i + 1) % ring.size()]);
        ringArea += (long double)a.x * b.y - (long double)b.x * a.y;
    }
    const int sign = ringArea > 0 ? 1 : -1;
    long double sum = 0;
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        const Vec2 a = yz(mesh.indices[3 * t]), b = yz(mesh.indices[3 * t + 1]),
                   c = yz(mesh.indices[3 * t + 2]);
        EXPECT_EQ(orient2d(a, b, c), sign) << "triangle " << t;
        sum += ((long double)b.x - a.x) * ((long double)c.y - a.y) -
               ((long double)b.y - a.y) * ((long double)c.x - a.x);
    }
    EXPECT_NEAR(double(sum / ringArea), 1.0, 1e-12);
}

TEST_F(AssimpModels, ClosedCubesAreOutward) {
    // box.obj and Cube.off are unit cubes; volume 1 once oriented outward.
    for (const char* rel : {"OBJ/box.obj", "OFF/Cube.off"}) {
        Mesh mesh = readMeshFile(model(rel));
        orientOutward(mesh);
        EXPECT_NEAR(signedVolume(mesh), 1.0, 1e-6) << rel;
    }
}

// Text in UTF-16 or UTF-32 is named as such (it used to read as a file without faces); a
// UTF-8 byte-order mark is skipped, not read as part of the first keyword.
TEST_F(MeshIOFile, WideTextIsNamedAndAUtf8MarkIsSkipped) {
    const std::string ascii = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    const auto widen = [&](bool big, bool mark) {
        std::string out;
        if (mark)
            out += big ? std::string("\xFE\xFF") : std::string("\xFF\xFE");
        for (char c : ascii) {
            if (big)
                out += '\0';
            out += c;
            if (!big)
                out += '\0';
        }
        return out;
    };
    int k = 0;
    for (bool big : {false, true})
        for (bool mark : {false, true})
            for (const char* ext : {".obj", ".off"}) {
                if (std::string(ext) == ".off" && !mark)
                    continue; // OFF text starts "OFF": checked the same way as OBJ below
                const std::string file =
                    writeFile("wide" + std::to_string(k++) + ext, widen(big, mark));
                try {
                    readMeshFile(file);
                    ADD_FAILURE() << file << " was read";
                } catch (const InputError& e) {
                    const std::string what = e.what();
                    EXPECT_NE(what.find(big ? "UTF-16 big endian" : "UTF-16 little endian"),
                              std::string::npos)
                        << what;
                    EXPECT_NE(what.find(file), std::string::npos) << what;
                }
            }
    const Mesh marked = readMeshFile(writeFile("marked.obj", "\xEF\xBB\xBF" + ascii));
    EXPECT_EQ(marked.vertexCount(), 3u);
    EXPECT_EQ(marked.triangleCount(), 1u);
    const Mesh markedPly = readMeshFile(writeFile(
        "marked.ply", "\xEF\xBB\xBFply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nelement face 1\nproperty list uchar "
                      "int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    EXPECT_EQ(markedPly.triangleCount(), 1u);
}

} // namespace
} // namespace rf
