// Numerical hard cases, each checked against the picture it must give, not only for not
// crashing. The graphs are in tests/hard/graphs; the tests vary them with --set and run the
// rasterflow CLI.
//
// - Vertices behind the eye, on the near plane, and at w within 1e-7 of 0, through
//   clip.homogeneous: the covered pixels are those whose centres fall inside the triangle
//   pre-clipped against near and far in double precision (pixels within 0.01 px of an edge
//   are not judged).
// - A scene 1e6 from the origin with the camera following: with float64 the image equals the
//   one at the origin; float32 is reported (it does not hold).
// - Coordinates of 1e30 (the scene scaled by 1e30): float64 gives the unscaled image;
//   float32 must either give it too or refuse with a message — never a wrong picture.
// - A point light exactly on the lit surface, zero-length normals, shininess 0 and 1e6,
//   lights whose sum exceeds 1 (clamped, marked by mark_overflow): exact colours.
#include "tests/cli/RunProcess.h"
#include "tests/TempDirTest.h"

#include "core/geometry/Procedural.h"
#include "core/io/Png.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rf::test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

const std::array<int, 3> kBlack{0, 0, 0};

const std::string kGraphs = std::string(RF_SOURCE_DIR) + "/tests/hard/graphs/";

class HardCase : public rf::test::TempDirTest {
protected:
    /// Runs GRAPH with `sets` (each "NODE.PARAM=JSON") into a fresh folder.
    ProcessResult run(const std::string& graph, const std::vector<std::string>& sets,
                      const std::string& outName) {
        std::vector<std::string> args{"run", kGraphs + graph, "-o", tmp(outName), "--quiet"};
        for (const auto& s : sets) {
            args.push_back("--set");
            args.push_back(s);
        }
        return runProcess(rasterflowExe(), args, RF_SOURCE_DIR, 120);
    }
    /// Runs and reads FILE (image.png by default) of the output; fails the test on exit ≠ 0.
    Image render(const std::string& graph, const std::vector<std::string>& sets,
                 const std::string& file = "image.png") {
        const std::string out = "out" + std::to_string(runs_++);
        auto r = run(graph, sets, out);
        EXPECT_EQ(r.exitCode, 0) << describe(r);
        if (r.exitCode != 0)
            return {};
        return readPng(fs::path(tmp(out)) / file);
    }

    int runs_ = 0;
};

/// The primitive-id plane of a sink.image FILE.raw (header line, depth f64, id i32).
std::vector<int32_t> primIdsOf(const std::string& rawFile) {
    std::ifstream in(rawFile, std::ios::binary);
    std::string magic;
    int width = 0, height = 0;
    in >> magic >> width >> height;
    in.ignore(1 << 20, '\n');
    EXPECT_EQ(magic, "RFBUF1") << rawFile;
    const size_t n = size_t(std::max(0, width)) * size_t(std::max(0, height));
    in.seekg(std::streamoff(n * sizeof(double)), std::ios::cur);
    std::vector<int32_t> ids(n);
    in.read(reinterpret_cast<char*>(ids.data()), std::streamsize(n * sizeof(int32_t)));
    EXPECT_TRUE(in.good()) << rawFile;
    return ids;
}

std::array<int, 3> rgbAt(const Image& image, int x, int y) {
    const size_t i = 4 * (size_t(y) * size_t(image.width) + size_t(x));
    return {image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]};
}

/// Number of pixels whose RGB differs from the top-left pixel's (the background there).
size_t pixelsUnlikeTheCorner(const Image& image) {
    size_t n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            n += rgbAt(image, x, y) != rgbAt(image, 0, 0);
    return n;
}

/// Number of pixels whose RGB differs.
size_t differingPixels(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height)
        return size_t(-1);
    size_t n = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            n += rgbAt(a, x, y) != rgbAt(b, x, y);
    return n;
}

std::string num(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return buffer;
}

std::string setVec3(const std::string& what, double x, double y, double z) {
    char buffer[200];
    std::snprintf(buffer, sizeof buffer, "%s=[%.17g, %.17g, %.17g]", what.c_str(), x, y, z);
    return buffer;
}

// ---- clipping: behind the eye, on the near plane, w ≈ 0 -----------------------------------

