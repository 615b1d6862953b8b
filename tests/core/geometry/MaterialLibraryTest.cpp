// OBJ materials: mtllib / usemtl and the .mtl statements the lecture's lighting uses (Ka, Kd,
// Ks, Ns) and the diffuse texture (map_Kd), read exactly; what a real file gets wrong is a
// note, what a library says wrongly an error naming its line.
#include "core/Error.h"
#include "core/geometry/MeshIO.h"
#include "tests/TempDirTest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace rf::test {
namespace {

using ::testing::HasSubstr;

class MaterialLibrary : public TempDirTest {};

// Two quads and a triangle: faces before any usemtl, a named material, one a library does not
// define; the quads are triangulated, each triangle keeping its face's material.
const char* kObj = "mtllib two.mtl\n"
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
                   "f 1 2 3\n"
                   "usemtl Red Paint \n"
                   "f 1 2 3 4\n"
                   "usemtl missing\n"
                   "f 2 5 3\n"
                   "usemtl Textured # a comment\n"
                   "f 1 2 3 4\n";

const char* kMtl = "# two materials\n"
                   "newmtl Red Paint\n"
                   "Ka 0.2 0.1 0.0\n"
                   "Kd 0.8\n"
                   "Ks 0.25 0.5 0.75\n"
                   "Ns 96.078431\n"
                   "d 1.0\nillum 2\n"
                   "newmtl Textured\r\n"
                   "Kd 1 1 1\r\n"
                   "map_Kd -s 1 1 1 -clamp on .\\sub dir\\wood grain.jpg\r\n";

TEST_F(MaterialLibrary, StatementsAreReadExactly) {
    writeFile("two.mtl", kMtl);
    const auto m = readMaterialLibrary(tmp("two.mtl"));
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0].name, "Red Paint");
    EXPECT_EQ(m[0].ka, Vec3(0.2, 0.1, 0.0));
    EXPECT_EQ(m[0].kd, Vec3(0.8)); // one value: all three channels
    EXPECT_EQ(m[0].ks, Vec3(0.25, 0.5, 0.75));
    EXPECT_EQ(m[0].shininess, 96.078431);
    EXPECT_EQ(m[0].diffuseMap, "");
    EXPECT_EQ(m[1].name, "Textured");
    EXPECT_EQ(m[1].ka, Material{}.ka); // not given: the default
    EXPECT_EQ(m[1].kd, Vec3(1.0));
    // Options read past; '\' as '/', "./" dropped, spaces kept, beside the library.
    EXPECT_EQ(m[1].diffuseMap, (tmp_ / "sub dir" / "wood grain.jpg").string());
}

TEST_F(MaterialLibrary, FacesTakeTheMaterialTheirLastUsemtlNames) {
    writeFile("two.mtl", kMtl);
    std::vector<std::string> notes;
    const Mesh mesh = readMeshFile(writeFile("m.obj", kObj), &notes);
    ASSERT_EQ(mesh.triangleCount(), 6u);
    // [0] the source's own, then the defined names in order of first use.
    ASSERT_EQ(mesh.materials.size(), 3u);
    EXPECT_EQ(mesh.materials[1].name, "Red Paint");
    EXPECT_EQ(mesh.materials[2].name, "Textured");
    const std::vector<uint32_t> want{0, 1, 1, 0, 2, 2};
    EXPECT_EQ(std::vector<uint32_t>(mesh.faceMaterials.begin(), mesh.faceMaterials.end()), want);
    ASSERT_EQ(notes.size(), 1u);
    EXPECT_THAT(notes[0], HasSubstr("m.obj:10: material 'missing' is not defined"));
}

TEST_F(MaterialLibrary, MaterialsBeforeTheLibraryLineAndDegenerateFaces) {
    writeFile("lib.mtl", "newmtl A\nKd 0 1 0\n");
    // usemtl before mtllib; the degenerate face is dropped with its material.
    const Mesh mesh = readMeshFile(writeFile("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                      "usemtl A\nf 1 2 3\nf 1 1 2\n"
                                                      "mtllib lib.mtl\n"
                                                      "usemtl B\nf 3 2 1\n"));
    ASSERT_EQ(mesh.triangleCount(), 2u);
    ASSERT_EQ(mesh.materials.size(), 2u);
    EXPECT_EQ(mesh.materials[1].kd, Vec3(0, 1, 0));
    EXPECT_EQ(std::vector<uint32_t>(mesh.faceMaterials.begin(), mesh.faceMaterials.end()),
              (std::vector<uint32_t>{1, 0}));
}

TEST_F(MaterialLibrary, AMissingLibraryIsANoteAndTheMeshHasOneMaterial) {
    std::vector<std::string> notes;
    const Mesh mesh = readMeshFile(
        writeFile("m.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl A\nf 1 2 3\n"),
        &notes);
    EXPECT_EQ(mesh.materials.size(), 1u);
    EXPECT_TRUE(mesh.faceMaterials.empty());
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_THAT(notes[0], HasSubstr("m.obj:1: material library 'gone.mtl' not found"));
    EXPECT_THAT(notes[1], HasSubstr("m.obj:5: material 'A' is not defined"));
}

TEST_F(MaterialLibrary, AMalformedLibraryIsAnErrorNamingItsLine) {
    const struct {
        const char* text;
        const char* message;
    } cases[] = {
        {"newmtl a\nKd 0.5 x 0.5\n", "bad.mtl:2: 'Kd': 'x' is not a finite number"},
        {"newmtl a\nKa 1 2\n", "bad.mtl:2: 'Ka' needs 1 or 3 numbers"},
        {"newmtl a\nKs -1\n", "bad.mtl:2: 'Ks': '-1' is not a finite number ≥ 0"},
        {"newmtl a\nKd spectral file.rfl 1\n", "bad.mtl:2: 'Kd': 'spectral'"},
        {"Kd 1 1 1\n", "bad.mtl:1: 'Kd' before the first newmtl"},
        {"newmtl a\nNs nan\n", "bad.mtl:2: 'Ns' needs one number in [0, 1e9]"},
        {"newmtl a\nmap_Kd\n", "bad.mtl:2: 'map_Kd' names no file"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.text);
        writeFile("bad.mtl", c.text);
        try {
            readMaterialLibrary(tmp("bad.mtl"));
            ADD_FAILURE() << "no error";
        } catch (const InputError& e) {
            EXPECT_THAT(e.what(), HasSubstr(c.message));
        }
        // Through the OBJ that names it: the same error.
        const std::string obj =
            writeFile("m.obj", "mtllib bad.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
        EXPECT_THROW(readMeshFile(obj), InputError);
    }
}

} // namespace
} // namespace rf::test
