// The VTK files probes and sink.vtk write, read back with VTK's own readers and compared with
// the values the engine computes; and the command-line promises around probes.
#include "vtk/VtkData.h"
#include "tests/TempDirTest.h"
#include "core/clip/Outcode.h"
#include "core/engine/Engine.h"
#include "tests/cli/RunProcess.h"

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>

namespace {

namespace fs = std::filesystem;
using rf::test::describe;
using rf::test::rasterflow;
using rf::test::readText;

const std::string kDefault = "graphs/default.json";

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

/// A fresh folder per test, removed when the test passes.
using VtkTmp = rf::test::TempDirTest;

using VtkFilesTest = VtkTmp;
using VtkCliTest = VtkTmp;

vtkSmartPointer<vtkPolyData> readPoly(const fs::path& file) {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    EXPECT_TRUE(reader->CanReadFile(file.c_str())) << file;
    reader->SetFileName(file.c_str());
    reader->Update();
    return reader->GetOutput();
}

vtkSmartPointer<vtkImageData> readImage(const fs::path& file) {
    auto reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
    EXPECT_TRUE(reader->CanReadFile(file.c_str())) << file;
    reader->SetFileName(file.c_str());
    reader->Update();
    return reader->GetOutput();
}

/// The same values the CLI computes, through the engine API.
rf::RunResult runEngine(const std::string& graphFile, const std::vector<std::string>& probes,
                        const fs::path& out) {
    rf::Registry registry;
    rf::loadDefaultPlugins(registry, RF_BIN_DIR);
    std::vector<rf::Diagnostic> diagnostics;
    rf::Graph graph = rf::loadGraph(graphFile, diagnostics);
    rf::validateGraph(graph, registry, diagnostics);
    rf::Plan plan = rf::planGraph(graph, registry, probes, false, diagnostics);
    rf::throwIfAny(diagnostics);
    rf::ExecOptions exec;
    exec.outputDir = out;
    return rf::executeGraph(graph, registry, plan, exec);
}

/// Every tuple of `array` equals `expected` exactly (3 components).
template <class V>
void expectVectors(vtkDataArray* array, const std::vector<V>& expected, const char* what) {
    ASSERT_NE(array, nullptr) << what << " missing";
    ASSERT_EQ(array->GetNumberOfTuples(), vtkIdType(expected.size())) << what;
    ASSERT_EQ(array->GetNumberOfComponents(), 3) << what;
    for (size_t i = 0; i < expected.size(); ++i)
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(array->GetComponent(vtkIdType(i), c), double(expected[i][c]))
                << what << " tuple " << i << " component " << c;
}

void expectMeshFile(const fs::path& file, const rf::Mesh& mesh, const std::string& space) {
    auto poly = readPoly(file);
    ASSERT_TRUE(poly);
    EXPECT_EQ(rf::vtk::fieldString(poly, "rf_kind"), "mesh");
    EXPECT_EQ(rf::vtk::fieldString(poly, "rf_space"), space);
    ASSERT_EQ(poly->GetNumberOfPoints(), vtkIdType(mesh.vertexCount()));
    ASSERT_EQ(poly->GetNumberOfPolys(), vtkIdType(mesh.triangleCount()));
    auto* w = poly->GetPointData()->GetArray("w");
    ASSERT_NE(w, nullptr);
    for (size_t i = 0; i < mesh.vertexCount(); ++i) {
        double p[3];
        poly->GetPoint(vtkIdType(i), p);
        ASSERT_EQ(p[0], mesh.positions[i].x) << "point " << i;
        ASSERT_EQ(p[1], mesh.positions[i].y) << "point " << i;
        ASSERT_EQ(p[2], mesh.positions[i].z) << "point " << i;
        ASSERT_EQ(w->GetTuple1(vtkIdType(i)), mesh.positions[i].w) << "w " << i;
    }
    // Connectivity: the triangles index the same vertices.
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (size_t t = 0; t < mesh.triangleCount(); t += 97) {
        poly->GetCellPoints(vtkIdType(t), ids);
        ASSERT_EQ(ids->GetNumberOfIds(), 3);
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(ids->GetId(k), vtkIdType(mesh.indices[3 * t + size_t(k)]));
    }
    auto* pd = poly->GetPointData();
    auto* cd = poly->GetCellData();
    EXPECT_EQ(pd->GetArray("normals") != nullptr, !mesh.normals.empty());
    if (!mesh.normals.empty())
        expectVectors(pd->GetArray("normals"), mesh.normals.vec(), "normals");
    EXPECT_EQ(pd->GetArray("colors") != nullptr, !mesh.colors.empty());
    if (!mesh.colors.empty())
        expectVectors(pd->GetArray("colors"), mesh.colors.vec(), "colors");
    EXPECT_EQ(cd->GetArray("face_normal") != nullptr, !mesh.faceNormals.empty());
    if (!mesh.faceNormals.empty())
        expectVectors(cd->GetArray("face_normal"), mesh.faceNormals.vec(), "face_normal");
    EXPECT_EQ(cd->GetArray("face_color") != nullptr, !mesh.faceColors.empty());
    if (!mesh.faceColors.empty())
        expectVectors(cd->GetArray("face_color"), mesh.faceColors.vec(), "face_color");
    auto* faceId = cd->GetArray("face_id");
    ASSERT_EQ(faceId != nullptr, !mesh.faceIds.empty());
    for (size_t t = 0; t < mesh.faceIds.size(); ++t)
        ASSERT_EQ(faceId->GetTuple1(vtkIdType(t)), double(mesh.faceIds[t])) << "face " << t;
    auto* outcode = pd->GetArray("outcode");
    EXPECT_EQ(outcode != nullptr, space == "clip");
    if (outcode) {
        for (size_t i = 0; i < mesh.vertexCount(); ++i) {
            ASSERT_EQ(unsigned(outcode->GetTuple1(vtkIdType(i))),
                      rf::outcodeClip(mesh.positions[i]))
                << "outcode " << i;
        }
    }
}

TEST_F(VtkFilesTest, ProbedMeshesReadBackWithTheEnginesPointsAndArrays) {
    std::vector<std::string> probes{"mesh.mesh",       "lighting.mesh", "view.mesh",
                                    "projection.mesh", "viewport.mesh", "visibility.framebuffer"};
    std::vector<std::string> args{"run", kDefault, "-q", "-o", (tmp_ / "cli").string()};
    for (auto& p : probes)
        args.insert(args.end(), {"--probe", p});
    auto r = rasterflow(args);
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    auto engine = runEngine(std::string(RF_SOURCE_DIR) + "/" + kDefault, probes, tmp_ / "engine");

    std::map<std::string, std::string> spaces{{"mesh.mesh", "object"},
                                              {"lighting.mesh", "world"},
                                              {"view.mesh", "camera"},
                                              {"projection.mesh", "clip"},
                                              {"viewport.mesh", "screen"}};
    for (auto& [probe, space] : spaces) {
        SCOPED_TRACE(probe);
        auto mesh = std::dynamic_pointer_cast<const rf::Mesh>(engine.values.at(probe));
        ASSERT_TRUE(mesh);
        expectMeshFile(tmp_ / "cli" / "probes" / (probe + ".vtp"), *mesh, space);
    }
    // The .txt description and the PNGs stay.
    EXPECT_TRUE(fs::is_regular_file(tmp_ / "cli/probes/viewport.mesh.txt"));
    EXPECT_TRUE(fs::is_regular_file(tmp_ / "cli/probes/visibility.framebuffer.depth.png"));
}

TEST_F(VtkFilesTest, ProbedFramebufferDepthEqualsTheFramebuffers) {
    auto r = rasterflow({"run", kDefault, "-q", "-o", (tmp_ / "cli").string(), "--probe",
                         "visibility.framebuffer"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    auto engine = runEngine(std::string(RF_SOURCE_DIR) + "/" + kDefault, {"visibility.framebuffer"},
                            tmp_ / "engine");
    auto fb = std::dynamic_pointer_cast<const rf::Framebuffer>(
        engine.values.at("visibility.framebuffer"));
    ASSERT_TRUE(fb);
    auto image = readImage(tmp_ / "cli/probes/visibility.framebuffer.vti");
    int dims[3];
    image->GetDimensions(dims);
    ASSERT_EQ(dims[0], fb->width);
    ASSERT_EQ(dims[1], fb->height);
    auto* depth = image->GetPointData()->GetArray("depth");
    auto* prim = image->GetPointData()->GetArray("primitive_id");
    auto* color = image->GetPointData()->GetArray("color");
    ASSERT_TRUE(depth && prim && color);
    size_t drawn = 0;
    for (int y = 0; y < fb->height; ++y)
        for (int x = 0; x < fb->width; ++x) {
            // Framebuffer row y is VTK row height − 1 − y (VTK's j grows upwards).
            vtkIdType j = vtkIdType(fb->height - 1 - y) * fb->width + x;
            size_t i = fb->index(x, y);
            ASSERT_EQ(depth->GetTuple1(j), fb->depth[i]) << x << "," << y;
            ASSERT_EQ(int32_t(prim->GetTuple1(j)), fb->primId[i]) << x << "," << y;
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(float(color->GetComponent(j, c)), fb->color[i][c]) << x << "," << y;
            drawn += fb->primId[i] >= 0;
        }
    EXPECT_GT(drawn, size_t(10000)); // the torus covers part of the picture
}

TEST_F(VtkFilesTest, ClipSpaceFilesCarryOutcodesAndLinesCarryTheirLabels) {
    rf::Mesh mesh;
    mesh.space = rf::Space::Clip;
    // Inside; right of x = w; in front of the near face z = −w; above y = w and behind far.
    mesh.positions = {{0, 0, 0, 1}, {2, 0, 0, 1}, {0, 0, -3, 1}, {0, 5, 4, 2}};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    mesh.faceIds = {7, 9};
    auto file = rf::vtk::writeVtkValue(mesh, "test.mesh", tmp_ / "clip");
    ASSERT_TRUE(file);
    auto poly = readPoly(*file);
    auto* outcode = poly->GetPointData()->GetArray("outcode");
    auto* inside = poly->GetPointData()->GetArray("inside");
    ASSERT_TRUE(outcode && inside);
    EXPECT_EQ(outcode->GetTuple1(0), 0);
    EXPECT_EQ(outcode->GetTuple1(1), double(rf::kOut3Right));
    EXPECT_EQ(outcode->GetTuple1(2), double(rf::kOut3Near));
    EXPECT_EQ(outcode->GetTuple1(3), double(rf::kOut3Top | rf::kOut3Far));
    EXPECT_EQ(inside->GetTuple1(0), 1);
    EXPECT_EQ(inside->GetTuple1(1), 0);
    EXPECT_EQ(poly->GetCellData()->GetArray("face_id")->GetTuple1(1), 9);
    EXPECT_EQ(rf::vtk::fieldString(poly, "rf_name"), "test.mesh");

    rf::Lines lines;
    lines.space = rf::Space::Screen;
    lines.points = {{0, 0, 0, 1}, {10, 5, 0, 1}, {3, 3, 0, 1}, {4, 8, 0, 1}};
    lines.colors = {{1, 0, 0}, {0, 1, 0}};
    lines.ids = {0, 1};
    lines.labels = {"A", "B"};
    auto linesFile = rf::vtk::writeVtkValue(lines, "lines", tmp_ / "lines");
    ASSERT_TRUE(linesFile);
    auto lp = readPoly(*linesFile);
    EXPECT_EQ(lp->GetNumberOfLines(), 2);
    auto* labels = vtkStringArray::SafeDownCast(lp->GetCellData()->GetAbstractArray("label"));
    ASSERT_TRUE(labels);
    EXPECT_EQ(labels->GetValue(1), "B");
    expectVectors(lp->GetCellData()->GetArray("color"), lines.colors, "color");
}

TEST_F(VtkFilesTest, CameraFileIsItsFrustumAndItsMatricesMapTheCornersToTheNdcCube) {
    auto engine =
        runEngine(std::string(RF_SOURCE_DIR) + "/" + kDefault, {"camera.camera"}, tmp_ / "engine");
    auto camera = std::dynamic_pointer_cast<const rf::Camera>(engine.values.at("camera.camera"));
    ASSERT_TRUE(camera);
    auto file = rf::vtk::writeVtkValue(*camera, "camera.camera", tmp_ / "camera");
    ASSERT_TRUE(file);
    auto poly = readPoly(*file);
    EXPECT_EQ(rf::vtk::fieldString(poly, "rf_kind"), "camera");
    ASSERT_EQ(poly->GetNumberOfPoints(), 9); // 8 corners and the eye
    auto info = rf::vtk::cameraInfoOf(poly);
    ASSERT_TRUE(info);
    const rf::Vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int i = 0; i < 8; ++i) {
        double p[3];
        poly->GetPoint(i, p);
        rf::Vec4 clip =
            info->clipFromCamera * info->cameraFromWorld * rf::Vec4(p[0], p[1], p[2], 1);
        rf::Vec3 ndc = rf::Vec3(clip) / clip.w;
        EXPECT_NEAR(ndc.x, corners[i % 4].x, 1e-9) << "corner " << i;
        EXPECT_NEAR(ndc.y, corners[i % 4].y, 1e-9) << "corner " << i;
        EXPECT_NEAR(ndc.z, i < 4 ? -1.0 : 1.0, 1e-9) << "corner " << i;
    }
    double eye[3];
    poly->GetPoint(8, eye);
    EXPECT_EQ(eye[0], camera->eye.x);
    EXPECT_EQ(eye[1], camera->eye.y);
    EXPECT_EQ(eye[2], camera->eye.z);
}

TEST_F(VtkFilesTest, SinkVtkWritesGeometryWithItsCameraBuffersAndRunPvd) {
    auto r = rasterflow({"run", "tests/vtk/graphs/sink_vtk.json", "-q", "-o", tmp_.string()});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    auto poly = readPoly(tmp_ / "vtk/camera_space.vtp");
    EXPECT_EQ(rf::vtk::fieldString(poly, "rf_space"), "camera");
    EXPECT_EQ(poly->GetNumberOfPolys(), 12); // a cube
    EXPECT_TRUE(rf::vtk::cameraInfoOf(poly)) << "geometry carries the camera that sees it";
    EXPECT_TRUE(fs::is_regular_file(tmp_ / "vtk/camera_space.camera.vtp"));
    auto image = readImage(tmp_ / "buffers.vti");
    int dims[3];
    image->GetDimensions(dims);
    EXPECT_EQ(dims[0], 96);
    EXPECT_EQ(dims[1], 64);
    std::string pvd = readText(tmp_ / "run.pvd");
    EXPECT_TRUE(contains(pvd, "type=\"Collection\"")) << pvd;
    for (auto f : {"file=\"buffers.vti\"", "file=\"vtk/camera_space.vtp\"",
                   "file=\"vtk/camera_space.camera.vtp\""})
        EXPECT_TRUE(contains(pvd, f)) << f << " in\n" << pvd;
}

TEST_F(VtkCliTest, RunPvdGroupsTheProbesOfARun) {
    auto r = rasterflow({"run", kDefault, "-q", "-o", tmp_.string(), "--probe", "view.mesh",
                         "--probe", "visibility.framebuffer", "--probe", "camera.camera"});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    std::string pvd = readText(tmp_ / "run.pvd");
    for (auto f :
         {"probes/view.mesh.vtp", "probes/visibility.framebuffer.vti", "probes/camera.camera.vtp"})
        EXPECT_TRUE(contains(pvd, f)) << f << " in\n" << pvd;
}

TEST_F(VtkCliTest, ProbesNeverChangeTheImage) {
    auto plain = rasterflow({"run", kDefault, "-q", "-o", (tmp_ / "plain").string()});
    ASSERT_EQ(plain.exitCode, 0) << describe(plain);
    std::vector<std::string> args{"run", kDefault, "-q", "-o", (tmp_ / "probed").string()};
    for (auto p : {"mesh.mesh", "model.mesh", "normals.mesh", "lighting.mesh", "view.mesh",
                   "projection.mesh", "viewport.mesh", "visibility.framebuffer", "camera.camera",
                   "lights.lights"})
        args.insert(args.end(), {"--probe", p});
    auto probed = rasterflow(args);
    ASSERT_EQ(probed.exitCode, 0) << describe(probed);
    EXPECT_EQ(readText(tmp_ / "plain/image.png"), readText(tmp_ / "probed/image.png"));
}

TEST_F(VtkCliTest, ProbeOfAMissingNodeOrPortIsExit2BeforeAnythingRuns) {
    for (auto probe : {"nosuchnode.mesh", "viewport.nosuchport"}) {
        SCOPED_TRACE(probe);
        auto out = tmp_ / "never";
        auto r = rasterflow({"run", kDefault, "-o", out.string(), "--probe", probe});
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        std::string name = std::string(probe).substr(0, std::string(probe).find('.'));
        EXPECT_TRUE(contains(r.err, name)) << describe(r);
        EXPECT_TRUE(contains(r.err, "error")) << describe(r);
        EXPECT_FALSE(fs::exists(out)) << "nothing may run or be written";
        auto inspect = rasterflow(
            {"inspect", kDefault, "--probe", probe, "--screenshot", (tmp_ / "never.png").string()});
        EXPECT_EQ(inspect.exitCode, 2) << describe(inspect);
        EXPECT_FALSE(fs::exists(tmp_ / "never.png"));
    }
}

TEST_F(VtkCliTest, ViewWithoutADisplaySaysHowToRunItHeadless) {
    std::string saved = std::getenv("DISPLAY") ? std::getenv("DISPLAY") : "";
    ::unsetenv("DISPLAY");
    auto probe = rasterflow({"run", kDefault, "-q", "-o", tmp_.string(), "--probe", "view.mesh"});
    auto view = rasterflow({"view", (tmp_ / "probes/view.mesh.vtp").string()});
    auto inspect = rasterflow({"inspect", kDefault});
    if (!saved.empty())
        ::setenv("DISPLAY", saved.c_str(), 1);
    ASSERT_EQ(probe.exitCode, 0) << describe(probe);
    EXPECT_EQ(view.exitCode, 2) << describe(view);
    EXPECT_TRUE(contains(view.err, "xvfb-run -a rasterflow view ")) << describe(view);
    EXPECT_TRUE(contains(view.err, "--screenshot")) << describe(view);
    EXPECT_EQ(inspect.exitCode, 2) << describe(inspect);
    EXPECT_TRUE(contains(inspect.err, "xvfb-run -a rasterflow inspect graphs/default.json"))
        << describe(inspect);
}

TEST_F(VtkCliTest, ViewOfAMissingOrUnknownFileIsExit2WithAMessage) {
    auto missing = rasterflow({"view", (tmp_ / "nothing.vtp").string()});
    EXPECT_EQ(missing.exitCode, 2) << describe(missing);
    EXPECT_TRUE(contains(missing.err, "nothing.vtp: no such file")) << describe(missing);
    std::ofstream(tmp_ / "notes.txt") << "hello\n";
    auto unknown = rasterflow({"view", (tmp_ / "notes.txt").string()});
    EXPECT_EQ(unknown.exitCode, 2) << describe(unknown);
    EXPECT_TRUE(contains(unknown.err, "unknown file type")) << describe(unknown);
    std::ofstream(tmp_ / "broken.vtp") << "not xml\n";
    auto broken = rasterflow({"view", (tmp_ / "broken.vtp").string()});
    EXPECT_EQ(broken.exitCode, 2) << describe(broken);
    EXPECT_TRUE(contains(broken.err, "broken.vtp")) << describe(broken);
    auto size = rasterflow({"view", (tmp_ / "notes.txt").string(), "--size", "big"});
    EXPECT_EQ(size.exitCode, 2) << describe(size);
}

} // namespace
