// What sink.image does with a 1920×1080 frame, step by step: the framebuffer's colour plane to
// 8-bit RGBA (imageFromFramebuffer, linear as by default and sRGB), the PNG encoding at the
// sink's default zlib level (encodePng), and both with the file written (writePng). The frame
// is the culled level-6 sphere the visibility benchmarks draw, so the PNG compresses as a
// rendered picture does.
#include "BenchSphere.h"
#include "core/io/Png.h"
#include "core/raster/ZBuffer.h"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace {

using namespace rf;
using namespace rf::bench;

const Framebuffer& frame() {
    static const Framebuffer fb = [] {
        Framebuffer out(kWidth, kHeight);
        ZBufferSettings settings;
        settings.cullBackFaces = true;
        ZBufferCounters counters;
        const SurfaceShading shading = defaultSurfaceShading(sphere(6));
        renderZBuffer(sphere(6), out, settings, shading, counters);
        return out;
    }();
    return fb;
}

void BM_ImageFromFramebuffer(benchmark::State& state) {
    const Framebuffer& fb = frame();
    const ColorEncoding encoding = state.range(0) ? ColorEncoding::Srgb : ColorEncoding::Linear;
    const int threads = int(state.range(1));
    for (auto _ : state) {
        const Image image = imageFromFramebuffer(fb, FramebufferPlane::Color, threads, encoding);
        benchmark::DoNotOptimize(image.rgba.data());
    }
}

void BM_EncodePng(benchmark::State& state) {
    const Image image = imageFromFramebuffer(frame(), FramebufferPlane::Color);
    size_t bytes = 0;
    for (auto _ : state) {
        const std::string png = encodePng(image, int(state.range(0)), int(state.range(1)));
        bytes = png.size();
        benchmark::DoNotOptimize(png.data());
    }
    state.counters["png_bytes"] = double(bytes);
}

// The sink's work at its defaults: convert, encode, write the file.
void BM_WritePng(benchmark::State& state) {
    const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                       ("rasterflow-bench-" + std::to_string(::getpid()) + ".png");
    const Framebuffer& fb = frame();
    const int threads = int(state.range(0));
    for (auto _ : state)
        writePng(file, imageFromFramebuffer(fb, FramebufferPlane::Color, threads),
                 kPngFastCompression, threads);
    std::error_code ec;
    std::filesystem::remove(file, ec);
}

} // namespace

BENCHMARK(BM_ImageFromFramebuffer)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"srgb", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_EncodePng)
    ->ArgsProduct({{1, 6}, {1, 2}})
    ->ArgNames({"level", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_WritePng)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
