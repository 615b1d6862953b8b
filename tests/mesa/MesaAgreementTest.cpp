// Mesa as a second opinion: scenes rendered by RasterFlow and by Mesa's fixed-function GL
// (OSMesa) from the same world-space triangles, camera, light and material. The visible face
// must agree on at least 99.99 % of the pixels (background included), and where both show the
// same face of a Gouraud-lit scene with Blinn's N·H (GL's model) the 8-bit colour must agree
// within 1/255. RasterFlow runs with fill_rule opengl, GL's tie rule. The pixels that still
// differ are on edges, where the two disagree about which triangle covers a centre that
// float32 vertices (GL's) and float64 ones (RasterFlow's) put on different sides of an edge.
// Lines: seeded screen-space segments through raster.lines (DDA, Bresenham) and GL_LINES, each
// alone; away from the ends and outside tie columns the pixels must agree (README, "Mesa as a
// second opinion").
#include "../../bench/GlPeer.h"

#include "core/io/Png.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>

namespace rf {
namespace {

Registry& registry() {
    static Registry r = [] {
        Registry reg;
        loadPlugin(reg, RF_BIN_DIR "/rfplugin_nodes.so");
        loadPlugin(reg, RF_BIN_DIR "/rfplugin_bench.so");
        return reg;
    }();
    return r;
}

GraphNode& node(Graph& graph, const std::string& id) {
    for (GraphNode& n : graph.nodes)
        if (n.id == id)
            return n;
    throw InputError("no node " + id);
}

struct Agreement {
    size_t pixels = 0, idAgree = 0, sameFace = 0, colourWithin1 = 0;
    int worstColour = 0;
};

// Renders `scene` (a file in bench/scenes) at 960×540, changed by `edit`, through both.
Agreement renderBoth(const std::string& scene, const std::function<void(Graph&)>& edit) {
    std::vector<Diagnostic> diagnostics;
    Graph graph = loadGraph(std::string(RF_SOURCE_DIR) + "/bench/scenes/" + scene, diagnostics);
    throwIfAny(diagnostics);
    node(graph, "camera").params["width"] = 960;
    node(graph, "camera").params["height"] = 540;
    node(graph, "visibility").params["fill_rule"] = "opengl";
    edit(graph);
    validateGraph(graph, registry(), diagnostics);
    throwIfAny(diagnostics);

    std::vector<std::string> probes;
    const Graph noSinks = glpeer::withoutSinks(registry(), graph, probes);
    ExecOptions options;
    options.outputDir = std::filesystem::temp_directory_path();
    const RunResult run = glpeer::execute(registry(), noSinks, probes, options);
    auto fb = std::dynamic_pointer_cast<const Framebuffer>(run.values.at(probes.at(0)));
    if (!fb)
        throw RunError(scene + ": the sink does not read a framebuffer");
    const Image rfImage = imageFromFramebuffer(*fb, FramebufferPlane::Color);

    const glpeer::PeerScene peer = glpeer::peerScene(registry(), graph);
    glpeer::OsMesa gl(peer.camera.width, peer.camera.height);
    glpeer::glFrame(glpeer::setUpGl(peer));
    glpeer::glCheck("drawing");
    const std::vector<uint8_t> glColour = glpeer::topDown(gl);
    const std::vector<int32_t> glIds = glpeer::drawFaceIds(peer, gl);

    Agreement a;
    a.pixels = fb->primId.size();
    const bool compareColour = peer.shading == "gouraud" && peer.model == "blinn";
    for (size_t i = 0; i < a.pixels; ++i) {
        if (fb->primId[i] != glIds[i])
            continue;
        ++a.idAgree;
        if (fb->primId[i] < 0 || !compareColour)
            continue;
        ++a.sameFace;
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(rfImage.rgba[4 * i + size_t(c)]) -
                                             int(glColour[4 * i + size_t(c)])));
        a.colourWithin1 += worst <= 1;
        a.worstColour = std::max(a.worstColour, worst);
    }
    std::printf("%s: ids agree on %zu of %zu pixels (%.4f %%); same face %zu, colour within "
                "1/255 on %zu, worst %d/255\n",
                scene.c_str(), a.idAgree, a.pixels, 100.0 * double(a.idAgree) / double(a.pixels),
                a.sameFace, a.colourWithin1, a.worstColour);
    return a;
}

void expectAgreement(const Agreement& a, bool colour) {
    EXPECT_GE(double(a.idAgree), 0.9999 * double(a.pixels));
    if (colour) {
        EXPECT_GT(a.sameFace, a.pixels / 20); // the scene is not mostly background
        EXPECT_EQ(a.colourWithin1, a.sameFace);
    }
}

