// rasterflow compare end to end: variants, shared stages, error measures checked against
// counts computed here from the raw buffers of separate runs, output files, bad input.
#include "tests/cli/RunProcess.h"

#include "tests/Requires.h"
#include "tests/TempDirTest.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rf::test::describe;
using rf::test::rasterflow;

const std::string kZfight = "tests/cli/graphs/zfight.json"; // two planes 0.02 apart, far away

using CompareTest = rf::test::TempDirTest;

json readJson(const fs::path& file) {
    std::ifstream in(file);
    return json::parse(in);
}

/// The primitive-id plane of a `sink.image` raw file (header line, f64 depth, i32 ids).
std::vector<int32_t> readIds(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string header;
    std::getline(in, header);
    std::istringstream words(header);
    std::string magic;
    int width = 0, height = 0;
    words >> magic >> width >> height;
    EXPECT_EQ(magic, "RFBUF1");
    size_t n = size_t(width) * size_t(height);
    in.seekg(std::streamoff(n * sizeof(double)), std::ios::cur);
    std::vector<int32_t> ids(n);
    in.read(reinterpret_cast<char*>(ids.data()), std::streamsize(n * sizeof(int32_t)));
    EXPECT_TRUE(in.good());
    return ids;
}

TEST_F(CompareTest, IdenticalVariantsReportZeroError) {
    auto r = rasterflow({"compare", kZfight, "--set", "visibility.subpixel_bits=8,8", "--reference",
                         "1", "--repeat", "1", "-o", tmp("same")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json j = readJson(tmp("same") + "/compare.json");
    ASSERT_EQ(j["variants"].size(), 2u);
    json image = j["variants"][1]["sinks"]["image"];
    EXPECT_EQ(image["id_mismatch_pixels"], 0);
    EXPECT_EQ(image["color_max_error"], 0.0);
    EXPECT_EQ(image["depth_max_error"], 0.0);
    EXPECT_EQ(image["coverage_xor"], 0);
    EXPECT_EQ(image["psnr_db"], "inf");
    // The second variant is the first again: every stage but the sink is shared.
    for (auto& [id, node] : j["variants"][1]["nodes"].items())
        EXPECT_EQ(node["shared"].get<bool>(), id != "image") << id;
}

TEST_F(CompareTest, MismatchCountEqualsAnIndependentCount) {
    // The two depth formats rendered by separate runs, ids compared here.
    for (std::string format : {"float32", "unorm16"}) {
        auto r = rasterflow({"run", kZfight, "--set", "visibility.depth_format=" + format, "--set",
                             "image.raw=true", "-o", tmp(format)});
        ASSERT_EQ(r.exitCode, 0) << describe(r);
    }
    auto a = readIds(tmp("float32") + "/image.png.raw");
    auto b = readIds(tmp("unorm16") + "/image.png.raw");
    ASSERT_EQ(a.size(), b.size());
    size_t expected = 0;
    for (size_t i = 0; i < a.size(); ++i)
        expected += a[i] != b[i];
    // The scene is built so that unorm16 loses the front plane in places.
    ASSERT_GT(expected, 0u);

    auto r = rasterflow({"compare", kZfight, "--set", "visibility.depth_format=float32,unorm16",
                         "--reference", "visibility.depth_format=float32", "--repeat", "2", "-o",
                         tmp("cmp")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json j = readJson(tmp("cmp") + "/compare.json");
    ASSERT_EQ(j["variants"].size(), 2u);
    EXPECT_EQ(j["reference"], "visibility.depth_format=float32");
    EXPECT_EQ(j["variants"][1]["sinks"]["image"]["id_mismatch_pixels"], expected);
    EXPECT_DOUBLE_EQ(j["variants"][1]["sinks"]["image"]["id_mismatch_percent"].get<double>(),
                     100.0 * double(expected) / double(a.size()));
    // Stages upstream of the visibility node ran once, in the first variant.
    EXPECT_FALSE(j["variants"][0]["nodes"]["viewport"]["shared"].get<bool>());
    EXPECT_TRUE(j["variants"][1]["nodes"]["viewport"]["shared"].get<bool>());
    EXPECT_FALSE(j["variants"][1]["nodes"]["visibility"]["shared"].get<bool>());
}

TEST_F(CompareTest, WritesTheDocumentedFiles) {
    auto r = rasterflow({"compare", kZfight, "--set", "visibility.depth_format=unorm16,float32",
                         "--repeat", "1", "-o", tmp("files")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    std::ifstream csv(tmp("files") + "/compare.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "variant,label,sink,reference,status,total_ms_median,total_ms_min,"
                      "total_ms_ci_low,total_ms_ci_high,runs,changed_ms_median,changed_ms_ci_low,"
                      "changed_ms_ci_high,shared_ms,vs_reference,id_mismatch_pixels,id_mismatch_percent,color_diff_pixels,color_max_error,"
                      "color_mean_error,psnr_db,depth_diff_pixels,depth_max_error,"
                      "depth_mean_error,coverage_xor,coverage_delta,pareto,error");
    int rows = 0;
    for (std::string line; std::getline(csv, line);)
        ++rows;
    EXPECT_EQ(rows, 3); // the exact reference and two variants, one sink
    json j = readJson(tmp("files") + "/compare.json");
    EXPECT_EQ(j["reference"], "exact reference");
    EXPECT_EQ(j["reference_variant"], 0);
    for (auto& v : j["variants"])
        for (const char* key :
             {"variant", "label", "status", "total_ms_median", "total_ms_min", "sinks", "nodes"})
            EXPECT_TRUE(v.contains(key)) << key;
    // The exact reference is variant 0; the listed variants keep their numbers 1..N.
    EXPECT_EQ(j["variants"][0]["variant"], 0);
    EXPECT_EQ(j["variants"][1]["variant"], 1);
    EXPECT_TRUE(j["variants"][1]["sinks"]["image"].contains("pareto"));
    for (const char* plane : {"color", "depth", "id"})
        EXPECT_TRUE(
            fs::exists(tmp("files") + "/diff/1-visibility.depth_format_unorm16-" + plane + ".png"))
            << plane;
    EXPECT_TRUE(fs::exists(tmp("files") + "/variants/0-exact_reference/image.png"));
    EXPECT_TRUE(fs::exists(tmp("files") + "/variants/2-visibility.depth_format_float32/image.png"));
}

TEST_F(CompareTest, VariantNumbersDoNotShiftWithTheReference) {
    for (std::string reference : {"exact", "2"}) {
        auto r = rasterflow({"compare", kZfight, "--set", "visibility.depth_format=unorm16,float32",
                             "--reference", reference, "--repeat", "1", "-o", tmp(reference)});
        ASSERT_EQ(r.exitCode, 0) << describe(r);
        json j = readJson(tmp(reference) + "/compare.json");
        for (auto& v : j["variants"]) {
            if (v["variant"] == 1) {
                EXPECT_EQ(v["label"], "visibility.depth_format=unorm16");
            }
            if (v["variant"] == 2) {
                EXPECT_EQ(v["label"], "visibility.depth_format=float32");
                EXPECT_EQ(v["reference"].get<bool>(), reference == "2");
            }
        }
        EXPECT_EQ(j["variants"].size(), reference == "exact" ? 3u : 2u);
    }
}

TEST_F(CompareTest, AFailingVariantDoesNotStopTheOthers) {
    // Variant 2 reads a mesh file that is not a mesh: it fails while running, the others run,
    // every file is written, its row says why, and the exit code is that of a bad input.
    const std::string broken = tmp("broken.obj");
    std::ofstream(broken) << "v 0 0 0\nthis is not OBJ\n";
    auto r =
        rasterflow({"compare", "graphs/default.json", "--variant", "mesh.radii=[1,0.3]",
                    "--variant", "mesh.shape=file; mesh.path=\"" + broken + "\"", "--variant",
                    "mesh.radii=[1,0.4]", "--reference", "1", "--repeat", "1", "-o", tmp("out")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("variant 2 \"mesh.shape=file; mesh.path="), std::string::npos) << r.err;
    json j = readJson(tmp("out") + "/compare.json");
    ASSERT_EQ(j["variants"].size(), 3u);
    EXPECT_EQ(j["variants"][0]["status"], "ok");
    EXPECT_EQ(j["variants"][1]["status"], "failed");
    EXPECT_NE(j["variants"][1]["error"].get<std::string>().find("broken.obj"), std::string::npos);
    EXPECT_EQ(j["variants"][2]["status"], "ok");
    EXPECT_TRUE(fs::exists(tmp("out") + "/variants/3-mesh.radii__1_0.4_/image.png"));
    std::ifstream csv(tmp("out") + "/compare.csv");
    std::string header, line;
    std::getline(csv, header);
    std::vector<std::string> rows;
    while (std::getline(csv, line))
        rows.push_back(line);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[1].rfind("2,\"mesh.shape=file; mesh.path=\"\"", 0), 0u) << rows[1];
    EXPECT_NE(rows[1].find(",failed,"), std::string::npos) << rows[1];
}

TEST_F(CompareTest, AFailingReferenceLeavesTheOthersTimedButNotCompared) {
    // The reference (variant 1) reads a mesh file that is not a mesh: the others still run and
    // are timed, their rows say they were not compared, and every CSV row has the header's
    // columns.
    const std::string broken = tmp("broken.obj");
    std::ofstream(broken) << "v 0 0 0\nthis is not OBJ\n";
    auto r =
        rasterflow({"compare", "graphs/default.json", "--variant",
                    "mesh.shape=file; mesh.path=\"" + broken + "\"", "--variant",
                    "mesh.radii=[1,0.4]", "--reference", "1", "--repeat", "1", "-o", tmp("out")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.out.find("not compared: the reference failed"), std::string::npos) << r.out;
    std::ifstream csv(tmp("out") + "/compare.csv");
    std::string line;
    std::vector<std::string> rows;
    while (std::getline(csv, line))
        rows.push_back(line);
    ASSERT_EQ(rows.size(), 3u);
    const auto columns = [](const std::string& row) { // commas outside quotes, plus one
        size_t n = 1;
        bool quoted = false;
        for (char c : row) {
            quoted = c == '"' ? !quoted : quoted;
            n += !quoted && c == ',';
        }
        return n;
    };
    for (const std::string& row : rows)
        EXPECT_EQ(columns(row), columns(rows[0])) << row;
    EXPECT_NE(rows[2].find(",ok,"), std::string::npos) << rows[2];
    EXPECT_NE(rows[2].find("not compared: the reference failed"), std::string::npos) << rows[2];
}

TEST_F(CompareTest, ExplicitVariantsTieAParamToASwap) {
    // The guard-band size only where the guard band is the clipper.
    auto r = rasterflow(
        {"compare", "graphs/tradeoff_clipping.json", "--variant", "clip=clip.homogeneous",
         "--variant", "clip=clip.guardband; clip.guard_band=2", "--repeat", "1", "-o", tmp("ex")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json j = readJson(tmp("ex") + "/compare.json");
    ASSERT_EQ(j["variants"].size(), 3u); // the exact reference and the two
    EXPECT_EQ(j["variants"][2]["swaps"], json::array({"clip=clip.guardband"}));
    EXPECT_EQ(j["variants"][2]["sets"], json::array({"clip.guard_band=2"}));
    EXPECT_EQ(j["variants"][2]["nodes"]["clip"]["type"], "clip.guardband");
    // Without the swap, the param names nothing clip.homogeneous declares: refused.
    r = rasterflow({"compare", "graphs/tradeoff_clipping.json", "--variant", "clip.guard_band=2",
                    "-o", tmp("bad")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_FALSE(fs::exists(tmp("bad")));
}

TEST_F(CompareTest, TheExactReferenceFollowsEachTypesDeclaredCounterpart) {
    // clip.none → clip.homogeneous, which is exact in float64; lighting per pixel in float64;
    // the z-buffer → ray casting (whose params the z-buffer's counterpart settings do not name).
    // The reference comes from the graph as written: one whose clipper is clip.none.
    std::string text = rf::test::readText("graphs/tradeoff_clipping.json");
    const std::string from = "\"type\": \"clip.homogeneous\"";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "\"type\": \"clip.none\"");
    const std::string graph = tmp("scissored.json");
    std::ofstream(graph) << text;
    auto r = rasterflow({"compare", graph, "--repeat", "1", "-o", tmp("exact")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json exact = readJson(tmp("exact") + "/compare.json")["variants"][0];
    EXPECT_EQ(exact["label"], "exact reference");
    auto has = [](const json& list, const std::string& item) {
        return std::find(list.begin(), list.end(), item) != list.end();
    };
    EXPECT_TRUE(has(exact["swaps"], "clip=clip.homogeneous")) << exact.dump();
    EXPECT_TRUE(has(exact["sets"], "clip.precision=\"float64\"")) << exact.dump();
    EXPECT_TRUE(has(exact["sets"], "lighting.shading=\"phong\"")) << exact.dump();
    EXPECT_TRUE(has(exact["swaps"], "visibility=visibility.raycast")) << exact.dump();
    for (auto& set : exact["sets"])
        EXPECT_EQ(set.get<std::string>().rfind("visibility.", 0), std::string::npos) << set;
}

TEST_F(CompareTest, CsvFieldsAreQuoted) {
    // A label with commas and quotes: a CSV reader gets it back whole.
    auto r = rasterflow({"compare", kZfight, "--set", "visibility.background=[0,0,0],[0.5,0.5,0.5]",
                         "--reference", "1", "--repeat", "1", "-o", tmp("q")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    std::ifstream csv(tmp("q") + "/compare.csv");
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    EXPECT_EQ(row.rfind("1,\"visibility.background=[0,0,0]\",image,", 0), 0u) << row;
}

TEST_F(CompareTest, WritesTheTradeoffPlotUnderXvfb) {
    std::string xvfb = "/usr/bin/xvfb-run";
    RF_REQUIRE(fs::exists(xvfb), "xvfb-run is not installed (scripts/install-deps.sh installs it)");
    auto r = rf::test::runProcess(xvfb,
                                  {"-a", rf::test::rasterflowExe(), "compare", kZfight, "--set",
                                   "visibility.depth_format=unorm16,float32", "--repeat", "1", "-o",
                                   tmp("plot")},
                                  RF_SOURCE_DIR);
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    fs::path plot = tmp("plot") + "/tradeoff.png";
    if (!RF_WITH_VTK) {
        // Configured without VTK: the plot is left out and the note says why.
        EXPECT_NE(r.err.find("built without VTK"), std::string::npos) << describe(r);
        EXPECT_FALSE(fs::exists(plot));
        return;
    }
    ASSERT_TRUE(fs::exists(plot)) << describe(r);
    EXPECT_GT(fs::file_size(plot), 5000u); // axes, labels and points, not an empty canvas
}

TEST_F(CompareTest, BadSwapsAreRefusedBeforeAnythingRuns) {
    auto r =
        rasterflow({"compare", kZfight, "--swap", "nosuch=visibility.zbuffer", "-o", tmp("bad")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("--swap nosuch=visibility.zbuffer: error: variant "
                         "\"nosuch=visibility.zbuffer\": no node \"nosuch\" in the graph"),
              std::string::npos)
        << r.err;
    // A type whose ports do not fit the node's links.
    r = rasterflow({"compare", kZfight, "--swap", "visibility=visibility.zbuffer,transform.view",
                    "-o", tmp("bad")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("variant \"visibility=transform.view\""), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("type mismatch"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp("bad")));
    r = rasterflow(
        {"compare", kZfight, "--set", "visibility.depth_format=unorm16,", "-o", tmp("bad")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    r = rasterflow({"compare", kZfight, "--reference", "7", "-o", tmp("bad")});
    EXPECT_EQ(r.exitCode, 2) << describe(r);
    EXPECT_NE(r.err.find("--reference 7: error: no such variant"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp("bad")));
}

} // namespace

namespace {

TEST_F(CompareTest, TimedRoundsGiveIntervalsAndSplitChangedFromSharedStages) {
    auto r = rasterflow({"compare", kZfight, "--set", "visibility.depth_format=unorm16,float32",
                         "--repeat", "4", "--max-runs", "7", "-o", tmp("t")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json j = readJson(tmp("t") + "/compare.json");
    for (auto& v : j["variants"]) {
        SCOPED_TRACE(v["label"].get<std::string>());
        const json& t = v["timing"];
        const int runs = t["runs"];
        EXPECT_GE(runs, 4);
        EXPECT_LE(runs, 7);
        const json& total = t["total_ms"];
        EXPECT_LE(total["ci_low"].get<double>(), total["median"].get<double>());
        EXPECT_LE(total["median"].get<double>(), total["ci_high"].get<double>());
        EXPECT_EQ(v["total_ms_median"], total["median"]);
        EXPECT_LE(v["total_ms_min"].get<double>(), total["median"].get<double>());
        // A round's total is its changed stages plus the others.
        EXPECT_LE(t["changed_ms"]["median"].get<double>(), total["median"].get<double>());
        EXPECT_GE(t["shared_ms"].get<double>(), 0.0);
    }
    // Variant 1 changes visibility (its depth format) and nothing upstream of it; the exact
    // reference changes the precision of every stage it sets to float64.
    EXPECT_EQ(j["variants"][1]["timing"]["changed_nodes"], json::array({"visibility"}));
    EXPECT_GT(j["variants"][0]["timing"]["changed_nodes"].size(), 1u);
    EXPECT_EQ(j["variants"][0]["timing"]["vs_reference"], "reference");
    for (int i : {1, 2}) {
        const std::string verdict = j["variants"][i]["timing"]["vs_reference"];
        EXPECT_TRUE(verdict == "faster" || verdict == "slower" ||
                    verdict == "no measurable difference")
            << verdict;
    }
}

TEST_F(CompareTest, PickPrintsTheFastestVariantThatMeetsTheBudget) {
    // unorm16 gives about 29 % of the pixels to the far plane; float32 and unorm24 none (the
    // planes have one colour: it is the ids that differ).
    auto r = rasterflow({"compare", kZfight, "--set",
                         "visibility.depth_format=unorm16,float32,unorm24", "--repeat", "3",
                         "--max-runs", "5", "--pick", "id_mismatch_percent<=1", "-o", tmp("p")});
    ASSERT_EQ(r.exitCode, 0) << describe(r);
    json j = readJson(tmp("p") + "/compare.json");
    const std::string prefix = "pick id_mismatch_percent<=1: ";
    const auto at = r.out.find(prefix);
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
    // The picked variant meets the budget, and no variant that meets it has a smaller median.
    const int picked = std::stoi(line.substr(prefix.size()));
    auto mismatch = [&](int v) {
        return j["variants"][v]["sinks"]["image"]["id_mismatch_percent"].get<double>();
    };
    EXPECT_LE(mismatch(picked), 1.0) << line;
    for (int v = 0; v < 4; ++v) {
        if (mismatch(v) <= 1.0) {
            EXPECT_LE(j["variants"][picked]["total_ms_median"].get<double>(),
                      j["variants"][v]["total_ms_median"].get<double>())
                << line;
        }
    }
    EXPECT_GT(mismatch(1), 1.0);
    EXPECT_NE(picked, 1) << line;
    EXPECT_NE(line.find("; next best: "), std::string::npos) << line;

    auto none = rasterflow({"compare", kZfight, "--set", "visibility.depth_format=unorm16",
                            "--repeat", "1", "--max-runs", "1", "--pick", "color_max_error<0",
                            "-o", tmp("n")});
    ASSERT_EQ(none.exitCode, 0) << describe(none);
    EXPECT_NE(none.out.find("pick color_max_error<0: no variant meets it\n"), std::string::npos)
        << none.out;

    auto bad = rasterflow({"compare", kZfight, "--set", "visibility.depth_format=unorm16",
                           "--pick", "psnr=40", "-o", tmp("b")});
    EXPECT_EQ(bad.exitCode, 2) << describe(bad);
    EXPECT_NE(bad.err.find("--pick psnr=40: error: no comparison"), std::string::npos)
        << bad.err;
    EXPECT_FALSE(fs::exists(tmp("b")));
}

} // namespace