struct P3 {
    double x, y, z;
};

/// Sutherland–Hodgman of a convex polygon against the half-space s·z ≤ s·c (camera space).
std::vector<P3> clipZ(const std::vector<P3>& poly, double c, double s) {
    std::vector<P3> out;
    for (size_t i = 0; i < poly.size(); ++i) {
        const P3& a = poly[i];
        const P3& b = poly[(i + 1) % poly.size()];
        const double da = s * (a.z - c), db = s * (b.z - c); // ≤ 0 inside
        if (da <= 0)
            out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
            const double t = da / (da - db);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), c});
        }
    }
    return out;
}

/// Expected coverage of the near_plane.json camera (eye at the origin looking down −z,
/// fovy 90, 200×200): 1 covered, 0 not, −1 too close to an edge to judge.
std::vector<int> expectedCoverage(const std::vector<P3>& triangle, double near, double far) {
    auto poly = clipZ(clipZ(triangle, -near, 1), -far, -1); // z ≤ −near and z ≥ −far
    std::vector<int> coverage(200 * 200, 0);
    if (poly.size() < 3)
        return coverage;
    std::vector<std::array<double, 2>> screen;
    for (const auto& p : poly) // x_ndc = x/−z, y_ndc = y/−z; screen y grows downwards
        screen.push_back({(p.x / -p.z + 1) * 100, 200 - (p.y / -p.z + 1) * 100});
    double area = 0;
    for (size_t i = 0; i < screen.size(); ++i) {
        const auto& a = screen[i];
        const auto& b = screen[(i + 1) % screen.size()];
        area += a[0] * b[1] - a[1] * b[0];
    }
    const double orientation = area > 0 ? 1 : -1;
    for (int j = 0; j < 200; ++j)
        for (int i = 0; i < 200; ++i) {
            const double px = i + 0.5, py = j + 0.5;
            double minDistance = 1e300;
            for (size_t k = 0; k < screen.size(); ++k) {
                const auto& a = screen[k];
                const auto& b = screen[(k + 1) % screen.size()];
                const double ex = b[0] - a[0], ey = b[1] - a[1];
                const double len = std::hypot(ex, ey);
                if (len == 0)
                    continue;
                const double d = orientation * (ex * (py - a[1]) - ey * (px - a[0])) / len;
                minDistance = std::min(minDistance, d);
            }
            coverage[size_t(j * 200 + i)] = minDistance > 0.01 ? 1 : minDistance < -0.01 ? 0 : -1;
        }
    return coverage;
}

std::string objOf(const std::vector<P3>& t) {
    char buffer[400];
    std::snprintf(buffer, sizeof buffer,
                  "v %.17g %.17g %.17g\nv %.17g %.17g %.17g\nv %.17g %.17g %.17g\nf 1 2 3\n",
                  t[0].x, t[0].y, t[0].z, t[1].x, t[1].y, t[1].z, t[2].x, t[2].y, t[2].z);
    return buffer;
}

struct ClipCase {
    const char* name;
    std::vector<P3> triangle;
    double near, far;
    size_t minCovered; ///< guards against an expectation that covers nothing
};

void checkCoverage(HardCase& test, const Image& image, const ClipCase& c) {
    auto expected = expectedCoverage(c.triangle, c.near, c.far);
    size_t wrong = 0, covered = 0, judged = 0;
    std::string firstWrong;
    for (int j = 0; j < 200; ++j)
        for (int i = 0; i < 200; ++i) {
            const int e = expected[size_t(j * 200 + i)];
            if (e < 0)
                continue;
            ++judged;
            const bool drawn = rgbAt(image, i, j) != kBlack;
            covered += e;
            if (drawn != bool(e)) {
                if (!wrong)
                    firstWrong = "(" + std::to_string(i) + ", " + std::to_string(j) + ") " +
                                 (e ? "should be covered" : "should be background");
                ++wrong;
            }
        }
    (void)test;
    EXPECT_GE(covered, c.minCovered) << c.name;
    EXPECT_GT(judged, 39000u) << c.name;
    EXPECT_EQ(wrong, 0u) << c.name << ": first " << firstWrong;
}