TEST(MesaAgreement, CulledSphere) {
    expectAgreement(renderBoth("sphere82k.json", [](Graph&) {}), true);
}

TEST(MesaAgreement, TiltedGridPartlyOffScreen) {
    expectAgreement(renderBoth("grid131k.json", [](Graph&) {}), true);
}

TEST(MesaAgreement, OverdrawnSoup) {
    expectAgreement(renderBoth("soup100k.json", [](Graph&) {}), true);
}

TEST(MesaAgreement, GridCrossingTheNearPlane) {
    // The grid reaches to 1.9 from the eye; a near plane at 2.6 cuts off its lower part.
    expectAgreement(
        renderBoth("grid131k.json", [](Graph& g) { node(g, "camera").params["near"] = 2.6; }),
        true);
}

TEST(MesaAgreement, FlatShadedSphereShowsTheSameFaces) {
    // Flat shading lights each face once in RasterFlow and at its last vertex in GL, so only
    // the faces are compared.
    expectAgreement(renderBoth("sphere82k.json",
                               [](Graph& g) { node(g, "lighting").params["shading"] = "flat"; }),
                    false);
}

// Lines: a fixed, seeded set of screen-space segments drawn by raster.lines (DDA and
// Bresenham) and by GL_LINES, each segment alone, in a 512 × 512 frame.
constexpr int kLineFrame = 512;

// 200 segments, 25 in each octant, lengths from 1 to 300 pixels (log-uniform), at least 16
// pixels from the border. Endpoints by kind, in turn: at pixel centres (k + ½), on pixel edges
// (x or y an integer), at pixel corners (both integers), anywhere on a 1/64 grid (float32 and
// llvmpipe's 1/256 subpixel grid hold them exactly, so GL sees RasterFlow's points). A few are
// horizontal, vertical or diagonal.
std::vector<glpeer::ScreenSegment> lineSegments() {
    std::mt19937 rng(20251223);
    // From the raw 32-bit output, which the standard fixes (the distributions it does not).
    auto uniform = [&rng] { return double(rng()) / 4294967296.0; };
    const double lo = 16, hi = kLineFrame - 16;
    std::vector<glpeer::ScreenSegment> out;
    for (int s = 0; out.size() < 200; ++s) {
        const int octant = s % 8, kind = (s / 8) % 4;
        double angle = (octant + uniform()) * std::numbers::pi / 4;
        if (s % 37 == 0)
            angle = octant * std::numbers::pi / 4; // axis-aligned or diagonal
        const double length = std::exp(uniform() * std::log(300.0));
        auto snap = [kind](double v, bool first) {
            switch (kind) {
            case 0: return std::floor(v) + 0.5;
            case 1: return first ? std::round(v) : std::round(v * 64) / 64;
            case 2: return std::round(v);
            default: return std::round(v * 64) / 64;
            }
        };
        const double x0 = lo + uniform() * (hi - lo), y0 = lo + uniform() * (hi - lo);
        glpeer::ScreenSegment seg{snap(x0, true), snap(y0, false),
                                  snap(x0 + length * std::cos(angle), false),
                                  snap(y0 + length * std::sin(angle), true)};
        if (std::min({seg.x0, seg.y0, seg.x1, seg.y1}) < lo ||
            std::max({seg.x0, seg.y0, seg.x1, seg.y1}) > hi)
            continue; // past the margin: draw another
        out.push_back(seg);
    }
    return out;
}

// RasterFlow's pixels of each segment alone: graphs/lines_pixel_grid.json with its segments
// replaced, both raster.lines nodes at 512 × 512 without a depth test.
std::vector<std::vector<glpeer::PixelXY>>
rasterFlowLinePixels(const std::vector<glpeer::ScreenSegment>& segments, const std::string& id) {
    std::vector<Diagnostic> diagnostics;
    Graph graph =
        loadGraph(std::string(RF_SOURCE_DIR) + "/graphs/lines_pixel_grid.json", diagnostics);
    throwIfAny(diagnostics);
    for (const char* raster : {"dda", "bresenham"}) {
        node(graph, raster).params["width"] = kLineFrame;
        node(graph, raster).params["height"] = kLineFrame;
        node(graph, raster).params["depth_test"] = false;
    }
    std::vector<std::string> probes;
    Graph noSinks = glpeer::withoutSinks(registry(), graph, probes);
    const std::string probe = id + ".framebuffer";
    ExecOptions options;
    options.outputDir = std::filesystem::temp_directory_path();
    std::vector<std::vector<glpeer::PixelXY>> out;
    for (const glpeer::ScreenSegment& s : segments) {
        node(noSinks, "segments").params["segments"] =
            Json::array({Json{{"from", {s.x0, s.y0}}, {"to", {s.x1, s.y1}}}});
        validateGraph(noSinks, registry(), diagnostics);
        throwIfAny(diagnostics);
        const RunResult run = glpeer::execute(registry(), noSinks, {probe}, options);
        auto fb = std::dynamic_pointer_cast<const Framebuffer>(run.values.at(probe));
        if (!fb)
            throw RunError(probe + " is not a framebuffer");
        std::vector<glpeer::PixelXY> pixels;
        for (int y = 0; y < fb->height; ++y)
            for (int x = 0; x < fb->width; ++x)
                if (fb->primId[fb->index(x, y)] >= 0)
                    pixels.push_back({x, y});
        std::sort(pixels.begin(), pixels.end());
        out.push_back(std::move(pixels));
    }
    return out;
}

