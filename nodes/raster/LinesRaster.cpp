// screen → framebuffer: segments drawn one pixel per major-axis step, DDA or Bresenham.
#include "nodes/raster/LinesRaster.h"

#include "core/raster/Lines.h"
#include "nodes/Common.h"

#include <cmath>

namespace rf::nodes {

void registerLinesRaster(Registry& registry) {
    NodeDecl d;
    d.type = "raster.lines";
    d.brief = "screen → framebuffer: DDA (x += 1, y += m, round) or Bresenham (midpoint, integers "
              "only), all octants, with a depth test";
    d.inputs = {repeatableIn("lines", "lines@screen", "segments in pixels, drawn in link order"),
                optionalIn("camera", "camera", "gives the framebuffer size (else width/height)"),
                PortDecl{"points", *PortType::parse("points@screen"),
                         "points drawn as 3×3 dots after the lines", true, true, "", ""}};
    d.outputs = {outPort("framebuffer", "framebuffer", "colour, depth and segment id")};
    d.params = {
        ParamDecl::choice("algorithm", "bresenham", {"dda", "bresenham"}, "line algorithm"),
        ParamDecl::boolean("depth_test", true,
                           "keep the nearer pixel (lequal) where segments overlap"),
        ParamDecl::integer("width", 640, "framebuffer width without a camera")
            .atLeast(1)
            .atMost(16384)
            .readUnlessConnected("camera"),
        ParamDecl::integer("height", 480, "framebuffer height without a camera")
            .atLeast(1)
            .atMost(16384)
            .readUnlessConnected("camera"),
        ParamDecl::json("background", Json::array({0.06, 0.06, 0.08}), "[r, g, b]",
                        "colour where nothing is drawn",
                        [](const Json& v) { return checkVec3In(v, 0, 1); }),
    };
    d.checkParams = [](const Json& p) {
        // Each param is in range, but 16384 × 16384 is 256 Mpixels (6.4 GiB of framebuffer):
        // refused here, with the memory it would take, as scene.camera refuses its viewport.
        constexpr double kMaxPixels = 64.0 * 1024 * 1024;
        constexpr double kBytesPerPixel = 25; // colour, depth, id, overflow
        std::vector<std::string> problems;
        const double pixels = p["width"].get<double>() * p["height"].get<double>();
        if (pixels > kMaxPixels)
            problems.push_back("framebuffer " + p["width"].dump() + "x" + p["height"].dump() +
                               " = " + std::to_string((long long)(pixels / (1 << 20))) +
                               " Mpixels needs " +
                               std::to_string((long long)(pixels * kBytesPerPixel / (1 << 20))) +
                               " MiB of memory; the limit is " +
                               std::to_string(int(kMaxPixels / (1 << 20))) + " Mpixels");
        return problems;
    };
    d.execute = [](NodeContext& ctx) {
        int width = int(ctx.integer("width")), height = int(ctx.integer("height"));
        if (ctx.hasInput("camera")) {
            auto camera = ctx.input<Camera>("camera");
            if (camera->supersample > 1 && camera->samplePattern == SamplePattern::Rotated)
                throw InputError("the camera's rotated sample grid is drawn by visibility.zbuffer "
                                 "only; lines draw on the ordered grid (sample_pattern ordered)");
            width = camera->width;
            height = camera->height;
        }
        auto fb =
            std::make_shared<Framebuffer>(width, height, Vec3f(toVec3(ctx.json("background"))));
        const bool dda = ctx.string("algorithm") == "dda";
        const bool depthTest = ctx.boolean("depth_test");
        double pixels = 0, drawn = 0, ties = 0;
        for (auto& lines : ctx.inputs<Lines>("lines")) {
            for (size_t s = 0; s < lines->segmentCount(); ++s) {
                Vec3 p0(lines->points[2 * s]), p1(lines->points[2 * s + 1]);
                auto line = dda ? rasterLineDDA(p0, p1) : rasterLineBresenham(p0, p1);
                ties += countTieColumns(p0, p1);
                Vec3f color = lines->colors.empty() ? Vec3f(1.0f) : Vec3f(lines->colors[s]);
                int32_t id = lines->ids.empty() ? int32_t(s) : int32_t(lines->ids[s]);
                for (auto& px : line) {
                    ++pixels;
                    if (px.x < 0 || px.y < 0 || px.x >= width || px.y >= height)
                        continue; // scissor: outside the framebuffer
                    size_t i = fb->index(px.x, px.y);
                    if (depthTest && px.depth > fb->depth[i])
                        continue;
                    fb->color[i] = color;
                    fb->depth[i] = px.depth;
                    fb->primId[i] = id;
                    ++drawn;
                }
            }
        }
        for (auto& points : ctx.inputs<Points>("points")) {
            for (size_t i = 0; i < points->positions.size(); ++i) {
                // The pixel the point is in (pixel (i, j) covers [i, i+1) × [j, j+1)), as
                // for line endpoints and triangle samples.
                const double px = std::floor(points->positions[i].x);
                const double py = std::floor(points->positions[i].y);
                if (!(std::abs(px) <= kMaxRasterCoordinate && std::abs(py) <= kMaxRasterCoordinate))
                    continue; // far outside (or not a number): no pixel of the framebuffer
                const int cx = int(px), cy = int(py);
                Vec3f color = points->colors.empty() ? Vec3f(1.0f) : Vec3f(points->colors[i]);
                for (int y = cy - 1; y <= cy + 1; ++y)
                    for (int x = cx - 1; x <= cx + 1; ++x)
                        if (x >= 0 && y >= 0 && x < width && y < height) {
                            size_t k = fb->index(x, y);
                            fb->color[k] = color;
                            fb->primId[k] =
                                points->ids.empty() ? int32_t(i) : int32_t(points->ids[i]);
                        }
            }
            ctx.count("points", double(points->positions.size()));
        }
        ctx.count("pixels", pixels);
        ctx.count("pixels_written", drawn);
        ctx.count("tie_columns", ties);
        ctx.setOutput("framebuffer", fb);
    };
    // Into the camera's frame when one is linked, else one of width × height.
    d.estimateSize = [](const Json& p, const SizeEstimate& in, const std::filesystem::path&) {
        SizeEstimate out = in;
        if (out.pixels == 0)
            out.pixels = p["width"].get<double>() * p["height"].get<double>();
        return out;
    };
    registry.add(std::move(d));
}

} // namespace rf::nodes
