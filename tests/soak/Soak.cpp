// make soak: every graph in graphs/ rendered many times in one process.
//
// Phase 1 renders each graph `--runs` times (default 200) with no value cache, so every node
// does its full work each time; phase 2 renders it `--runs`/2 more times through one bounded
// ValueCache while each camera's width cycles through ten values, so entries are stored,
// hit and evicted. Asserted, per graph:
//   - the output files are byte-identical to the first run's (phase 2: to the first run at the
//     same width);
//   - phase 1: peak RSS after the warm-up (the first tenth of the runs) stays within 5 % of
//     the peak during it;
//   - phase 2: the heap in use (mallinfo2) after the warm-up (the first cycle of widths, while
//     the cache fills) stays within 5 % of its peak during it: no leak. RSS is printed, not
//     bounded: frames of ten sizes through an evicting cache fragment the heap, which the
//     CLI's keepFreedMemory() never trims, so RSS creeps up (about 9 % over 300 runs of
//     visibility_ab) while the bytes in use stay flat;
//   - the cache never holds more than its bound.
// Prints a table (graph, runs, RSS after warm-up, peak RSS, growth) and exits 1 on any
// failure.
#include "core/Error.h"
#include "core/Memory.h"
#include "core/engine/Engine.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace rf;

namespace {

/// Resident set size of this process now, in bytes (/proc/self/statm).
size_t rssBytes() {
    std::ifstream statm("/proc/self/statm");
    size_t pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * size_t(::sysconf(_SC_PAGESIZE));
}

/// A hash of every file under `dir` except stats.json (it holds timings), by relative path.
std::string outputHash(const fs::path& dir) {
    std::vector<fs::path> files;
    for (auto& entry : fs::recursive_directory_iterator(dir))
        if (entry.is_regular_file() && entry.path().filename() != "stats.json")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::ostringstream text;
    for (auto& file : files) {
        std::ifstream in(file, std::ios::binary);
        std::ostringstream bytes;
        bytes << in.rdbuf();
        text << fs::relative(file, dir).generic_string() << " "
             << std::hash<std::string>{}(bytes.str()) << "\n";
    }
    return text.str();
}

struct Prepared {
    Graph graph;
    Plan plan;
};

Prepared prepare(const Registry& registry, const std::string& path,
                 const std::vector<std::string>& sets) {
    std::vector<Diagnostic> diagnostics;
    Prepared p{loadGraph(path, diagnostics), {}};
    for (auto& set : sets)
        applySet(p.graph, set, diagnostics);
    validateGraph(p.graph, registry, diagnostics);
    if (diagnostics.empty())
        p.plan = planGraph(p.graph, registry, {}, false, diagnostics);
    throwIfAny(diagnostics);
    return p;
}

double mib(size_t bytes) { return double(bytes) / double(1 << 20); }

} // namespace

