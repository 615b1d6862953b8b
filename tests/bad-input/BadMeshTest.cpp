// Mesh files that are empty, truncated, binary garbage, with NaN/inf, with out-of-range or
// negative indices, with absurd counts, or with zero-area faces only, in every format
// source.mesh reads. Each run exits 2 naming the file and the problem and leaves no output,
// except zero-area faces, which render an image of background only.
#include "tests/bad-input/BadInput.h"

#include "core/io/Png.h"

#include <random>

namespace rf::test {
namespace {

struct BadMesh {
    std::string file;  ///< name, its extension picks the reader
    std::string bytes; ///< contents
    std::string problem;
};

std::string binaryStl(const std::vector<std::array<float, 9>>& triangles, uint32_t declared) {
    std::string s(80, ' ');
    s.append(reinterpret_cast<const char*>(&declared), 4);
    for (const auto& t : triangles) {
        float normal[3] = {0, 0, 1};
        s.append(reinterpret_cast<const char*>(normal), 12);
        s.append(reinterpret_cast<const char*>(t.data()), 36);
        s.append(2, '\0');
    }
    return s;
}

std::string binaryPly(const std::vector<float>& xyz, const std::vector<int32_t>& faceIndices,
                      int vertexCount, int faceCount) {
    std::string s =
        "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(vertexCount) +
        "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
        std::to_string(faceCount) + "\nproperty list uchar int vertex_indices\nend_header\n";
    s.append(reinterpret_cast<const char*>(xyz.data()), xyz.size() * sizeof(float));
    for (size_t f = 0; f + 2 < faceIndices.size(); f += 3) {
        s += char(3);
        s.append(reinterpret_cast<const char*>(&faceIndices[f]), 12);
    }
    return s;
}

const std::string kTriObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
const std::string kPlyHeader = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 1\n"
                               "property list uchar int vertex_indices\nend_header\n";

std::vector<BadMesh> badMeshes() {
    std::vector<BadMesh> cases{
        // empty
        {"empty.obj", "", "empty"},
        {"empty.off", "", "empty"},
        {"empty.ply", "", "empty"},
        {"empty.stl", "", "empty"},
        {"blank.off", "\n\n  \n# only a comment\n", "empty"},
        {"only_vertices.obj", kTriObj, "no faces"},
        {"zero_triangles.stl", binaryStl({}, 0), "no faces"},
        // truncated
        {"truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1", "needs 3 coordinates"},
        {"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n", "truncated"},
        {"truncated_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "truncated"},
        {"truncated.ply", kPlyHeader + "0 0 0\n1 0 0\n0 1", "truncated"},
        {"no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "end_header"},
        {"truncated_binary.ply", binaryPly({0, 0, 0, 1, 0, 0, 0, 1}, {}, 3, 1), "truncated"},
        {"truncated_binary.stl", binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 2), "truncated"},
        {"truncated.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n",
         "truncated"},
        // absurd counts: refused before anything is allocated
        {"huge_counts.off", "OFF\n353535235358 6 0\n0 0 0\n", "invalid vertex/face counts"},
        {"huge_count.ply",
         "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n0 0 0\n",
         "truncated"},
        {"huge_list.ply", kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n200 0 1 2\n", "truncated"},
        {"huge_count.stl", binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 0xFFFFFFFFu),
         "truncated or corrupt binary STL"},
        // NaN and inf
        {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
        {"inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n", "non-finite"},
        {"overflow.obj", "v 0 0 0\nv 1e400 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite"},
        {"nan.off", "OFF\n3 1 0\n0 0 0\nNaN 0 0\n0 1 0\n3 0 1 2\n", "non-finite"},
        {"inf.ply", kPlyHeader + "0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "non-finite"},
        {"nan_binary.ply",
         binaryPly({0, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0, 1, 0}, {0, 1, 2}, 3,
                   1),
         "non-finite"},
        {"inf.stl",
         "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
         "vertex 0 inf 0\nendloop\nendfacet\nendsolid t\n",
         "non-finite"},
        {"nan_binary.stl",
         binaryStl({{0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0}}, 1),
         "non-finite"},
        // out-of-range and negative indices
        {"out_of_range.obj", kTriObj + "f 1 2 4\n", "out of range"},
        {"zero_index.obj", kTriObj + "f 0 1 2\n", "index 0"},
        {"negative.obj", kTriObj + "f -1 -2 -4\n", "before the first vertex"},
        {"huge_index.obj", kTriObj + "f 1 2 99999999999999999999\n", "not an integer"},
        {"out_of_range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range"},
        {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range"},
        {"out_of_range.ply", kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range"},
        {"negative.ply", kPlyHeader + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range"},
        {"negative_binary.ply", binaryPly({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, -7, 2}, 3, 1),
         "out of range"},
        {"short_face.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "≥ 3"},
        // vertex colours outside [0, 1] (found by fuzz_mesh: OpenMesh's float → byte cast of
        // them was undefined behaviour)
        {"colour_out_of_range.obj", "v 0 0 0 1 2 3\nv 1 0 0 0 0 0\nv 0 1 0 0 0 0\nf 1 2 3\n",
         "components must be in [0, 1]"},
        {"colour_negative.obj", "v 0 0 0 -0.5 0 0\nv 1 0 0 0 0 0\nv 0 1 0 0 0 0\nf 1 2 3\n",
         "components must be in [0, 1]"},
        {"float_colour_out_of_range.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0 510.5 0 0\n1 0 0 0 0 0\n0 1 0 0 0 0\n3 0 1 2\n",
         "components must be in [0, 1]"},
        // a PLY format version that is not a number (found by fuzz_mesh: OpenMesh's header
        // loop spun forever on its failed stream)
        {"format_version.ply",
         "ply\nformat ascii \xb5.0\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
         "malformed format line"},
        {"format_no_version.ply", "ply\nformat ascii\nelement vertex 0\nend_header\n",
         "malformed format line"},
        // normals and texture coordinates: indices out of range, in some corners only, not
        // finite; PLY normals with a component missing
        {"normal_index.obj", kTriObj + "vn 0 0 1\nf 1//1 2//1 3//2\n",
         "normal_index.obj:5: normal index 2 is out of range (the file has 1 normals)"},
        {"texcoord_index.obj", kTriObj + "vt 0 0\nf 1/1 2/3 3/1\n",
         "texcoord_index.obj:5: texture coordinate index 3 is out of range"},
        {"relative_normal.obj", kTriObj + "vn 0 0 1\nf 1//-2 2//1 3//1\n",
         "relative_normal.obj:5: relative normal index -2 points before the first normal"},
        {"some_normals.obj", kTriObj + "vn 0 0 1\nf 1//1 2//1 3//1\nf 3 2 1\n",
         "some_normals.obj:6: a face corner without a normal index"},
        {"nan_normal.obj", kTriObj + "vn 0 0 nan\nf 1//1 2//1 3//1\n",
         "nan_normal.obj:4: normal 1 has a non-finite component"},
        {"partial_normal.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty float nx\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
         "3 0 1 2\n",
         "normal properties nx: give one each of nx, ny and nz"},
        // lines and points only: source.mesh names the source that reads them
        {"polyline.obj", kTriObj + "l 1 2 3\n",
         "only line elements (2 segments): read the file "
         "with source.lines"},
        {"points.obj", kTriObj + "p 1 2 3\n", "read the file with source.points"},
        {"cloud.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
         "point cloud of 3 vertices: read it with source.points"},
        // not the format the extension says
        {"not_ply.ply", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "not a PLY file"},
        {"not_off.off", kTriObj + "f 1 2 3\n", "not an OFF file"},
        {"text.stl", "hello, this is not a mesh\n", "not an STL file"},
    };
    // Binary garbage: the same random bytes under every extension.
    std::mt19937 random(9);
    std::string garbage(4096, '\0');
    for (auto& c : garbage)
        c = char(random() & 0xFF);
    for (const char* ext : {".obj", ".off", ".ply", ".stl"})
        cases.push_back({std::string("garbage") + ext, garbage, ""});
    return cases;
}

class BadInputMesh : public BadInputTest {};

TEST_F(BadInputMesh, EveryBadMeshIsRefusedNamingTheFileAndTheProblem) {
    for (const auto& c : badMeshes()) {
        SCOPED_TRACE(c.file);
        const std::string mesh = writeFile(c.file, c.bytes);
        const std::string graph =
            writeGraph("g.json", meshPipeline({{"shape", "file"}, {"path", mesh}}));
        expectRunRefused(graph, c.file, c.problem);
    }
}

/// source.lines reading `file` → raster.lines → sink.image.
json linesPipeline(const std::string& file) {
    return json{{"format", "rasterflow/1"},
                {"nodes",
                 {{"lines", {{"type", "source.lines"}, {"params", {{"file", file}}}}},
                  {"raster", {{"type", "raster.lines"}}},
                  {"image", {{"type", "sink.image"}, {"params", {{"file", "image.png"}}}}}}},
                {"links", json::array({json::array({"lines.lines", "raster.lines"}),
                                       json::array({"raster.framebuffer", "image.image"})})}};
}

TEST_F(BadInputMesh, LineFilesWithBadElementsAreRefusedNamingFileAndLine) {
    const std::vector<BadMesh> cases{
        {"out_of_range.obj", kTriObj + "l 1 2 7\n",
         "out_of_range.obj:4: line element index 7 is out of range (the file has 3 vertices)"},
        {"short.obj", kTriObj + "l 2\n", "short.obj:4: line element has 1 vertices"},
        {"zero.obj", kTriObj + "l 0 1\n", "zero.obj:4: line element index 0 is invalid"},
        {"mesh.obj", kTriObj + "f 1 2 3\n", "no line elements (OBJ 'l', PLY 'edge'), only faces"},
        {"edge.ply",
         "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
         "property float z\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n"
         "end_header\n0 0 0\n1 0 0\n0 2\n",
         "edge 0: vertex index 2"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.file);
        const std::string file = writeFile(c.file, c.bytes);
        expectRunRefused(writeGraph("g.json", linesPipeline(file)), c.file, c.problem);
    }
    // A good polyline renders.
    writeFile("good.obj", "v 2 2 0\nv 20 2 0\nv 20 15 0\nl 1 2 3\n");
    expectRuns(writeGraph("g.json", linesPipeline("good.obj")));
}

TEST_F(BadInputMesh, RelativePathsAreNamedAsWritten) {
    writeFile("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string graph =
        writeGraph("g.json", meshPipeline({{"shape", "file"}, {"path", "nan.obj"}}));
    expectRunRefused(graph, "nan.obj:2: vertex 2 has a non-finite coordinate", "");
}

TEST_F(BadInputMesh, MissingFileAndFolderAreRefused) {
    fs::create_directories(tmp_ / "folder.obj");
    expectRunRefused(
        writeGraph("g1.json", meshPipeline({{"shape", "file"}, {"path", tmp("nope.obj")}})),
        "nope.obj", "not found");
    expectRunRefused(
        writeGraph("g2.json", meshPipeline({{"shape", "file"}, {"path", tmp("folder.obj")}})),
        "folder.obj", "not a regular file");
}

/// Every pixel of a PNG has the colour of its first pixel.
void expectUniform(const std::string& png) {
    Image image = readPng(png);
    ASSERT_GT(image.width, 0);
    size_t different = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        different += !std::equal(image.rgba.begin() + long(i), image.rgba.begin() + long(i) + 4,
                                 image.rgba.begin());
    EXPECT_EQ(different, 0u) << png << " is not background only";
}

// Zero-area triangles (three distinct collinear vertices, or all three at one point) cover
// no pixel centre: the image is the background only. A face naming one vertex twice is
// dropped while reading, so a file of only those has no faces at all.
TEST_F(BadInputMesh, ZeroAreaFacesOnlyRenderTheBackground) {
    const std::string collinear =
        "v -1 -1 0\nv 0 0 0\nv 1 1 0\nv 0.5 0.5 0\nv 0.5 0.5 0\nv 0.5 0.5 0\n"
        "f 1 2 3\nf 3 2 1\nf 4 5 6\n";
    const std::string mesh = writeFile("flat.obj", collinear);
    auto r = expectRuns(writeGraph("g.json", meshPipeline({{"shape", "file"}, {"path", mesh}})));
    expectUniform(tmp("out/image.png"));

    // The same through the OFF and PLY readers.
    fs::remove_all(tmp("out"));
    writeFile("flat.off", "OFF\n3 1 0\n-1 -1 0\n0 0 0\n1 1 0\n3 0 1 2\n");
    expectRuns(writeGraph("g2.json", meshPipeline({{"shape", "file"}, {"path", tmp("flat.off")}})));
    expectUniform(tmp("out/image.png"));
}

// "OFF 3 1 0" with the counts on the header line (found by fuzz_mesh: OpenMesh read its
// counts from the next line, a vertex, and reserved gigabytes for what it took for a count).
TEST_F(BadInputMesh, OffCountsOnTheHeaderLineAreRead) {
    const std::string mesh =
        writeFile("header_counts.off", "OFF 3 1 0\n-1 -1 0\n1 -1 0\n0 1 0\n3 0 1 2\n");
    expectRuns(writeGraph("g.json", meshPipeline({{"shape", "file"}, {"path", mesh}})));
    Image image = readPng(tmp("out/image.png"));
    // The triangle covers the centre of the view.
    const size_t centre =
        4 * (size_t(image.height / 2) * size_t(image.width) + size_t(image.width / 2));
    EXPECT_FALSE(std::equal(image.rgba.begin() + long(centre),
                            image.rgba.begin() + long(centre) + 4, image.rgba.begin()));
    fs::remove_all(tmp("out"));
    const std::string garbage =
        writeFile("header_zero.off", "OFF 0 0 0\nv 1 0 0\nv 0 1 0\n-f 1 0\n");
    expectRunRefused(writeGraph("g2.json", meshPipeline({{"shape", "file"}, {"path", garbage}})),
                     "header_zero.off", "no faces");
}

TEST_F(BadInputMesh, FacesWithARepeatedVertexOnlyAreRefusedAsHavingNoFaces) {
    const std::string mesh = writeFile("repeated.obj", kTriObj + "f 1 1 2\nf 3 3 3\n");
    expectRunRefused(writeGraph("g.json", meshPipeline({{"shape", "file"}, {"path", mesh}})),
                     "repeated.obj", "no faces");
}

} // namespace
} // namespace rf::test
