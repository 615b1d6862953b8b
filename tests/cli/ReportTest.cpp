// report.html: the plot's scales, and the run and compare pages opened in headless Chromium
// (every node id and variant label in the DOM, a screenshot that is not blank, no request
// leaves the page).
#include "apps/PlotScale.h"
#include "core/io/Png.h"
#include "tests/Requires.h"
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <cctype>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using rf::cli::makePlotScale;
using rf::cli::PlotScale;
using rf::test::rasterflow;
using rf::test::readText;

TEST(PlotScale, LogAxisSpansDecadesWithTicksAtPowersOfTen) {
    // 0.03 .. 250: more than two decades, so log10 from 10^-2 to 10^3.
    const PlotScale s = makePlotScale({0.03, 1.0, 250.0}, 100, 600);
    ASSERT_TRUE(s.log);
    EXPECT_DOUBLE_EQ(s.lo, 0.01);
    EXPECT_DOUBLE_EQ(s.hi, 1000.0);
    const std::vector<double> ticks = s.ticks();
    ASSERT_EQ(ticks.size(), 6u);
    for (size_t i = 0; i < ticks.size(); ++i)
        EXPECT_NEAR(ticks[i], std::pow(10.0, double(i) - 2), 1e-12 * ticks[i]);
    // Five decades over 500 px: 100 px each; 1 is two decades up, 10^3 is the far end.
    EXPECT_NEAR(s(1.0), 300.0, 1e-9);
    EXPECT_NEAR(s(0.01), 100.0, 1e-9);
    EXPECT_NEAR(s(1000.0), 600.0, 1e-9);
    EXPECT_NEAR(s(std::sqrt(10.0)), 350.0, 1e-9); // half a decade above 1
    EXPECT_DOUBLE_EQ(s(0.0), 100.0);              // zero (the reference's error) on the axis
}

TEST(PlotScale, YAxisRunsUpwards) {
    const PlotScale s = makePlotScale({0.001, 10.0}, 400, 20); // pixelLo at the bottom
    ASSERT_TRUE(s.log);
    EXPECT_NEAR(s(0.001), 400.0, 1e-9);
    EXPECT_NEAR(s(10.0), 20.0, 1e-9);
    EXPECT_NEAR(s(0.1), 400.0 - 2 * 95.0, 1e-9);
}

TEST(PlotScale, LinearWithinTwoDecadesAndNiceTicks) {
    const PlotScale s = makePlotScale({2.0, 7.3, 9.0}, 0, 200);
    ASSERT_FALSE(s.log);
    EXPECT_DOUBLE_EQ(s.lo, 0.0);
    EXPECT_DOUBLE_EQ(s.hi, 10.0);
    const std::vector<double> ticks = s.ticks();
    ASSERT_EQ(ticks, (std::vector<double>{0, 2, 4, 6, 8, 10}));
    EXPECT_NEAR(s(5.0), 100.0, 1e-9);
    EXPECT_NEAR(s(7.5), 150.0, 1e-9);
}

TEST(PlotScale, OneValueAndNoValueGiveAUsableAxis) {
    const PlotScale one = makePlotScale({3.0}, 0, 100);
    EXPECT_LT(one.lo, 3.0);
    EXPECT_GT(one.hi, 3.0);
    EXPECT_FALSE(one.ticks().empty());
    const PlotScale none = makePlotScale({}, 0, 100);
    EXPECT_LT(none.lo, none.hi);
    EXPECT_TRUE(std::isfinite(none(0.5)));
}

class ReportTest : public rf::test::TempDirTest {
protected:
    /// Headless Chromium on `page`: its DOM (with --dump-dom) or a screenshot into `png`.
    rf::test::ProcessResult chromium(const fs::path& page, const std::vector<std::string>& args) {
        fs::create_directories(tmp_ / "home");
        std::vector<std::string> all{"HOME=" + tmp("home"), "chromium", "--headless",
                                     "--no-sandbox", "--disable-gpu",
                                     "--user-data-dir=" + tmp("chromium-profile")};
        all.insert(all.end(), args.begin(), args.end());
        all.push_back("file://" + fs::absolute(page).string());
        return rf::test::runProcess("/usr/bin/env", all, tmp_, 120);
    }