// Whether the segment passes exactly through a pixel boundary at the centre of the major
// column (row, for a steep segment) pixel p is in: the tie the two rules may split either way.
// Exact: the coordinates are on a 1/64 grid below 512, so the products are exact in double.
bool inTieColumn(const glpeer::ScreenSegment& s, const glpeer::PixelXY& p) {
    const double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    if (std::abs(dx) >= std::abs(dy)) {
        // y(x) = y0 + (x − x0)·dy/dx at x = p.x + ½; an integer iff y0·dx + (x − x0)·dy is a
        // multiple of dx.
        return std::fmod(s.y0 * dx + (p.x + 0.5 - s.x0) * dy, dx) == 0.0;
    }
    return std::fmod(s.x0 * dy + (p.y + 0.5 - s.y0) * dx, dy) == 0.0;
}

struct LineAgreement {
    size_t segments = 0;
    size_t both = 0, rfOnly = 0, glOnly = 0; // every pixel
    // More than 1 px from both ends, outside tie columns.
    size_t interiorBoth = 0, interiorRfOnly = 0, interiorGlOnly = 0;
    // More than 1 px from both ends, in tie columns: the pixels either sets, and where they differ.
    size_t tiePixels = 0, tieDiffer = 0;
    int worstCountDifference = 0; // |RasterFlow's pixels − GL's|, worst segment
    size_t segmentsWithinTwo = 0; // segments whose counts differ by 2 at most
    size_t segmentsIdentical = 0; // segments with the same pixels
    std::string worstInterior;    // the segment with the most interior disagreement
};

// Over the segments `which` accepts.
LineAgreement compareLines(const std::vector<glpeer::ScreenSegment>& segments,
                           const std::vector<std::vector<glpeer::PixelXY>>& rf,
                           const std::vector<std::vector<glpeer::PixelXY>>& gl,
                           const std::function<bool(const glpeer::ScreenSegment&)>& which) {
    LineAgreement a;
    size_t worstInterior = 0;
    for (size_t s = 0; s < segments.size(); ++s) {
        const glpeer::ScreenSegment& seg = segments[s];
        if (!which(seg))
            continue;
        ++a.segments;
        // Within 1 px (Chebyshev) of the pixel either endpoint lies in.
        auto nearEnd = [&seg](const glpeer::PixelXY& p) {
            auto near = [&p](double x, double y) {
                return std::max(std::abs(p.x - std::floor(x)), std::abs(p.y - std::floor(y))) <=
                       1.0;
            };
            return near(seg.x0, seg.y0) || near(seg.x1, seg.y1);
        };
        std::vector<glpeer::PixelXY> both, rfOnly, glOnly;
        std::set_intersection(rf[s].begin(), rf[s].end(), gl[s].begin(), gl[s].end(),
                              std::back_inserter(both));
        std::set_difference(rf[s].begin(), rf[s].end(), gl[s].begin(), gl[s].end(),
                            std::back_inserter(rfOnly));
        std::set_difference(gl[s].begin(), gl[s].end(), rf[s].begin(), rf[s].end(),
                            std::back_inserter(glOnly));
        a.both += both.size();
        a.rfOnly += rfOnly.size();
        a.glOnly += glOnly.size();
        auto interior = [&](const std::vector<glpeer::PixelXY>& v, bool tie) {
            return size_t(std::count_if(v.begin(), v.end(), [&](const glpeer::PixelXY& p) {
                return !nearEnd(p) && inTieColumn(seg, p) == tie;
            }));
        };
        a.interiorBoth += interior(both, false);
        const size_t rfOut = interior(rfOnly, false), glOut = interior(glOnly, false);
        a.tieDiffer += interior(rfOnly, true) + interior(glOnly, true);
        a.tiePixels += interior(both, true) + interior(rfOnly, true) + interior(glOnly, true);
        a.interiorRfOnly += rfOut;
        a.interiorGlOnly += glOut;
        const int difference = std::abs(int(rf[s].size()) - int(gl[s].size()));
        a.worstCountDifference = std::max(a.worstCountDifference, difference);
        a.segmentsWithinTwo += difference <= 2;
        a.segmentsIdentical += rfOnly.empty() && glOnly.empty();
        if (rfOut + glOut > worstInterior) {
            worstInterior = rfOut + glOut;
            std::ostringstream o;
            o << "segment " << s << " (" << seg.x0 << ", " << seg.y0 << ") → (" << seg.x1 << ", "
              << seg.y1 << "): " << rfOut << " interior pixels only RasterFlow's, " << glOut
              << " only GL's";
            a.worstInterior = o.str();
        }
    }
    return a;
}