TEST_F(HardCase, VerticesBehindTheEyeOnTheNearPlaneAndAtWNearZeroClipExactly) {
    const std::vector<ClipCase> cases{
        // The floor y = −1 with corners 1000 behind the eye: rows 101..199 (far = 100 reached
        // at y_ndc = −0.01), cut by the near plane at y_ndc = −1/near.
        {"floor behind the eye, near 1",
         {{-1e4, -1, 1e3}, {1e4, -1, 1e3}, {0, -1, -1e4}},
         1,
         100,
         99 * 200},
        {"floor behind the eye, near 2",
         {{-1e4, -1, 1e3}, {1e4, -1, 1e3}, {0, -1, -1e4}},
         2,
         100,
         49 * 200},
        {"floor behind the eye, far 20",
         {{-1e4, -1, 1e3}, {1e4, -1, 1e3}, {0, -1, -1e4}},
         1,
         20,
         90 * 200},
        // One vertex exactly on the near plane (w = near).
        {"vertex on the near plane", {{0, 0.9, -1}, {-3, -2, -6}, {3, -2, -6}}, 1, 100, 5000},
        {"edge on the near plane", {{-0.5, 0.5, -1}, {0.5, 0.5, -1}, {0, -3, -6}}, 1, 100, 5000},
        // One vertex at w = 1e-8, 1e-7 − 1e-12, exactly 0 (at the eye) and −1e-8 (just behind).
        {"w = 1e-8", {{0.3, 0.2, -1e-8}, {-3, -2, -6}, {3, -2, -6}}, 1, 100, 1500},
        {"w = 1e-7", {{0.3, 0.2, -(1e-7 - 1e-12)}, {-3, -2, -6}, {3, -2, -6}}, 1, 100, 1500},
        {"w = 0", {{0.3, 0.2, 0}, {-3, -2, -6}, {3, -2, -6}}, 1, 100, 1500},
        {"w = -1e-8", {{0.3, 0.2, 1e-8}, {-3, -2, -6}, {3, -2, -6}}, 1, 100, 1500},
        // A vertex at the eye itself: the triangle's plane contains the eye, it is seen
        // edge-on and covers nothing.
        {"vertex at the eye", {{0, 0, 0}, {-3, -2, -6}, {3, -2, -6}}, 1, 100, 0},
        // Two vertices at w ≈ 0 on either side of the eye, one in view.
        {"two vertices at w = ±1e-8",
         {{-1e-8, 0.5, 1e-8}, {1e-8, -0.5, -1e-8}, {0, 0, -4}},
         1,
         100,
         0},
        // Entirely behind the eye: nothing drawn.
        {"behind the eye", {{-1, -1, 2}, {1, -1, 2}, {0, 1, 2}}, 1, 100, 0},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string mesh = writeFile("t.obj", objOf(c.triangle));
        for (const char* precision : {"float32", "float64"}) {
            SCOPED_TRACE(precision);
            std::vector<std::string> sets{"mesh.path=\"" + mesh + "\"",
                                          "camera.near=" + num(c.near), "camera.far=" + num(c.far)};
            if (std::string(precision) == "float64")
                for (const char* node : {"model", "view", "projection", "clip", "viewport"})
                    sets.push_back(std::string(node) + ".precision=float64");
            Image image = render("near_plane.json", sets);
            if (image.width != 200)
                continue;
            checkCoverage(*this, image, c);
        }
    }
}

TEST_F(HardCase, TheCommittedFloorGraphShowsTheFloorUpToTheFarPlane) {
    Image image = render("near_plane.json", {});
    ASSERT_EQ(image.width, 200);
    for (int j = 0; j < 200; ++j) // rows 0..100 see the sky (the floor is beyond far = 100)
        EXPECT_EQ(rgbAt(image, 100, j) != kBlack, j >= 101) << "row " << j;
}