    /// The page: no request leaves it. Every src=, href= and url( is a data: URI or a #
    /// fragment (xmlns values name namespaces, they are not requests).
    void expectSelfContained(const std::string& html) {
        // A scan, not std::regex: libstdc++'s regex recurses per character and the data URIs
        // run to megabytes.
        int count = 0;
        auto lower = html;
        for (char& c : lower)
            c = char(std::tolower(static_cast<unsigned char>(c)));
        for (const std::string key : {"src", "href", "url("}) {
            for (size_t at = lower.find(key); at != std::string::npos;
                 at = lower.find(key, at + 1)) {
                size_t p = at + key.size();
                if (key != "url(") {
                    // An attribute: the key starts a word and "=" follows.
                    if (at > 0 && (std::isalnum(static_cast<unsigned char>(lower[at - 1])) ||
                                   lower[at - 1] == '-' || lower[at - 1] == '_'))
                        continue;
                    while (p < lower.size() && std::isspace(static_cast<unsigned char>(lower[p])))
                        ++p;
                    if (p >= lower.size() || lower[p] != '=')
                        continue;
                    ++p;
                    ++count;
                }
                while (p < lower.size() && (std::isspace(static_cast<unsigned char>(lower[p])) ||
                                            lower[p] == '"' || lower[p] == '\''))
                    ++p;
                const std::string value = html.substr(p, 40);
                EXPECT_TRUE(value.rfind("data:", 0) == 0 || value.rfind("#", 0) == 0)
                    << key << " " << value;
            }
        }
        EXPECT_GT(count, 0) << "the page embeds no image";
        EXPECT_EQ(html.find("<link"), std::string::npos);
        EXPECT_EQ(html.find("@import"), std::string::npos);
        EXPECT_EQ(html.find("<iframe"), std::string::npos);
    }

    /// A screenshot of `page` that is not blank: many distinct colours.
    void expectScreenshotNotBlank(const fs::path& page, const std::string& name) {
        const std::string png = tmp(name);
        auto shot = chromium(page, {"--hide-scrollbars", "--window-size=1200,1600",
                                    "--screenshot=" + png});
        ASSERT_TRUE(fs::exists(png)) << shot.err;
        const rf::Image image = rf::readPng(png);
        EXPECT_EQ(image.width, 1200);
        std::set<uint32_t> colours;
        for (size_t i = 0; i + 3 < image.rgba.size(); i += 4)
            colours.insert(uint32_t(image.rgba[i]) << 16 | uint32_t(image.rgba[i + 1]) << 8 |
                           image.rgba[i + 2]);
        EXPECT_GT(colours.size(), 50u) << name << " looks blank";
    }

    bool haveChromium() const { return fs::exists("/usr/bin/chromium"); }
};