std::string describe(const LineAgreement& a) {
    const size_t interior = a.interiorBoth + a.interiorRfOnly + a.interiorGlOnly;
    std::ostringstream o;
    o.precision(6);
    o << "all pixels: both " << a.both << ", only RasterFlow " << a.rfOnly << ", only GL "
      << a.glOnly << "; more than 1 px from the ends, outside tie columns: both " << a.interiorBoth
      << ", only RasterFlow " << a.interiorRfOnly << ", only GL " << a.interiorGlOnly << " ("
      << 100.0 * double(a.interiorBoth) / double(std::max<size_t>(interior, 1))
      << " % agree); in tie columns " << a.tiePixels << " pixels, " << a.tieDiffer
      << " set by one only; pixel counts within 2 on " << a.segmentsWithinTwo << " of "
      << a.segments << " segments (worst difference " << a.worstCountDifference
      << "), identical on " << a.segmentsIdentical;
    if (!a.worstInterior.empty())
        o << "; worst: " << a.worstInterior;
    return o.str();
}

bool centred(double v) { return v - std::floor(v) == 0.5; }

void expectLinesAgree(const LineAgreement& a) {
    const std::string report = describe(a);
    const size_t interior = a.interiorBoth + a.interiorRfOnly + a.interiorGlOnly;
    EXPECT_GT(interior, a.both / 2) << report; // the interiors are most of the pixels
    EXPECT_GE(double(a.interiorBoth), 0.999 * double(interior)) << report;
    EXPECT_EQ(a.segmentsWithinTwo, a.segments) << report;
}

class MesaLines : public ::testing::TestWithParam<std::string> {};

// Away from its ends a segment takes, in each major column, the pixel it passes through at the
// column's centre in both. Where it passes exactly through a pixel boundary there (a tie column)
// each breaks the tie its own way: llvmpipe by the edge functions of the parallelogram it draws
// (the side depends on the segment's direction and endpoints), the lecture's incremental DDA as
// its accumulated m falls, Bresenham on the side of the lower-major endpoint; tie columns are
// counted apart. At the ends GL's
// diamond-exit rule leaves out the last pixel unless the segment leaves its diamond, and RasterFlow
// draws every column from the first endpoint's pixel to the last one's, so the counts may differ
// by up to 2. Bresenham moves the endpoints to their pixels' centres first, so it draws another
// segment unless they are there already: it is held to GL on those segments only.
TEST_P(MesaLines, InteriorPixelsAgreeWithGl) {
    const std::vector<glpeer::ScreenSegment> segments = lineSegments();
    const auto rf = rasterFlowLinePixels(segments, GetParam());
    glpeer::OsMesa gl(kLineFrame, kLineFrame);
    const auto glPixels = glpeer::glLinePixels(segments, gl);
    const LineAgreement all =
        compareLines(segments, rf, glPixels, [](const auto&) { return true; });
    const LineAgreement atCentres = compareLines(segments, rf, glPixels, [](const auto& s) {
        return centred(s.x0) && centred(s.y0) && centred(s.x1) && centred(s.y1);
    });
    std::printf("lines, %s, all %zu segments: %s\n", GetParam().c_str(), all.segments,
                describe(all).c_str());
    std::printf("lines, %s, the %zu with endpoints at pixel centres: %s\n", GetParam().c_str(),
                atCentres.segments, describe(atCentres).c_str());
    EXPECT_GE(atCentres.segments, 40u);
    expectLinesAgree(atCentres);
    if (GetParam() == "dda")
        expectLinesAgree(all);
}

INSTANTIATE_TEST_SUITE_P(MesaAgreement, MesaLines, ::testing::Values("dda", "bresenham"),
                         [](const ::testing::TestParamInfo<std::string>& algorithm) {
                             return algorithm.param;
                         });

} // namespace
} // namespace rf
