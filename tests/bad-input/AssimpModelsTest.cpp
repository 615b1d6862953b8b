// The OBJ/OFF/PLY/STL models of Debian's assimp-testmodels package: the regular ones and
// models/invalid/. Each either renders (exit 0, an image) or is refused (exit 2, a message
// naming the file, no output); none crashes or hangs. The invalid ones must be refused.
#include "tests/bad-input/BadInput.h"
#include "tests/Requires.h"

#include "core/io/Png.h"

#include <cctype>
#include <set>

namespace rf::test {
namespace {

const fs::path kModels = "/usr/share/assimp/models";

bool readable(const fs::path& file) {
    std::string ext = file.extension().string();
    for (auto& c : ext)
        c = char(std::tolower((unsigned char)c));
    return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

std::vector<fs::path> models(const std::vector<std::string>& folders) {
    std::vector<fs::path> files;
    for (const auto& folder : folders) {
        if (!fs::is_directory(kModels / folder))
            continue;
        for (const auto& e : fs::directory_iterator(kModels / folder))
            if (e.is_regular_file() && readable(e.path()))
                files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

class BadInputAssimpModels : public BadInputTest {
protected:
    void SetUp() override {
        BadInputTest::SetUp();
        RF_REQUIRE(fs::is_directory(kModels), kModels << " is missing: install assimp-testmodels");
    }

    /// Runs the model through the pipeline; true when it rendered.
    bool renderOrRefuse(const fs::path& model) {
        fs::remove_all(tmp("out"));
        const std::string graph =
            writeGraph("g.json", meshPipeline({{"shape", "file"}, {"path", model.string()}}));
        auto r = cli({"run", graph, "-o", tmp("out"), "--quiet"});
        EXPECT_FALSE(r.timedOut) << describe(r);
        EXPECT_EQ(r.signal, 0) << describe(r);
        EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 2) << describe(r);
        if (r.exitCode == 0) {
            EXPECT_TRUE(fs::exists(tmp("out/image.png"))) << describe(r);
            return true;
        }
        EXPECT_TRUE(contains(r.err, model.string() + ":")) << describe(r);
        EXPECT_FALSE(fs::exists(tmp("out"))) << describe(r);
        return false;
    }
};

TEST_F(BadInputAssimpModels, RegularModelsRenderOrAreRefusedWithTheirName) {
    auto files = models({"OBJ", "OFF", "PLY", "STL"});
    ASSERT_GE(files.size(), 20u);
    std::set<std::string> rendered, refused;
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        (renderOrRefuse(file) ? rendered : refused).insert(file.filename().string());
    }
    // The plain, valid models of each format must render.
    for (const char* name : {"box.obj", "Cube.off", "cube.ply", "cube_binary.ply", "triangle.stl",
                             "Spider_binary.stl", "Spider_ascii.stl"})
        EXPECT_TRUE(rendered.count(name)) << name << " did not render";
    std::string list;
    for (const auto& n : refused)
        list += " " + n;
    RecordProperty("refused", list);
}

// graphs/model.json frames any surface with one command: centred and fitted by
// transform.model, seen whole by the fit camera. Every model that renders is drawn inside the
// frame (its border rows and columns are background) and not lost in it (at least 1 % of the
// pixels); the rest are refused with their name (point clouds, lines, broken files).
TEST_F(BadInputAssimpModels, SurfacesRenderFramedByTheModelGraphWithOneCommand) {
    auto files = models({"OBJ", "OFF", "PLY", "STL"});
    std::set<std::string> rendered;
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        fs::remove_all(tmp("out"));
        auto r = cli({"run", "graphs/model.json", "--set", "mesh.path=" + file.string(), "-o",
                      tmp("out"), "--quiet"});
        ASSERT_TRUE(r.exitCode == 0 || r.exitCode == 2) << describe(r);
        if (r.exitCode == 2) {
            EXPECT_TRUE(contains(r.err, file.string())) << describe(r);
            continue;
        }
        rendered.insert(file.filename().string());
        const Image image = readPng(tmp("out/image.png"));
        const uint8_t* bg = image.rgba.data();
        auto isBackground = [&](int x, int y) {
            const uint8_t* p = &image.rgba[4 * (size_t(y) * size_t(image.width) + size_t(x))];
            return p[0] == bg[0] && p[1] == bg[1] && p[2] == bg[2];
        };
        size_t drawn = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const bool border =
                    x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1;
                if (border) {
                    ASSERT_TRUE(isBackground(x, y)) << "drawn at the border: " << x << "," << y;
                }
                drawn += !isBackground(x, y);
            }
        EXPECT_GT(drawn, size_t(image.width) * size_t(image.height) / 100);
    }
    for (const char* name :
         {"box.obj", "spider.obj", "WusonOBJ.obj", "Cube.off", "Wuson.off", "cube.ply", "Wuson.ply",
          "Spider_binary.stl", "Wuson.stl", "sphereWithHole.stl"})
        EXPECT_TRUE(rendered.count(name)) << name << " did not render";
}

TEST_F(BadInputAssimpModels, InvalidModelsAreRefused) {
    auto files = models({"invalid"});
    ASSERT_GE(files.size(), 5u);
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        EXPECT_FALSE(renderOrRefuse(file)) << file << " is invalid but rendered";
    }
}

} // namespace
} // namespace rf::test