TEST_F(HardCase, WithoutAClipperVerticesBehindTheEyeAreRefused) {
    // projection → viewport directly: the divide by w ≤ 0 would fold the floor over the sky.
    json graph = json::parse(readText(kGraphs + "near_plane.json"));
    graph["nodes"].erase("clip");
    auto& links = graph["links"];
    for (auto it = links.begin(); it != links.end();)
        it = (*it)[1] == "clip.mesh" || (*it)[0] == "clip.mesh" ? links.erase(it) : it + 1;
    links.push_back(json::array({"projection.mesh", "viewport.mesh"}));
    const std::string file = tmp("noclip.json");
    std::ofstream(file) << graph.dump(1);
    std::ofstream(tmp("floor_behind_eye.obj")) << readText(kGraphs + "floor_behind_eye.obj");
    auto r = runProcess(rasterflowExe(), {"run", file, "-o", tmp("out"), "--quiet"}, RF_SOURCE_DIR);
    if (r.exitCode == 0) {
        // Then it must have drawn the right picture anyway.
        Image image = readPng(tmp("out/image.png"));
        for (int j = 0; j < 200; ++j)
            EXPECT_EQ(rgbAt(image, 100, j) != kBlack, j >= 101) << j;
    } else {
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        EXPECT_TRUE(r.err.find("viewport") != std::string::npos) << describe(r);
        EXPECT_FALSE(fs::exists(tmp("out")));
    }
}

// ---- far from the origin -----------------------------------------------------------------

/// --set list moving lit_scene.json by `t` and scaling it by `s`, with `precision` on every
/// geometry stage.
std::vector<std::string> movedScene(double t, double s, const std::string& precision) {
    std::vector<std::string> sets{setVec3("model.translate", t, t, t),
                                  setVec3("model.scale", s, s, s),
                                  setVec3("camera.eye", t, t + 0.4 * s, t + 4.2 * s),
                                  setVec3("camera.target", t, t, t),
                                  "camera.near=" + num(0.5 * s),
                                  "camera.far=" + num(20 * s)};
    char lights[600];
    std::snprintf(lights, sizeof lights,
                  "lights.lights=[{\"type\": \"point\", \"position\": [%.17g, %.17g, %.17g], "
                  "\"intensity\": [1, 0.8, 0.6]}, {\"type\": \"point\", \"position\": [%.17g, "
                  "%.17g, %.17g], \"intensity\": [0.3, 0.5, 1]}]",
                  t - 4 * s, t + 4 * s, t + 5 * s, t + 5 * s, t - 1 * s, t + 4 * s);
    sets.push_back(lights);
    for (const char* node : {"model", "lighting", "view", "projection", "clip", "viewport"})
        sets.push_back(std::string(node) + ".precision=" + precision);
    return sets;
}

TEST_F(HardCase, SceneOneMillionFromTheOriginMatchesTheOriginInFloat64) {
    Image origin = render("lit_scene.json", movedScene(0, 1, "float64"));
    Image far = render("lit_scene.json", movedScene(1e6, 1, "float64"));
    ASSERT_EQ(origin.width, 160);
    EXPECT_GT(pixelsUnlikeTheCorner(origin), 3000u);
    // float64 keeps 1e6 · 2^-52 ≈ 2e-10 units: the same picture, pixel for pixel.
    EXPECT_EQ(differingPixels(origin, far), 0u);
}