TEST_F(ReportTest, RunPageShowsEveryNodeInTheBrowser) {
    RF_REQUIRE(haveChromium(), "chromium is not installed (apt-get install chromium)");
    const std::string out = tmp("run");
    auto r = rasterflow({"run", "graphs/default.json", "-o", out, "--repeat", "2", "--report"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const fs::path page = fs::path(out) / "report.html";
    ASSERT_TRUE(fs::exists(page));
    const std::string html = readText(page);
    expectSelfContained(html);
    EXPECT_NE(html.find("--report"), std::string::npos) << "the command line is shown";
    // The sink's 640-pixel image: a thumbnail that opens the full image on click.
    EXPECT_NE(html.find("<img class=\"thumb\""), std::string::npos);
    EXPECT_NE(html.find("<img class=\"full\""), std::string::npos);

    auto dom = chromium(page, {"--dump-dom"});
    ASSERT_EQ(dom.exitCode, 0) << dom.err;
    ASSERT_NE(dom.out.find("<svg"), std::string::npos);
    const auto stats = nlohmann::json::parse(readText(fs::path(out) / "stats.json"));
    ASSERT_FALSE(stats.at("nodes").empty());
    for (auto& [id, node] : stats.at("nodes").items())
        EXPECT_NE(dom.out.find("data-node=\"" + id + "\""), std::string::npos) << id;
    expectScreenshotNotBlank(page, "run.png");

    // rasterflow report DIR writes the page again from the folder alone.
    fs::remove(page);
    auto again = rasterflow({"report", out});
    ASSERT_EQ(again.exitCode, 0) << again.err;
    const std::string html2 = readText(page);
    expectSelfContained(html2);
    for (auto& [id, node] : stats.at("nodes").items())
        EXPECT_NE(html2.find("data-node=\"" + id + "\""), std::string::npos) << id;
}

// run --sweep --report: one row per frame with its value, time and picture.
TEST_F(ReportTest, ASweepsPageShowsEveryFrame) {
    const std::string out = tmp("sweep");
    auto r = rasterflow({"run", "graphs/default.json", "--sweep", "camera.fovy_deg=30,40,50", "-o",
                         out, "--report"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.out.find("report.html"), std::string::npos) << r.out;
    const std::string html = readText(fs::path(out) / "report.html");
    expectSelfContained(html);
    EXPECT_NE(html.find("Sweep of <code>camera.fovy_deg</code>: 3 frames"), std::string::npos);
    for (const std::string frame : {"frame_0000.png", "frame_0001.png", "frame_0002.png"})
        EXPECT_NE(html.find("<figcaption>" + frame), std::string::npos) << frame;
    EXPECT_EQ(html.find("Images (sinks)"), std::string::npos) << "frames are not listed twice";
    // rasterflow report DIR: the same section from the folder alone.
    auto again = rasterflow({"report", out});
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_NE(readText(fs::path(out) / "report.html").find("Sweep of"), std::string::npos);
}

TEST_F(ReportTest, ComparePageShowsEveryVariantInTheBrowser) {
    RF_REQUIRE(haveChromium(), "chromium is not installed (apt-get install chromium)");
    const std::string out = tmp("compare");
    auto r = rasterflow({"compare", "graphs/tradeoff_depth.json", "--set",
                         "visibility.depth_format=unorm16,float32", "--repeat", "2",
                         "--max-runs", "3", "-o", out, "--report"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const fs::path page = fs::path(out) / "report.html";
    ASSERT_TRUE(fs::exists(page));
    const std::string html = readText(page);
    expectSelfContained(html);

    auto dom = chromium(page, {"--dump-dom"});
    ASSERT_EQ(dom.exitCode, 0) << dom.err;
    const auto compare = nlohmann::json::parse(readText(fs::path(out) / "compare.json"));
    ASSERT_EQ(compare.at("variants").size(), 3u); // the exact reference and the two formats
    for (auto& v : compare.at("variants")) {
        const std::string label = v.at("label");
        EXPECT_NE(dom.out.find(label), std::string::npos) << label;
    }
    EXPECT_NE(dom.out.find("class=\"plot\""), std::string::npos);
    EXPECT_NE(dom.out.find("(reference)"), std::string::npos);
    expectScreenshotNotBlank(page, "compare.png");

    fs::remove(page);
    auto again = rasterflow({"report", out});
    ASSERT_EQ(again.exitCode, 0) << again.err;
    EXPECT_TRUE(fs::exists(page));
}

TEST_F(ReportTest, PrunedNodesAreGreyedWithThePlannersReasonAndOverridesAreListed) {
    const std::string out = tmp("pruned");
    auto r = rasterflow({"run", "tests/cli/graphs/pruned.json", "-o", out, "--set",
                         "camera.fovy_deg=50", "--report", "-q"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string html = readText(fs::path(out) / "report.html");
    const auto stats = nlohmann::json::parse(readText(fs::path(out) / "stats.json"));
    int pruned = 0;
    for (auto& [id, node] : stats.at("nodes").items()) {
        if (node.at("ran"))
            continue;
        ++pruned;
        // Its row is greyed and gives the planner's reason in full.
        const size_t row = html.find("<tr class=\"pruned\"><td class=\"num\">");
        ASSERT_NE(row, std::string::npos);
        EXPECT_NE(html.find("<code>" + id + "</code>", row), std::string::npos) << id;
        EXPECT_NE(html.find("pruned: " + node.at("pruned").get<std::string>()),
                  std::string::npos)
            << id;
    }
    EXPECT_EQ(pruned, 2); // spare and camera2: nothing reads them
    EXPECT_NE(html.find("<code>fovy_deg</code> = 50 (default 45.0)"), std::string::npos);
}

TEST_F(ReportTest, AFailingVariantIsARowThatSaysWhy) {
    const std::string broken = writeFile("broken.obj", "v 0 0 0\nthis is not OBJ\n");
    const std::string out = tmp("out");
    auto r = rasterflow({"compare", "graphs/default.json", "--variant", "mesh.radii=[1,0.3]",
                         "--variant", "mesh.shape=file; mesh.path=\"" + broken + "\"",
                         "--reference", "1", "--repeat", "1", "--max-runs", "1", "-o", out,
                         "--report"});
    EXPECT_EQ(r.exitCode, 2) << r.err;
    const std::string html = readText(fs::path(out) / "report.html");
    EXPECT_NE(html.find("mesh.shape=file; mesh.path=&quot;"), std::string::npos);
    EXPECT_NE(html.find("class=\"warn\">failed: "), std::string::npos);
    EXPECT_NE(html.find("broken.obj"), std::string::npos);
    // No coordinate or number of the variant that has none is printed as "nan".
    for (const char* bad : {"\"nan", "\"-nan", ">nan<", ",nan", "nan,", " nan"})
        EXPECT_EQ(html.find(bad), std::string::npos) << bad;
}

TEST_F(ReportTest, ReportOfAFolderThatIsNoOutputIsABadInput) {
    auto r = rasterflow({"report", tmp("")});
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.err.find("not a RasterFlow output folder"), std::string::npos) << r.err;
}

} // namespace