int main(int argc, char** argv) {
    keepFreedMemory(); // as the CLI does: RSS is then the heap's high-water mark
    int runs = 200;
    size_t cacheBound = size_t(32) << 20;
    std::string only;
    for (int i = 1; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg == "--runs" && i + 1 < argc)
            runs = std::max(10, std::atoi(argv[++i]));
        else if (arg == "--only" && i + 1 < argc)
            only = argv[++i];
        else {
            std::cerr << "usage: rasterflow_soak [--runs N (>= 10, default 200)] [--only NAME]\n";
            return 2;
        }
    }
    const fs::path source = RF_SOURCE_DIR;
    fs::current_path(source);
    Registry registry;
    loadDefaultPlugins(registry, RF_BIN_DIR);
    const fs::path scratch = fs::temp_directory_path() /
                             ("rasterflow-soak-" + std::to_string(::getpid()));

    std::vector<fs::path> graphs;
    for (auto& entry : fs::directory_iterator(source / "graphs"))
        if (entry.path().extension() == ".json" &&
            (only.empty() || entry.path().stem() == only))
            graphs.push_back(entry.path());
    std::sort(graphs.begin(), graphs.end());

    int failures = 0;
    auto fail = [&](const std::string& graph, const std::string& what) {
        std::cerr << "FAIL " << graph << ": " << what << "\n";
        ++failures;
    };
    std::cout << "RSS in MiB: its peak during the warm-up (warm) and after it (peak); "
                 "\"in use\": the growth of the heap in use through the cache\n"
              << std::left << std::setw(40) << "graph" << std::right << std::setw(6) << "runs"
              << std::setw(10) << "warm" << std::setw(10) << "peak" << std::setw(8) << "growth"
              << std::setw(8) << "cached" << std::setw(10) << "warm" << std::setw(10) << "peak"
              << std::setw(8) << "growth" << std::setw(9) << "in use" << std::setw(9) << "cache"
              << "\n";
    size_t processPeak = 0;
    for (auto& path : graphs) {
        const std::string name = path.stem().string();
        const std::string file = "graphs/" + path.filename().string();
        try {
            Prepared base = prepare(registry, file, {});
            std::vector<std::string> cameras;
            for (auto& node : base.graph.nodes)
                if (node.type == "scene.camera")
                    cameras.push_back(node.id);

            // Phase 1: the first tenth of the runs is the warm-up.
            const int warmUp = std::max(1, runs / 10);
            size_t warmPeak = 0, peak = 0;
            std::string reference;
            for (int run = 0; run < runs; ++run) {
                const fs::path out = scratch / name;
                fs::remove_all(out);
                fs::create_directories(out);
                ExecOptions exec;
                exec.outputDir = out;
                executeGraph(base.graph, registry, base.plan, exec);
                const std::string hash = outputHash(out);
                if (run == 0)
                    reference = hash;
                else if (hash != reference) {
                    fail(name, "run " + std::to_string(run + 1) + " wrote other bytes than run 1");
                    break;
                }
                size_t& slot = run < warmUp ? warmPeak : peak;
                slot = std::max(slot, rssBytes());
            }
            peak = std::max(peak, warmPeak);

            // Phase 2: through one bounded cache, the camera widths cycling; the first cycle
            // (the cache filling up to its bound) is the warm-up.
            ValueCache cache(cacheBound);
            std::map<int, std::string> byWidth;
            size_t cachePeak = 0, warmPeak2 = 0, peak2 = 0, warmUsed2 = 0, used2 = 0;
            for (int run = 0; run < runs / 2; ++run) {
                const int width = 120 + 8 * (run % 10);
                std::vector<std::string> sets;
                for (auto& camera : cameras)
                    sets.push_back(camera + ".width=" + std::to_string(width));
                Prepared variant = prepare(registry, file, sets);
                const fs::path out = scratch / (name + "-cached");
                fs::remove_all(out);
                fs::create_directories(out);
                ExecOptions exec;
                exec.outputDir = out;
                exec.cache = &cache;
                executeGraph(variant.graph, registry, variant.plan, exec);
                const std::string hash = outputHash(out);
                auto [at, first] = byWidth.emplace(width, hash);
                if (!first && at->second != hash) {
                    fail(name, "cached run " + std::to_string(run + 1) + " at width " +
                                   std::to_string(width) + " wrote other bytes than before");
                    break;
                }
                cachePeak = std::max(cachePeak, cache.bytes());
                if (cache.bytes() > cacheBound) {
                    fail(name, "the cache holds " + std::to_string(cache.bytes()) +
                                   " bytes, over its bound of " + std::to_string(cacheBound));
                    break;
                }
                size_t& slot = run < 10 ? warmPeak2 : peak2;
                slot = std::max(slot, rssBytes());
                size_t& used = run < 10 ? warmUsed2 : used2;
                used = std::max(used, size_t(mallinfo2().uordblks));
            }
            peak2 = std::max(peak2, warmPeak2);
            used2 = std::max(used2, warmUsed2);
            const double growth = double(peak) / double(warmPeak) - 1.0;
            const double growth2 = double(peak2) / double(warmPeak2) - 1.0;
            const double usedGrowth2 = double(used2) / double(warmUsed2) - 1.0;
            std::cout << std::left << std::setw(40) << name << std::right << std::setw(6)
                      << runs << std::fixed << std::setprecision(1) << std::setw(10)
                      << mib(warmPeak) << std::setw(10) << mib(peak) << std::setw(7)
                      << growth * 100.0 << "%" << std::setw(8) << runs / 2 << std::setw(10)
                      << mib(warmPeak2) << std::setw(10) << mib(peak2) << std::setw(7)
                      << growth2 * 100.0 << "%" << std::setw(8) << usedGrowth2 * 100.0 << "%"
                      << std::setw(9) << mib(cachePeak) << "\n"
                      << std::flush;
            if (growth > 0.05)
                fail(name, "peak RSS grew by " + std::to_string(growth * 100.0) +
                               " % after the warm-up (the bound is 5 %)");
            if (usedGrowth2 > 0.05)
                fail(name, "through the cache, the heap in use grew by " +
                               std::to_string(usedGrowth2 * 100.0) +
                               " % after the warm-up (the bound is 5 %)");
            peak = std::max(peak, peak2);
            processPeak = std::max(processPeak, peak);
        } catch (const std::exception& e) {
            fail(name, e.what());
        }
    }
    std::error_code ec;
    fs::remove_all(scratch, ec);
    std::cout << "peak RSS of the process: " << std::fixed << std::setprecision(1)
              << mib(processPeak) << " MiB; " << (failures ? "FAILED" : "ok") << "\n";
    return failures ? 1 : 0;
}