// The same through mesh files: a torus written with %.17g at the origin and placed 1e6 away by
// transform.model, against the torus written 1e6 away in the file itself. The reader keeps
// every coordinate as the double its text names (a float32 reader kept 1/16 of a unit there),
// so the world positions are the same doubles and the pictures the same, pixel for pixel; the
// primitive-id planes too (the same triangle seen at every pixel, not only the same colour).
TEST_F(HardCase, MeshFileOneMillionFromTheOriginMatchesTheOneMovedThere) {
    const double t = 1e6;
    const Mesh torus = makeTorus(1.0, 0.4, 48, 24);
    // Tilted by 62° about x in the file (the model transform only translates: a rotation
    // would turn the far file's points about the origin).
    const double c = std::cos(62.0 * std::acos(-1.0) / 180.0),
                 sn = std::sin(62.0 * std::acos(-1.0) / 180.0);
    const auto write = [&](const std::string& name, double offset) {
        std::ofstream out(tmp(name));
        char line[160];
        for (const Vec4& p : torus.positions) {
            const double y = c * p.y - sn * p.z, z = sn * p.y + c * p.z;
            std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x + offset, y + offset,
                          z + offset);
            out << line;
        }
        for (size_t f = 0; f < torus.triangleCount(); ++f)
            out << "f " << torus.indices[3 * f] + 1 << " " << torus.indices[3 * f + 1] + 1 << " "
                << torus.indices[3 * f + 2] + 1 << "\n";
        EXPECT_TRUE(out.good());
    };
    write("torus_origin.obj", 0.0);
    write("torus_far.obj", t);
    std::vector<std::string> moved = movedScene(t, 1, "float64");
    moved.push_back("mesh.shape=file");
    moved.push_back(setVec3("model.rotate_deg", 0, 0, 0));
    std::vector<std::string> inFile = moved;
    moved.push_back("mesh.path=" + tmp("torus_origin.obj"));
    inFile.push_back("mesh.path=" + tmp("torus_far.obj"));
    inFile[0] = setVec3("model.translate", 0, 0, 0); // movedScene's first: the translation
    moved.push_back("image.raw=true");
    inFile.push_back("image.raw=true");
    const int first = runs_;
    const Image a = render("lit_scene.json", moved);
    const Image b = render("lit_scene.json", inFile);
    ASSERT_EQ(a.width, 160);
    EXPECT_GT(pixelsUnlikeTheCorner(a), 3000u);
    EXPECT_EQ(differingPixels(a, b), 0u);
    const std::vector<int32_t> idsA =
        primIdsOf(tmp("out" + std::to_string(first)) + "/image.png.raw");
    const std::vector<int32_t> idsB =
        primIdsOf(tmp("out" + std::to_string(first + 1)) + "/image.png.raw");
    ASSERT_EQ(idsA.size(), size_t(160 * 120));
    size_t covered = 0, differ = 0;
    for (size_t i = 0; i < idsA.size(); ++i) {
        covered += idsA[i] >= 0;
        differ += idsA[i] != idsB[i];
    }
    EXPECT_GT(covered, 3000u);
    EXPECT_EQ(differ, 0u) << "of " << covered << " covered pixels";
}

// The camera's depth_range and infinite_far through the CLI: reversed depth (clip 0 ≤ z ≤ w,
// z-buffer storing z/w, cleared to 0, mirrored compare) and an infinite far plane order the
// torus's surfaces as standard depth does, so the picture is the same pixel for pixel; an
// infinite far plane with an orthographic camera is refused with exit 2, naming the param.
TEST_F(HardCase, ReversedDepthAndInfiniteFarGiveTheSamePicture) {
    const Image standard = render("lit_scene.json", {});
    ASSERT_EQ(standard.width, 160);
    for (const std::vector<std::string>& sets :
         {std::vector<std::string>{"camera.depth_range=reversed"},
          std::vector<std::string>{"camera.infinite_far=true"},
          std::vector<std::string>{"camera.depth_range=reversed", "camera.infinite_far=true"}}) {
        const Image other = render("lit_scene.json", sets);
        EXPECT_EQ(differingPixels(standard, other), 0u) << sets[0] << " " << sets.back();
    }
    // In float64 against float64: the colours interpolated in float64 differ from float32's
    // by a level here and there, so the depth range is compared at the same precision.
    const std::vector<std::string> float64 = {"clip.precision=float64",
                                              "projection.precision=float64"};
    std::vector<std::string> reversed64 = float64;
    reversed64.push_back("camera.depth_range=reversed");
    EXPECT_EQ(differingPixels(render("lit_scene.json", float64),
                              render("lit_scene.json", reversed64)),
              0u)
        << "reversed depth in float64";
    auto r = run("lit_scene.json", {"camera.projection=orthographic", "camera.infinite_far=true"},
                 "ortho");
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("param \"infinite_far\""), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("orthographic"), std::string::npos) << r.err;
}

