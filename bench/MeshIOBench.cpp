// readMeshFile on an icosphere of level 7 or 8 (163 842 / 655 362 vertices, 327 680 /
// 1 310 720 triangles) written once to a temp file: OBJ with every coordinate printed %.17g
// (the exact binary64 back), binary little-endian PLY with double coordinates and binary STL.
// Counters: bytes/s of the file (SetBytesProcessed) and triangles/s.
#include "core/geometry/MeshIO.h"
#include "core/geometry/Procedural.h"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

namespace {

using namespace rf;
namespace fs = std::filesystem;

/// A folder of this process for the files, removed when the benchmark exits.
struct ScratchDir {
    fs::path dir =
        fs::temp_directory_path() / ("rasterflow-bench-meshio-" + std::to_string(::getpid()));
    ScratchDir() { fs::create_directories(dir); }
    ~ScratchDir() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};
const fs::path& scratchDir() {
    static const ScratchDir scratch;
    return scratch.dir;
}

void writeObj(const Mesh& m, std::FILE* out) {
    for (const Vec4& p : m.positions)
        std::fprintf(out, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
    for (size_t t = 0; t < m.triangleCount(); ++t)
        std::fprintf(out, "f %u %u %u\n", m.indices[3 * t] + 1, m.indices[3 * t + 1] + 1,
                     m.indices[3 * t + 2] + 1);
}

void writePly(const Mesh& m, std::FILE* out) {
    std::fprintf(out,
                 "ply\nformat binary_little_endian 1.0\nelement vertex %zu\n"
                 "property double x\nproperty double y\nproperty double z\nelement face %zu\n"
                 "property list uchar int vertex_indices\nend_header\n",
                 m.vertexCount(), m.triangleCount());
    for (const Vec4& p : m.positions) {
        const double xyz[3] = {p.x, p.y, p.z};
        std::fwrite(xyz, sizeof xyz, 1, out); // the bench runs on little-endian hosts
    }
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const unsigned char n = 3;
        const int32_t v[3] = {int32_t(m.indices[3 * t]), int32_t(m.indices[3 * t + 1]),
                              int32_t(m.indices[3 * t + 2])};
        std::fwrite(&n, 1, 1, out);
        std::fwrite(v, sizeof v, 1, out);
    }
}

void writeStl(const Mesh& m, std::FILE* out) {
    char header[80] = "rasterflow bench icosphere";
    std::fwrite(header, sizeof header, 1, out);
    const uint32_t n = uint32_t(m.triangleCount());
    std::fwrite(&n, 4, 1, out);
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        float record[12] = {};
        for (int k = 0; k < 3; ++k) {
            const Vec4& p = m.positions[m.indices[3 * t + size_t(k)]];
            record[3 + 3 * k] = float(p.x);
            record[4 + 3 * k] = float(p.y);
            record[5 + 3 * k] = float(p.z);
        }
        const uint16_t attributes = 0;
        std::fwrite(record, sizeof record, 1, out);
        std::fwrite(&attributes, 2, 1, out);
    }
}

/// The icosphere of `level` written as `ext` (".obj", ".ply", ".stl"), once per process.
const std::string& meshFile(int level, const std::string& ext) {
    static std::map<std::string, std::string> files;
    const std::string key = std::to_string(level) + ext;
    auto it = files.find(key);
    if (it != files.end())
        return it->second;
    const Mesh m = makeIcosphere(level, 1.0);
    const std::string path = (scratchDir() / ("icosphere" + key)).string();
    std::FILE* out = std::fopen(path.c_str(), "wb");
    if (!out)
        throw std::runtime_error("cannot write " + path);
    if (ext == ".obj")
        writeObj(m, out);
    else if (ext == ".ply")
        writePly(m, out);
    else
        writeStl(m, out);
    if (std::fclose(out) != 0)
        throw std::runtime_error("cannot write " + path);
    return files.emplace(key, path).first->second;
}

void readCase(benchmark::State& state, const std::string& ext) {
    const std::string& path = meshFile(int(state.range(0)), ext);
    const auto bytes = fs::file_size(path);
    size_t triangles = 0;
    for (auto _ : state) {
        Mesh m = readMeshFile(path);
        triangles = m.triangleCount();
        benchmark::DoNotOptimize(m.positions.data());
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes));
    state.counters["MB"] = double(bytes) / 1e6;
    state.counters["triangles/s"] =
        benchmark::Counter(double(triangles), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ReadObj(benchmark::State& state) { readCase(state, ".obj"); }
void BM_ReadPlyBinary(benchmark::State& state) { readCase(state, ".ply"); }
void BM_ReadStlBinary(benchmark::State& state) { readCase(state, ".stl"); }

} // namespace

BENCHMARK(BM_ReadObj)->Arg(7)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadPlyBinary)->Arg(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadStlBinary)->Arg(8)->Unit(benchmark::kMillisecond);