TEST_F(HardCase, SceneOneMillionFromTheOriginInFloat32StaysNearTheObject) {
    // At 1e6 a float keeps 1/16 of a unit (ulp(1e6) = 2^-4), against a torus tube of radius
    // 0.4: the picture changes. What float32 must still do is bound the change. Each camera
    // coordinate comes from the model translation (one rounding at 1e6) and the view
    // transform R·p + t (three products and three sums at up to √3·1e6, ulp 2^-3): at most
    // about 0.35 unit of error, and a pixel here is 2·4.2·tan(21°)/120 ≈ 0.027 unit, so
    // nothing may move more than 14 pixels. Every pixel farther than that from the object at
    // the origin stays background; only pixels within that margin may differ.
    constexpr int kMargin = 14;
    Image origin = render("lit_scene.json", movedScene(0, 1, "float32"));
    Image far = render("lit_scene.json", movedScene(1e6, 1, "float32"));
    const auto background = rgbAt(origin, 0, 0);
    ASSERT_EQ(rgbAt(far, 0, 0), background);
    size_t covered = 0;
    for (int y = 0; y < origin.height; ++y)
        for (int x = 0; x < origin.width; ++x)
            covered += rgbAt(origin, x, y) != background;
    ASSERT_GT(covered, 3000u);
    auto nearObject = [&](int x, int y) {
        for (int j = std::max(0, y - kMargin); j <= std::min(origin.height - 1, y + kMargin); ++j)
            for (int i = std::max(0, x - kMargin); i <= std::min(origin.width - 1, x + kMargin);
                 ++i)
                if (rgbAt(origin, i, j) != background)
                    return true;
        return false;
    };
    size_t strays = 0;
    for (int y = 0; y < origin.height; ++y)
        for (int x = 0; x < origin.width; ++x)
            strays += !nearObject(x, y) && rgbAt(far, x, y) != background;
    EXPECT_EQ(strays, 0u);
    const size_t differ = differingPixels(origin, far);
    RecordProperty("float32_pixels_differing_at_1e6", std::to_string(differ));
    std::printf("float32, scene at 1e6: %zu of %d pixels differ from the scene at the origin\n",
                differ, origin.width * origin.height);
}

TEST_F(HardCase, CoordinatesOf1e30AreCorrectInFloat64) {
    Image unit = render("lit_scene.json", movedScene(0, 1, "float64"));
    Image huge = render("lit_scene.json", movedScene(0, 1e30, "float64"));
    ASSERT_EQ(unit.width, 160);
    // Scaling by 1e30 is not exact in binary: allow the pixels whose centre lies within
    // rounding of an edge, and nothing else.
    EXPECT_LE(differingPixels(unit, huge), 10u);
}

TEST_F(HardCase, CoordinatesOf1e30InFloat32AreCorrectOrRefused) {
    Image unit = render("lit_scene.json", movedScene(0, 1, "float64"));
    auto r = run("lit_scene.json", movedScene(0, 1e30, "float32"), "huge32");
    if (r.exitCode == 0) {
        Image huge = readPng(tmp("huge32/image.png"));
        EXPECT_LE(differingPixels(unit, huge), 10u) << "float32 at 1e30 gave a wrong picture";
    } else {
        EXPECT_EQ(r.exitCode, 2) << describe(r);
        EXPECT_TRUE(r.err.find("float32") != std::string::npos) << describe(r);
        EXPECT_FALSE(fs::exists(tmp("huge32")));
    }
}

// ---- lighting: the lit_plane.json square seen head-on ------------------------------------

/// Rounding of a colour channel to 8 bits, as the PNG writer does (within one step).
void expectChannel(int actual, double value, const char* what) {
    EXPECT_NEAR(actual, std::clamp(value, 0.0, 1.0) * 255.0, 0.51) << what;
}

/// Every pixel of the square [16, 48)² has `rgb`, every other pixel is black.
void expectSquare(const Image& image, std::array<double, 3> rgb, const std::string& what) {
    ASSERT_EQ(image.width, 64) << what;
    const auto inside = rgbAt(image, 32, 32);
    for (int k = 0; k < 3; ++k)
        expectChannel(inside[size_t(k)], rgb[size_t(k)], what.c_str());
    size_t wrong = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const bool in = x >= 16 && x < 48 && y >= 16 && y < 48;
            wrong += rgbAt(image, x, y) != (in ? inside : kBlack);
        }
    EXPECT_EQ(wrong, 0u) << what << ": the square is not uniform or not where it belongs";
}

TEST_F(HardCase, HeadOnPlaneHasTheExactPhongColour) {
    // N = L = +z everywhere: I = Ia·ka + Ip·kd·1 + Ip·ks·s. With shininess 0, s = (R·V)^0 = 1
    // at every lit point: I = 0.1 + (0.3, 0.2, 0.1) + 0.4, uniform. With ks = 0 the specular
    // term is gone for any shininess (including 1e6): I = 0.1 + kd, uniform.
    for (const char* shading : {"flat", "gouraud", "phong"})
        for (const char* model : {"phong", "blinn"}) {
            const std::string what = std::string(shading) + " " + model;
            const std::vector<std::string> mode{std::string("lighting.shading=") + shading,
                                                std::string("lighting.model=") + model};
            auto sets = mode;
            sets.push_back("mesh.shininess=0");
            expectSquare(render("lit_plane.json", sets), {0.8, 0.7, 0.6}, "q 0 " + what);
            for (const char* q : {"1", "1e6"}) {
                sets = mode;
                sets.push_back(std::string("mesh.shininess=") + q);
                sets.push_back("mesh.ks=[0, 0, 0]");
                expectSquare(render("lit_plane.json", sets), {0.4, 0.3, 0.2},
                             std::string("ks 0, q ") + q + " " + what);
            }
        }
}

const std::string kPerspective = "camera.projection=\"perspective\"";
const std::string kNoWindow = "camera.window=null";
const std::string kLightAtEye =
    "lights.lights=[{\"type\": \"point\", \"position\": [0, 0, 5], \"intensity\": [1, 1, 1]}]";

TEST_F(HardCase, Shininess1e6LeavesNoHighlightBetweenPixelCentres) {
    // Light at the eye, perspective: R·V = cos 2θ with θ the angle between N and L. The mirror
    // point is the origin, a pixel corner; the nearest pixel centre has θ ≈ 9e-3, where
    // (cos 2θ)^1e6 ≈ e^-160: per-pixel Phong shows no highlight at all, the image equals ks = 0.
    std::vector<std::string> base{kPerspective, kNoWindow, kLightAtEye, "lighting.shading=phong"};
    auto with = [&](std::vector<std::string> extra) {
        extra.insert(extra.begin(), base.begin(), base.end());
        return render("lit_plane.json", extra);
    };
    Image noSpecular = with({"mesh.ks=[0, 0, 0]"});
    Image sharp = with({"mesh.shininess=1e6"});
    EXPECT_EQ(differingPixels(noSpecular, sharp), 0u);
    // q = 0: (R·V)^0 = 1 wherever the light is in front: + ks·Ip = 0.4 everywhere on the square.
    Image flat = with({"mesh.shininess=0"});
    size_t lit = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            auto a = rgbAt(noSpecular, x, y), b = rgbAt(flat, x, y);
            if (a == kBlack) {
                EXPECT_EQ(b, a);
                continue;
            }
            ++lit;
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(b[size_t(k)], std::min(255.0, a[size_t(k)] + 0.4 * 255), 1.01)
                    << x << "," << y;
        }
    EXPECT_GT(lit, 500u);
}

TEST_F(HardCase, PointLightExactlyOnTheSurfaceAddsNothing) {
    // A point light in the plane z = 0 of the square: for every other point L lies in the
    // plane, N·L = 0, so the light adds neither diffuse nor specular; at the light's own
    // point (a grid vertex) L is undefined and adds nothing either. The picture is the
    // ambient-only picture, Ia·ka = 0.1, with no dark or bright spot.
    for (const char* position : {"[0, 0, 0]", "[0.5, -0.5, 0]", "[1, 1, 0]"})
        for (const char* shading : {"flat", "gouraud", "phong"}) {
            std::string light = std::string("lights.lights=[{\"type\": \"point\", \"position\": ") +
                                position + ", \"intensity\": [1, 1, 1]}]";
            expectSquare(
                render("lit_plane.json", {light, std::string("lighting.shading=") + shading}),
                {0.1, 0.1, 0.1}, std::string("light at ") + position + " " + shading);
        }
}

TEST_F(HardCase, ZeroLengthNormalsDoNotChangeThePicture) {
    // The square as two triangles plus two zero-area triangles whose corners are collinear
    // (their face normal (p2 − p1) × (p3 − p1) is the zero vector), one along the bottom edge
    // and one along the diagonal, sharing the square's corners. They cover no pixel centre,
    // and a zero vector added to a corner's normal sum changes nothing: the picture equals
    // the square without them, pixel for pixel, in every shading mode and weighting.
    const std::string square = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 -1 0\nv 0 0 0\n"
                               "f 1 2 3\nf 1 3 4\n";
    const std::string plain = writeFile("square.obj", square);
    const std::string degenerate = writeFile("degenerate.obj", square + "f 1 5 2\nf 1 6 3\n");
    for (const char* weighting : {"plain", "area"})
        for (const char* shading : {"flat", "gouraud", "phong"}) {
            const std::string what = std::string(weighting) + " " + shading;
            std::vector<std::string> sets{
                "mesh.shape=file", std::string("normals.weighting=") + weighting,
                std::string("lighting.shading=") + shading, "normals.orient=false"};
            auto with = [&](const std::string& mesh, std::vector<std::string> extra) {
                extra.insert(extra.end(), sets.begin(), sets.end());
                extra.push_back("mesh.path=\"" + mesh + "\"");
                return render("lit_plane.json", extra);
            };
            Image reference = with(plain, {});
            Image image = with(degenerate, {});
            ASSERT_EQ(image.width, 64) << what;
            EXPECT_EQ(differingPixels(reference, image), 0u) << what;
            // Without specular the colour is exact: Ia·ka + Ip·kd.
            expectSquare(with(degenerate, {"mesh.ks=[0, 0, 0]"}), {0.4, 0.3, 0.2}, what);
        }
}

TEST_F(HardCase, LightsSummingAboveOneAreClampedAndMarked) {
    // Three head-on lights of 0.5: I = 0.1 + 1.5·(kd + ks) with kd + ks = (0.9, 0.3, 0.2)
    // = (1.45, 0.55, 0.4): red overflows, is clamped to 1; mark_overflow paints the square
    // magenta, the overflow plane marks exactly the square.
    const std::string three =
        "lights.lights=[{\"type\": \"directional\", \"direction\": [0, 0, -1], \"intensity\": "
        "[0.5, 0.5, 0.5]},"
        "{\"type\": \"directional\", \"direction\": [0, 0, -1], \"intensity\": [0.5, 0.5, 0.5]},"
        "{\"type\": \"directional\", \"direction\": [0, 0, -1], \"intensity\": [0.5, 0.5, 0.5]}]";
    // Shininess 0: s = 1 at every lit point, so the square is uniform (see above).
    const std::vector<std::string> material{"mesh.kd=[0.5, 0.2, 0.1]", "mesh.ks=[0.4, 0.1, 0.1]",
                                            "mesh.shininess=0", three};
    for (const char* shading : {"flat", "gouraud", "phong"}) {
        auto sets = material;
        sets.push_back(std::string("lighting.shading=") + shading);
        expectSquare(render("lit_plane.json", sets), {1.0, 0.55, 0.4},
                     std::string("clamped ") + shading);
        sets.push_back("lighting.mark_overflow=true");
        expectSquare(render("lit_plane.json", sets), {1.0, 0.0, 1.0},
                     std::string("marked ") + shading);
        Image overflow = render("lit_plane.json", sets, "overflow.png");
        ASSERT_EQ(overflow.width, 64);
        const auto mark = rgbAt(overflow, 32, 32);
        EXPECT_NE(mark, (kBlack)) << shading;
        size_t wrong = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const bool in = x >= 16 && x < 48 && y >= 16 && y < 48;
                wrong += (rgbAt(overflow, x, y) == mark) != in;
            }
        EXPECT_EQ(wrong, 0u) << shading << ": the overflow plane does not mark exactly the square";
    }
    // Below 1 (three lights of 0.2: 0.1 + 0.6·0.9 = 0.64): nothing is marked.
    auto sets = std::vector<std::string>{"mesh.kd=[0.5, 0.2, 0.1]", "mesh.ks=[0.4, 0.1, 0.1]",
                                         "mesh.shininess=0", "lighting.mark_overflow=true"};
    std::string dim = three;
    for (size_t p; (p = dim.find("0.5, 0.5, 0.5")) != std::string::npos;)
        dim.replace(p, 13, "0.2, 0.2, 0.2");
    sets.push_back(dim);
    expectSquare(render("lit_plane.json", sets), {0.64, 0.28, 0.22}, "below one");
}

} // namespace
} // namespace rf::test
