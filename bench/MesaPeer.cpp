// The Mesa peer benchmark: each scene of bench/scenes through RasterFlow's engine and through
// Mesa's fixed-function GL in OSMesa (llvmpipe with 1 and 2 threads, softpipe), interleaved in
// one run, as the table of RasterFlow's frame time over llvmpipe's; both pictures are saved and
// their coverage compared.
//
//   rasterflow_bench_mesa [--scenes DIR] [--out DIR] [--only NAME,...] [--seconds S] [--cpu N]
//   rasterflow_bench_mesa --peer GRAPH [--save DIR] [--seconds S]
//   rasterflow_bench_mesa --textures GRAPH [--size WxH] [--out DIR] [--seconds S]
//   rasterflow_bench_mesa --antialiasing GRAPH [--size WxH] [--out DIR] [--seconds S]
//
// The second form renders one scene with the GL driver its environment selects (Mesa reads
// GALLIUM_DRIVER and LP_NUM_THREADS when the first context is created), so the first form runs
// it as a child process per driver configuration. --cpu N: the CPU on which every one-thread
// run of either side runs alone (default: the first CPU the process may use).
#include "core/Memory.h"
#include "core/engine/Engine.h"
#include "core/io/ImageFile.h"
#include "core/io/Png.h"
#include "core/io/TextFile.h"

#include "GlPeer.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <dirent.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sched.h>
#include <set>
#include <sstream>
#include <string>
#include <sys/utsname.h>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

using namespace rf::glpeer;
using Clock = std::chrono::steady_clock;

/// CPU time of the whole process (every thread), in ms.
double processCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

// ---------------------------------------------------------------------------------------------
// One CPU for the one-thread runs
//
// The one-thread runs of both sides are pinned to the same CPU. Unpinned, the scheduler puts
// each run where it likes, and the two CPUs of a virtual machine need not be alike (on this
// machine one of them ran both renderers 30–45 % slower than the other), and llvmpipe with
// LP_NUM_THREADS=1 still has two threads (the application's, which transforms and bins, and
// one rasterizer thread) that overlap on two CPUs: up to 1.5 CPUs for a "one-thread" frame.

/// The CPUs the process was allowed at its start (the two-thread runs use them all).
cpu_set_t& startCpus() {
    static cpu_set_t mask = [] {
        cpu_set_t m;
        CPU_ZERO(&m);
        if (sched_getaffinity(0, sizeof m, &m) != 0)
            throw rf::RunError("cannot read the process's CPU affinity");
        return m;
    }();
    return mask;
}

/// The CPU of the one-thread runs: --cpu, or the first the process may use.
int& oneThreadCpu() {
    static int cpu = -1;
    return cpu;
}

int firstCpu(const cpu_set_t& mask) {
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &mask))
            return c;
    return 0;
}

/// Sets the affinity of every thread of this process (a thread pool's workers included; a
/// thread created later inherits its creator's; one that has ended meanwhile is skipped).
void setProcessCpus(const cpu_set_t& mask) {
    DIR* tasks = opendir("/proc/self/task");
    if (!tasks)
        throw rf::RunError("cannot list /proc/self/task to set the CPU affinity");
    while (dirent* e = readdir(tasks)) {
        const int tid = std::atoi(e->d_name);
        if (tid > 0 && sched_setaffinity(tid, sizeof mask, &mask) != 0 && errno != ESRCH) {
            closedir(tasks);
            throw rf::RunError("cannot set the CPU affinity of thread " + std::to_string(tid));
        }
    }
    closedir(tasks);
}

/// While alive, with threads == 1, every thread of the process runs on oneThreadCpu().
class OneCpu {
public:
    explicit OneCpu(int threads) : pinned_(threads == 1) {
        if (!pinned_)
            return;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(oneThreadCpu(), &one);
        setProcessCpus(one);
    }
    ~OneCpu() {
        if (!pinned_)
            return;
        try {
            setProcessCpus(startCpus());
        } catch (const std::exception& e) {
            std::cerr << "warning: " << e.what() << "; the runs after this one stay pinned\n";
        }
    }
    OneCpu(const OneCpu&) = delete;
    OneCpu& operator=(const OneCpu&) = delete;

private:
    bool pinned_;
};

/// What a child peer is given on its command line so that it pins itself (before its GL
/// context makes llvmpipe's threads) as the one-thread RasterFlow run is pinned.
std::string cpuOption(int threads) {
    return threads == 1 ? " --cpu " + std::to_string(oneThreadCpu()) : "";
}

/// Frames (or repeats) to time: enough to fill `seconds` at `msEach`, within [minimum, 40].
int countFor(double seconds, double msEach, int minimum) {
    const double n = seconds * 1000.0 / std::max(msEach, 1e-3);
    return std::clamp(int(n), minimum, 40);
}

rf::Registry& registry() {
    static rf::Registry r = [] {
        rf::Registry reg;
        rf::loadPlugin(reg, RF_BIN_DIR "/rfplugin_nodes.so");
        rf::loadPlugin(reg, RF_BIN_DIR "/rfplugin_bench.so");
        return reg;
    }();
    return r;
}

rf::Graph loadScene(const fs::path& file) {
    std::vector<rf::Diagnostic> diagnostics;
    rf::Graph graph = rf::loadGraph(file.string(), diagnostics);
    rf::validateGraph(graph, registry(), diagnostics);
    rf::throwIfAny(diagnostics);
    return graph;
}

/// Nodes that build the scene rather than render it: sources, and whatever still produces
/// object-space geometry (the soup's shrink). Their time is not the pipeline's.
bool isSceneBuilding(const rf::GraphNode& node) {
    const rf::NodeDecl& decl = declOf(registry(), node);
    if (decl.inputs.empty())
        return true;
    for (auto& out : decl.outputs)
        if (out.type.space == rf::Space::Object)
            return true;
    return false;
}

// ---------------------------------------------------------------------------------------------
// The GL side

/// The GL framebuffer as RasterFlow writes images: row 0 at the top, opaque; and its coverage
/// (white where a triangle was drawn, from the alpha GL wrote).
void saveGlImages(const OsMesa& gl, const fs::path& colorFile, const fs::path& coverageFile) {
    rf::Image color, coverage;
    color.width = coverage.width = gl.width();
    color.height = coverage.height = gl.height();
    color.rgba.resize(gl.pixels().size());
    coverage.rgba.resize(gl.pixels().size());
    for (int y = 0; y < gl.height(); ++y) {
        const uint8_t* src =
            gl.pixels().data() + size_t(gl.height() - 1 - y) * size_t(gl.width()) * 4;
        uint8_t* dst = color.rgba.data() + size_t(y) * size_t(gl.width()) * 4;
        uint8_t* cov = coverage.rgba.data() + size_t(y) * size_t(gl.width()) * 4;
        for (int x = 0; x < gl.width(); ++x) {
            for (int c = 0; c < 3; ++c)
                dst[4 * x + c] = src[4 * x + c];
            dst[4 * x + 3] = 255;
            const uint8_t drawn = src[4 * x + 3] > 127 ? 255 : 0;
            cov[4 * x] = cov[4 * x + 1] = cov[4 * x + 2] = drawn;
            cov[4 * x + 3] = 255;
        }
    }
    rf::writePng(colorFile, color);
    rf::writePng(coverageFile, coverage);
}

/// --peer: renders one scene with the driver the environment selects and prints
/// "peer MEDIAN_MS MIN_MS FRAMES" and the renderer on stdout.
int runPeer(const fs::path& graphFile, const fs::path& saveDir, double seconds) {
    const rf::Graph graph = loadScene(graphFile);
    const PeerScene scene = peerScene(registry(), graph);
    OsMesa gl(scene.camera.width, scene.camera.height);
    GLint depthBits = 0;
    glGetIntegerv(GL_DEPTH_BITS, &depthBits);
    const GLsizei indexCount = setUpGl(scene);

    // Warm-up: the first frames compile the fixed-function shaders and touch every page.
    double estimate = 0;
    for (int i = 0; i < 2; ++i)
        estimate = glFrame(indexCount);
    glCheck("drawing");
    if (!saveDir.empty()) {
        fs::create_directories(saveDir);
        saveGlImages(gl, saveDir / (graph.name + "-mesa.png"),
                     saveDir / (graph.name + "-mesa-coverage.png"));
    }
    const int frames = countFor(seconds, estimate, 3);
    std::vector<double> ms;
    const double cpuStart = processCpuMs();
    for (int i = 0; i < frames; ++i)
        ms.push_back(glFrame(indexCount));
    const double cpuPerFrame = (processCpuMs() - cpuStart) / frames;
    glCheck("drawing");
    std::cout << "renderer " << reinterpret_cast<const char*>(glGetString(GL_RENDERER)) << "\n";
    std::cout << "version " << reinterpret_cast<const char*>(glGetString(GL_VERSION)) << "\n";
    std::cout << "depth_bits " << depthBits << "\n";
    std::cout << "cpu " << cpuPerFrame << "\n";
    std::cout << "peer " << rf::median(ms) << " " << *std::min_element(ms.begin(), ms.end()) << " "
              << frames << std::endl;
    return 0;
}

// ---------------------------------------------------------------------------------------------
// The driver: both sides per scene, interleaved

struct PeerTiming {
    double medianMs = 0;
    double minMs = 0;
    int frames = 0;
    double cpuMs = 0; ///< process CPU time per frame (all threads), mean
    std::string renderer;
    std::string version;
};

std::string shellQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

/// A child process's standard output, and its exit status in `status`.
std::string runChild(const std::string& cmd, int& status) {
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe)
        throw rf::RunError("cannot start the GL peer: " + cmd);
    std::string out;
    char buffer[4096];
    while (size_t n = fread(buffer, 1, sizeof buffer, pipe))
        out.append(buffer, n);
    status = pclose(pipe);
    return out;
}

/// Runs `--peer` in a child process with GALLIUM_DRIVER=driver (and LP_NUM_THREADS=threads).
PeerTiming timePeer(const fs::path& graphFile, const std::string& driver, int threads,
                    const fs::path& saveDir, double seconds) {
    std::string cmd = "GALLIUM_DRIVER=" + driver + " LP_NUM_THREADS=" + std::to_string(threads) +
                      " " + shellQuote(fs::read_symlink("/proc/self/exe").string()) + " --peer " +
                      shellQuote(graphFile.string()) + " --seconds " + std::to_string(seconds) +
                      cpuOption(threads);
    if (!saveDir.empty())
        cmd += " --save " + shellQuote(saveDir.string());
    int status = 0;
    const std::string out = runChild(cmd, status);
    PeerTiming t;
    std::istringstream lines(out);
    std::string line;
    bool found = false;
    while (std::getline(lines, line)) {
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "peer") {
            words >> t.medianMs >> t.minMs >> t.frames;
            found = bool(words);
        } else if (key == "cpu") {
            words >> t.cpuMs;
        } else if (key == "renderer" || key == "version") {
            std::string rest;
            std::getline(words >> std::ws, rest);
            (key == "renderer" ? t.renderer : t.version) = rest;
        }
    }
    if (status != 0 || !found)
        throw rf::RunError("the GL peer failed (" + driver + ", " + graphFile.string() + ")");
    if (t.renderer.find(driver) == std::string::npos)
        throw rf::RunError("asked Mesa for " + driver + ", got renderer \"" + t.renderer + "\"");
    return t;
}

struct StageTime {
    std::string id;
    std::string type;
    double ms = 0; ///< median
    double minMs = 0;
};

struct RfTiming {
    double stagesMs = 0;    ///< sum of the medians of the pipeline stages
    double stagesMinMs = 0; ///< sum of their minimums
    double cpuMs = 0;       ///< process CPU time per repeat (all threads), mean
    int repeat = 0;
    std::vector<StageTime> stages;
};

/// RasterFlow's side: each node of `graph` run `repeat` times in a row; the scene-building
/// nodes come from `sceneCache` (computed once), so only the stages from the model transform to
/// the framebuffer are run and summed. The graph as it is (its sink runs too, into `outputDir`,
/// and is neither timed nor counted in the CPU time: it runs last), or without its sink and
/// with `probes` on what the sink read, which then holds every framebuffer plane. A run of one
/// repeat goes first, untimed, as GL's warm-up frames do: the CPU time is a mean over every
/// repeat, and a node's first run in a process touches its arrays' pages for the first time
/// (the medians leave that run out anyway).
RfTiming timeRasterFlow(const rf::Graph& graph, const std::vector<std::string>& probes,
                        rf::ValueCache& sceneCache, int threads, int repeat,
                        const fs::path& outputDir) {
    rf::ExecOptions options;
    options.threads = threads;
    options.repeat = repeat;
    options.cache = &sceneCache;
    options.cacheable = isSceneBuilding; // the stages under test always run
    options.outputDir = outputDir;
    std::optional<double> cpuAtSink;
    options.progress = [&](size_t, size_t, const rf::GraphNode& node) {
        if (!cpuAtSink && registry().find(node.type)->sink)
            cpuAtSink = processCpuMs();
    };
    const OneCpu pin(threads);
    rf::ExecOptions warmUp = options;
    warmUp.repeat = 1;
    warmUp.progress = nullptr;
    execute(registry(), graph, probes, warmUp);
    const double cpuStart = processCpuMs();
    rf::RunResult run = execute(registry(), graph, probes, options);
    RfTiming t;
    t.cpuMs = (cpuAtSink.value_or(processCpuMs()) - cpuStart) / repeat;
    t.repeat = repeat;
    for (size_t i = 0; i < graph.nodes.size(); ++i) {
        const rf::NodeRun& node = run.nodes[i];
        if (!node.ran || node.cached || isSceneBuilding(graph.nodes[i]) ||
            registry().find(node.type)->sink)
            continue;
        t.stages.push_back({node.id, node.type, rf::median(node.ms),
                            *std::min_element(node.ms.begin(), node.ms.end())});
        t.stagesMs += t.stages.back().ms;
        t.stagesMinMs += t.stages.back().minMs;
    }
    return t;
}

struct SceneResult {
    std::string name;
    size_t triangles = 0;
    PeerTiming llvmpipe1, llvmpipe2, softpipe;
    RfTiming rf1, rf2;       ///< the graph as it runs (the planner's rules as in `run`)
    RfTiming rf1All, rf2All; ///< every framebuffer plane written (a probe reads the framebuffer)
    double coverageAgreement = 0; ///< % of pixels where both agree on drawn vs background
    size_t coverageDiffers = 0;   ///< pixels drawn by one side only
    size_t rfDrawn = 0, glDrawn = 0;
    double meanColorError = 0; ///< over pixels drawn in both, per channel in [0, 1]
};

/// Compares RasterFlow's framebuffer with the GL coverage and colour images.
void compareImages(const rf::Framebuffer& fb, const fs::path& glColor, const fs::path& glCoverage,
                   SceneResult& result) {
    const rf::Image color = rf::readPng(glColor), coverage = rf::readPng(glCoverage);
    if (coverage.width != fb.width || coverage.height != fb.height)
        throw rf::RunError("the GL image is " + std::to_string(coverage.width) + "×" +
                           std::to_string(coverage.height) + ", RasterFlow's " +
                           std::to_string(fb.width) + "×" + std::to_string(fb.height));
    size_t agree = 0, both = 0;
    double colorError = 0;
    for (size_t i = 0; i < fb.primId.size(); ++i) {
        const bool rfDrawn = fb.primId[i] >= 0;
        const bool glDrawn = coverage.rgba[4 * i] > 127;
        agree += rfDrawn == glDrawn;
        result.rfDrawn += rfDrawn;
        result.glDrawn += glDrawn;
        if (rfDrawn && glDrawn) {
            ++both;
            for (int c = 0; c < 3; ++c)
                colorError +=
                    std::abs(double(fb.color[i][c]) - color.rgba[4 * i + size_t(c)] / 255.0);
        }
    }
    result.coverageAgreement = 100.0 * double(agree) / double(fb.primId.size());
    result.coverageDiffers = fb.primId.size() - agree;
    result.meanColorError = both ? colorError / (3.0 * double(both)) : 0.0;
}

std::string fixed(double v, int digits = 2) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

std::string stageLine(const RfTiming& t) {
    std::string s;
    for (auto& stage : t.stages)
        s += (s.empty() ? "" : ", ") + stage.id + " " + fixed(stage.ms);
    return s;
}

SceneResult benchScene(const fs::path& file, const fs::path& outDir, double seconds) {
    SceneResult result;
    const rf::Graph graph = loadScene(file);
    result.name = graph.name;
    std::cerr << "== " << graph.name << "\n";

    // Once, with the sink: RasterFlow's picture, the scene's data, and a first estimate.
    const fs::path rfOut = outDir / graph.name;
    fs::create_directories(rfOut);
    // The scene-building nodes' outputs go to the cache, so the timed runs do not rebuild them.
    rf::ValueCache sceneCache;
    rf::ExecOptions once;
    once.outputDir = rfOut;
    once.cache = &sceneCache;
    once.cacheable = isSceneBuilding;
    // The coverage below reads the primitive ids of what reaches the sink.
    std::set<int> sinkFeeders;
    for (const rf::GraphLink& link : graph.links)
        if (registry().find(graph.nodes[size_t(graph.findNode(link.to.node))].type)->sink)
            sinkFeeders.insert(graph.findNode(link.from.node));
    once.readByCaller = [&sinkFeeders](int node) { return sinkFeeders.count(node) > 0; };
    const rf::RunResult first = execute(registry(), graph, {}, once);
    std::vector<std::string> probes;
    const rf::Graph timed = withoutSinks(registry(), graph, probes);
    auto fb = std::dynamic_pointer_cast<const rf::Framebuffer>(first.values.at(probes.at(0)));
    if (!fb)
        throw rf::InputError(graph.file + ": the sink does not read a framebuffer");
    const rf::GraphNode& lighting = nodeOfType(graph, "shade.lighting");
    auto world = std::dynamic_pointer_cast<const rf::Mesh>(
        first.values.at(linkedOutput(graph, lighting.id, "mesh")));
    result.triangles = world ? world->triangleCount() : 0;

    double firstStagesMs = 0;
    for (const rf::NodeRun& run : first.nodes)
        if (run.ran && !isSceneBuilding(graph.nodes[size_t(graph.findNode(run.id))]) &&
            !registry().find(run.type)->sink)
            firstStagesMs += rf::median(run.ms);
    const int repeat = countFor(seconds, firstStagesMs, 3);

    std::cerr << "  mesa llvmpipe, 1 thread\n";
    result.llvmpipe1 = timePeer(file, "llvmpipe", 1, outDir, seconds);
    compareImages(*fb, outDir / (graph.name + "-mesa.png"),
                  outDir / (graph.name + "-mesa-coverage.png"), result);
    const fs::path scratch = rfOut / "timed";
    std::cerr << "  rasterflow, 1 thread\n";
    result.rf1 = timeRasterFlow(graph, {}, sceneCache, 1, repeat, scratch);
    std::cerr << "  rasterflow, 1 thread, every plane\n";
    result.rf1All = timeRasterFlow(timed, probes, sceneCache, 1, repeat, scratch);
    std::cerr << "  mesa llvmpipe, 2 threads\n";
    result.llvmpipe2 = timePeer(file, "llvmpipe", 2, {}, seconds);
    std::cerr << "  rasterflow, 2 threads\n";
    result.rf2 = timeRasterFlow(graph, {}, sceneCache, 2, repeat, scratch);
    std::cerr << "  rasterflow, 2 threads, every plane\n";
    result.rf2All = timeRasterFlow(timed, probes, sceneCache, 2, repeat, scratch);
    fs::remove_all(scratch);
    std::cerr << "  mesa softpipe\n";
    result.softpipe = timePeer(file, "softpipe", 1, {}, seconds);

    std::cerr << "  llvmpipe-1 " << fixed(result.llvmpipe1.medianMs) << " ms (min "
              << fixed(result.llvmpipe1.minMs) << "), rf-1 " << fixed(result.rf1.stagesMs)
              << " ms (min " << fixed(result.rf1.stagesMinMs) << "; " << stageLine(result.rf1)
              << ")\n"
              << "  llvmpipe-2 " << fixed(result.llvmpipe2.medianMs) << " ms (min "
              << fixed(result.llvmpipe2.minMs) << "), rf-2 " << fixed(result.rf2.stagesMs)
              << " ms (min " << fixed(result.rf2.stagesMinMs) << "; " << stageLine(result.rf2)
              << ")\n"
              << "  softpipe " << fixed(result.softpipe.medianMs) << " ms; coverage agreement "
              << fixed(result.coverageAgreement, 3) << "% (" << result.coverageDiffers
              << " pixels differ; drawn: RasterFlow " << result.rfDrawn << ", GL " << result.glDrawn
              << "), mean colour error " << fixed(result.meanColorError, 4) << "\n";
    return result;
}

std::string machine() {
    utsname u{};
    uname(&u);
    std::string os = u.sysname;
    std::ifstream release("/etc/os-release");
    for (std::string line; std::getline(release, line);)
        if (line.rfind("PRETTY_NAME=", 0) == 0) {
            os = line.substr(12);
            os.erase(std::remove(os.begin(), os.end(), '"'), os.end());
        }
    return os + ", " + u.machine + ", " + std::to_string(std::thread::hardware_concurrency()) +
           " cores";
}

/// The 1-minute load average (other processes compete for the same cores).
std::string loadAverage() {
    std::ifstream f("/proc/loadavg");
    std::string one;
    f >> one;
    return one.empty() ? "?" : one;
}

std::string utcNow() {
    std::time_t now = std::time(nullptr);
    char text[64];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    return text;
}

double ratio(double rf, double peer) { return peer > 0 ? rf / peer : 0.0; }

/// One row of the ratio table, from medians or from minimums; RasterFlow as the graph runs or
/// with every plane.
std::string ratioRow(const SceneResult& r, bool minimum, bool everyPlane = false) {
    auto gl = [&](const PeerTiming& t) { return minimum ? t.minMs : t.medianMs; };
    auto rf = [&](const RfTiming& t) { return minimum ? t.stagesMinMs : t.stagesMs; };
    const RfTiming& rf1 = everyPlane ? r.rf1All : r.rf1;
    const RfTiming& rf2 = everyPlane ? r.rf2All : r.rf2;
    std::ostringstream row;
    row << "| " << r.name << " | " << r.triangles << " | " << fixed(gl(r.llvmpipe1)) << " | "
        << fixed(rf(rf1)) << " | " << fixed(ratio(rf(rf1), gl(r.llvmpipe1))) << " | "
        << fixed(gl(r.llvmpipe2)) << " | " << fixed(rf(rf2)) << " | "
        << fixed(ratio(rf(rf2), gl(r.llvmpipe2))) << " | " << fixed(gl(r.softpipe)) << " |";
    return row.str();
}

void writeResults(const std::vector<SceneResult>& results, const fs::path& outDir,
                  const std::string& loadBefore) {
    const std::string mesa = results.empty() ? "" : results.front().llvmpipe1.version;
    const std::string header =
        "| scene | triangles | llvmpipe 1T | RasterFlow 1T | ratio 1T | llvmpipe 2T | "
        "RasterFlow 2T | ratio 2T | softpipe |";
    std::ostringstream md;
    md << "Mesa peer benchmark, " << utcNow() << ", " << machine() << "; GL " << mesa
       << "; load average " << loadBefore << " before, " << loadAverage() << " after; "
       << "the one-thread runs of both sides (and softpipe) pinned to CPU " << oneThreadCpu()
       << ", the two-thread runs free on every CPU\n\n"
       << "Frame time in ms, median: RasterFlow = the stages from transform.model to the "
          "framebuffer of the graph as `rasterflow run` runs it (its sink writes the colour "
          "picture, so the z-buffer does not copy its depth, ids and overflow flags into the "
          "framebuffer), GL = glClear + glDrawElements + glFinish; ratio = RasterFlow / "
          "llvmpipe.\n\n"
       << header << " coverage agreement |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (auto& r : results)
        md << ratioRow(r, false) << " " << fixed(r.coverageAgreement, 3) << "% |\n";
    md << "\nThe same with minimums (less sensitive to other load on the machine):\n\n"
       << header << "\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (auto& r : results)
        md << ratioRow(r, true) << "\n";
    md << "\nRasterFlow with every framebuffer plane written (a probe on the framebuffer, as "
          "compare and a sort-last composite read it), medians:\n\n"
       << header << "\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (auto& r : results)
        md << ratioRow(r, false, true) << "\n";
    md << "\nCPU time per frame, 1 thread (the process's CPU clock, mean; other load on the "
          "machine does not stretch it):\n\n| scene | llvmpipe 1T | RasterFlow 1T | ratio 1T | "
          "softpipe |\n|---|---:|---:|---:|---:|\n";
    for (auto& r : results)
        md << "| " << r.name << " | " << fixed(r.llvmpipe1.cpuMs) << " | " << fixed(r.rf1.cpuMs)
           << " | " << fixed(ratio(r.rf1.cpuMs, r.llvmpipe1.cpuMs)) << " | "
           << fixed(r.softpipe.cpuMs) << " |\n";

    // Per stage: one column per node id, in pipeline order, "median / min".
    std::vector<std::string> ids;
    for (auto& r : results)
        for (auto& stage : r.rf1.stages)
            if (std::find(ids.begin(), ids.end(), stage.id) == ids.end())
                ids.push_back(stage.id);
    md << "\nRasterFlow per stage, ms (median / min):\n\n| scene | threads |";
    for (auto& id : ids)
        md << " " << id << " |";
    md << "\n|---|---:|";
    for (size_t i = 0; i < ids.size(); ++i)
        md << "---:|";
    md << "\n";
    std::ostringstream stages;
    stages << "scene,threads,node,type,median_ms,min_ms,repeats\n";
    for (auto& r : results)
        for (const RfTiming* t : {&r.rf1, &r.rf2}) {
            const int threads = t == &r.rf1 ? 1 : 2;
            md << "| " << r.name << " | " << threads << " |";
            for (auto& id : ids) {
                auto s = std::find_if(t->stages.begin(), t->stages.end(),
                                      [&](const StageTime& x) { return x.id == id; });
                md << " " << (s == t->stages.end() ? "–" : fixed(s->ms) + " / " + fixed(s->minMs))
                   << " |";
            }
            md << "\n";
            for (auto& s : t->stages)
                stages << r.name << "," << threads << "," << s.id << "," << s.type << "," << s.ms
                       << "," << s.minMs << "," << t->repeat << "\n";
        }

    std::ostringstream csv;
    csv << "scene,triangles,llvmpipe_1t_ms,rasterflow_1t_ms,ratio_1t,llvmpipe_2t_ms,"
           "rasterflow_2t_ms,ratio_2t,softpipe_ms,llvmpipe_1t_min_ms,rasterflow_1t_min_ms,"
           "llvmpipe_2t_min_ms,rasterflow_2t_min_ms,softpipe_min_ms,llvmpipe_frames,"
           "rasterflow_repeats,softpipe_frames,llvmpipe_1t_cpu_ms,rasterflow_1t_cpu_ms,"
           "llvmpipe_2t_cpu_ms,rasterflow_2t_cpu_ms,softpipe_cpu_ms,coverage_agreement_percent,"
           "coverage_differs_pixels,mean_color_error,rasterflow_every_plane_1t_ms,"
           "rasterflow_every_plane_2t_ms\n";
    for (auto& r : results)
        csv << r.name << "," << r.triangles << "," << r.llvmpipe1.medianMs << "," << r.rf1.stagesMs
            << "," << ratio(r.rf1.stagesMs, r.llvmpipe1.medianMs) << "," << r.llvmpipe2.medianMs
            << "," << r.rf2.stagesMs << "," << ratio(r.rf2.stagesMs, r.llvmpipe2.medianMs) << ","
            << r.softpipe.medianMs << "," << r.llvmpipe1.minMs << "," << r.rf1.stagesMinMs << ","
            << r.llvmpipe2.minMs << "," << r.rf2.stagesMinMs << "," << r.softpipe.minMs << ","
            << r.llvmpipe1.frames << "," << r.rf1.repeat << "," << r.softpipe.frames << ","
            << r.llvmpipe1.cpuMs << "," << r.rf1.cpuMs << "," << r.llvmpipe2.cpuMs << ","
            << r.rf2.cpuMs << "," << r.softpipe.cpuMs << "," << r.coverageAgreement << ","
            << r.coverageDiffers << "," << r.meanColorError << "," << r.rf1All.stagesMs << ","
            << r.rf2All.stagesMs << "\n";

    std::cout << "\n" << md.str();
    for (auto& [name, text] :
         {std::pair{"results.md", md.str()}, std::pair{"results.csv", csv.str()},
          std::pair{"stages.csv", stages.str()}}) {
        rf::writeFileChecked(outDir / name, text);
    }
    std::cout << "\nwritten: " << (outDir / "results.md").string() << ", results.csv, stages.csv,"
              << " and per scene RasterFlow's image (SCENE/image.png) and GL's (SCENE-mesa.png)\n";
}

// ---------------------------------------------------------------------------------------------
// Texture filters against llvmpipe's (--textures): the same textured scene, each filter on both
// sides, the error of each against RasterFlow's 8 × 8 supersampled nearest lookups

const std::vector<std::string> kFilters = {"nearest", "bilinear", "trilinear", "anisotropic"};

/// A scene.camera node at width × height (0: as written) and `supersample`; other nodes as they
/// are.
void setCamera(rf::GraphNode& node, int width, int height, int supersample) {
    if (node.type != "scene.camera")
        return;
    if (width > 0) {
        node.params["width"] = width;
        node.params["height"] = height;
    }
    node.params["supersample"] = supersample;
}

/// The graph at width × height (0: as written), with texture.filter and, optionally, the
/// camera's supersample set.
rf::Graph textureScene(const fs::path& file, int width, int height, const std::string& filter,
                       int supersample = 1) {
    rf::Graph graph = loadScene(file);
    for (rf::GraphNode& node : graph.nodes) {
        setCamera(node, width, height, supersample);
        if (node.type == "shade.texture")
            node.params["filter"] = filter;
    }
    return graph;
}

/// Mean |a − b| per channel of two RGBA8 images of one size, in [0, 1].
double meanByteError(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    if (a.size() != b.size() || a.empty())
        throw rf::RunError("images of different sizes");
    double sum = 0;
    for (size_t i = 0; i < a.size(); i += 4)
        for (int c = 0; c < 3; ++c)
            sum += std::abs(int(a[i + size_t(c)]) - int(b[i + size_t(c)]));
    return sum / (255.0 * 3.0 * double(a.size() / 4));
}

/// --texture-peer: the textured scene drawn by GL with `filter` (GL_REPLACE, no lighting, the
/// texture's mip chain built by GL_GENERATE_MIPMAP, repeat wrap); prints "peer MEDIAN MIN
/// FRAMES", "error E" against the reference PNG, and "renderer ...". Anisotropic is GL's
/// trilinear with GL_TEXTURE_MAX_ANISOTROPY_EXT at the graph's max_anisotropy; "unsupported"
/// when the extension is missing.
int runTexturePeer(const fs::path& graphFile, const std::string& filter, int width, int height,
                   const fs::path& reference, const fs::path& save, double seconds) {
    const rf::Graph graph = textureScene(graphFile, width, height, filter);
    const PeerScene scene = peerScene(registry(), graph);
    if (scene.texcoords.empty())
        throw rf::InputError(graph.file + ": the mesh has no texture coordinates");
    const rf::GraphNode& texture = nodeOfType(graph, "shade.texture");
    const rf::Json params = rf::effectiveParams(texture, declOf(registry(), texture));
    if (params["mode"] != "replace" || params["wrap"] != "repeat")
        throw rf::InputError(graph.file + ": the texture peer draws mode replace, wrap repeat");
    const fs::path imageFile = graph.dir / params["file"].get<std::string>();
    const rf::Image image = rf::readImage(imageFile);
    OsMesa gl(scene.camera.width, scene.camera.height);
    const GLsizei indexCount = setUpGl(scene);
    glDisable(GL_LIGHTING);
    glEnable(GL_TEXTURE_2D);
    GLuint name = 0;
    glGenTextures(1, &name);
    glBindTexture(GL_TEXTURE_2D, name);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
    // RasterFlow's row 0 is v = 1 (the top), GL's first row t = 0: rows bottom up.
    std::vector<uint8_t> rows(image.rgba.size());
    const size_t pitch = size_t(image.width) * 4;
    for (int y = 0; y < image.height; ++y)
        std::copy_n(image.rgba.data() + size_t(image.height - 1 - y) * pitch, pitch,
                    rows.data() + size_t(y) * pitch);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, rows.data());
    const bool mip = filter == "trilinear" || filter == "anisotropic";
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                    filter == "nearest" ? GL_NEAREST
                    : mip               ? GL_LINEAR_MIPMAP_LINEAR
                                        : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                    filter == "nearest" ? GL_NEAREST : GL_LINEAR);
    if (filter == "anisotropic") {
        const std::string extensions = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
        if (extensions.find("GL_EXT_texture_filter_anisotropic") == std::string::npos) {
            std::cout << "unsupported\n";
            return 0;
        }
        glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT,
                        GLfloat(params["max_anisotropy"].get<int64_t>()));
    }
    glCheck("setting up the texture");
    double estimate = 0;
    for (int i = 0; i < 2; ++i)
        estimate = glFrame(indexCount);
    const rf::Image ref = rf::readPng(reference);
    const std::vector<uint8_t> drawn = topDown(gl);
    std::vector<uint8_t> opaque = drawn;
    for (size_t i = 3; i < opaque.size(); i += 4)
        opaque[i] = 255;
    if (!save.empty()) {
        rf::Image out;
        out.width = gl.width();
        out.height = gl.height();
        out.rgba = opaque;
        rf::writePng(save, out);
    }
    const int frames = countFor(seconds, estimate, 5);
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i)
        ms.push_back(glFrame(indexCount));
    glCheck("drawing");
    std::cout << "renderer " << reinterpret_cast<const char*>(glGetString(GL_RENDERER)) << "\n";
    std::cout << "error " << meanByteError(opaque, ref.rgba) << "\n";
    std::cout << "peer " << rf::median(ms) << " " << *std::min_element(ms.begin(), ms.end()) << " "
              << frames << std::endl;
    return 0;
}

/// What a GL peer child printed: "unsupported", or its "samples", "error" and "peer" lines.
struct GlPeerResult {
    bool supported = true;
    int samples = 0;
    double ms = 0, error = 0;
};

/// Runs `args` (after the executable) under llvmpipe with `threads` threads and reads its lines.
GlPeerResult runGlPeerChild(const std::string& args, int threads, const char* what) {
    const std::string cmd = "GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=" + std::to_string(threads) +
                            " " + shellQuote(fs::read_symlink("/proc/self/exe").string()) + " " +
                            args + cpuOption(threads);
    int status = 0;
    const std::string out = runChild(cmd, status);
    GlPeerResult r;
    bool found = false;
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "unsupported") {
            r.supported = false;
            found = true;
        } else if (key == "samples") {
            words >> r.samples;
        } else if (key == "error") {
            words >> r.error;
        } else if (key == "peer") {
            double minMs = 0;
            int frames = 0;
            words >> r.ms >> minMs >> frames;
            found = bool(words);
        } else if (key == "renderer" && line.find("llvmpipe") == std::string::npos) {
            throw rf::RunError("asked Mesa for llvmpipe, got " + line);
        }
    }
    if (status != 0 || !found)
        throw rf::RunError(std::string("the GL ") + what + " peer failed: " + cmd);
    return r;
}

/// A peer child `mode` (--texture-peer, --aa-peer) on graphFile with `option` (its filter or
/// sample count), the size, the reference and the seconds to measure.
GlPeerResult timeGlPeer(const std::string& mode, const fs::path& graphFile,
                        const std::string& option, int threads, int width, int height,
                        const fs::path& reference, const fs::path& save, double seconds) {
    return runGlPeerChild(mode + " " + shellQuote(graphFile.string()) + " " + option + " --size " +
                              std::to_string(width) + "x" + std::to_string(height) +
                              " --reference " + shellQuote(reference.string()) + " --seconds " +
                              std::to_string(seconds) +
                              (save.empty() ? "" : " --save " + shellQuote(save.string())),
                          threads, mode.c_str() + 2);
}

/// Prints a side-by-side table under a line naming the scene, size, time, machine and load,
/// and writes it to `file`.
int printSideBySide(const fs::path& scene, int width, int height, const std::string& table,
                    const fs::path& file, const char* per) {
    std::cout << "\n"
              << scene.filename().string() << " at " << width << "×" << height << ", " << utcNow()
              << ", " << machine() << ", load average " << loadAverage()
              << "; one-thread runs pinned to CPU " << oneThreadCpu() << "\n\n"
              << table;
    rf::writeFileChecked(file, table);
    std::cout << "\nwritten: " << file.string() << ", reference.png and each side's image per "
              << per << "\n";
    return 0;
}

/// --textures: every filter through RasterFlow (1 and 2 threads) and llvmpipe (LP_NUM_THREADS
/// 1 and 2), interleaved; the error of each against RasterFlow's 8 × 8 samples per pixel of
/// nearest lookups (the pixel's box-filtered texture); a Markdown table on stdout.
int benchTextures(const fs::path& file, const fs::path& outDir, int width, int height,
                  double seconds) {
    fs::create_directories(outDir);
    // The reference, once.
    const rf::Graph refGraph = textureScene(file, width, height, "nearest", 8);
    std::vector<std::string> probes;
    const rf::Graph refTimed = withoutSinks(registry(), refGraph, probes);
    rf::ExecOptions once;
    once.outputDir = outDir;
    const rf::RunResult refRun = execute(registry(), refTimed, probes, once);
    auto refFb = std::dynamic_pointer_cast<const rf::Framebuffer>(refRun.values.at(probes.at(0)));
    const rf::Image refImage = rf::imageFromFramebuffer(*refFb, rf::FramebufferPlane::Color);
    const fs::path reference = outDir / "reference.png";
    rf::writePng(reference, refImage);
    std::ostringstream table;
    table << "| filter | RasterFlow error | llvmpipe error | RasterFlow 1T ms | llvmpipe 1T ms | "
             "ratio 1T | RasterFlow 2T ms | llvmpipe 2T ms | ratio 2T |\n"
          << "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const std::string& filter : kFilters) {
        std::cerr << "== " << filter << "\n";
        const rf::Graph graph = textureScene(file, width, height, filter);
        std::vector<std::string> p;
        const rf::Graph timed = withoutSinks(registry(), graph, p);
        rf::ValueCache cache;
        rf::ExecOptions first;
        first.outputDir = outDir;
        first.cache = &cache;
        first.cacheable = isSceneBuilding;
        const rf::RunResult run = execute(registry(), timed, p, first);
        auto fb = std::dynamic_pointer_cast<const rf::Framebuffer>(run.values.at(p.at(0)));
        const rf::Image image = rf::imageFromFramebuffer(*fb, rf::FramebufferPlane::Color);
        rf::writePng(outDir / ("rasterflow-" + filter + ".png"), image);
        const double rfError = meanByteError(image.rgba, refImage.rgba);
        double firstMs = 0;
        for (const rf::NodeRun& n : run.nodes)
            if (n.ran && !isSceneBuilding(timed.nodes[size_t(timed.findNode(n.id))]))
                firstMs += rf::median(n.ms);
        const int repeat = countFor(seconds, firstMs, 5);
        const GlPeerResult gl1 =
            timeGlPeer("--texture-peer", file, "--filter " + filter, 1, width, height, reference,
                       outDir / ("llvmpipe-" + filter + ".png"), seconds);
        const RfTiming rf1 = timeRasterFlow(timed, p, cache, 1, repeat, fs::temp_directory_path());
        const GlPeerResult gl2 = timeGlPeer("--texture-peer", file, "--filter " + filter, 2, width,
                                            height, reference, {}, seconds);
        const RfTiming rf2 = timeRasterFlow(timed, p, cache, 2, repeat, fs::temp_directory_path());
        const auto glCell = [](const GlPeerResult& r, double v) {
            return r.supported ? fixed(v, 2) : std::string("n/a");
        };
        table << "| " << filter << " | " << fixed(rfError, 5) << " | "
              << (gl1.supported ? fixed(gl1.error, 5) : "not offered") << " | "
              << fixed(rf1.stagesMs) << " | " << glCell(gl1, gl1.ms) << " | "
              << (gl1.supported ? fixed(ratio(rf1.stagesMs, gl1.ms)) : "") << " | "
              << fixed(rf2.stagesMs) << " | " << glCell(gl2, gl2.ms) << " | "
              << (gl2.supported ? fixed(ratio(rf2.stagesMs, gl2.ms)) : "") << " |\n";
    }
    return printSideBySide(file, width, height, table.str(), outDir / "textures.md", "filter");
}

// ---------------------------------------------------------------------------------------------
// Anti-aliasing against llvmpipe's multisampling (--antialiasing): the same lit triangles, each
// sample count on both sides, the error of each against RasterFlow's 8 × 8 supersampled box

/// A RasterFlow variant of the anti-aliasing scene: params set on the nodes of a type.
struct AaVariant {
    std::string name;
    int samplesPerAxis;
    bool multisample; ///< filter.resolve shading per_pixel (coverage per sample, one shading)
};

/// The anti-aliasing graph with the camera's supersample n, box resolve, and for multisampling
/// the G-buffer kept, the z-buffer's colour work off and the resolve shading per pixel. Throws
/// InputError when the graph cannot multisample (no resolve.mesh link or no such params).
rf::Graph aaScene(const fs::path& file, int width, int height, const AaVariant& v) {
    rf::Graph graph = loadScene(file);
    for (rf::GraphNode& node : graph.nodes) {
        setCamera(node, width, height, v.samplesPerAxis);
        if (node.type == "filter.resolve") {
            node.params["filter"] = "box";
            if (v.multisample)
                node.params["shading"] = "per_pixel";
        }
        if (node.type == "visibility.zbuffer" && v.multisample) {
            node.params["gbuffer"] = true;
            node.params["shade"] = false;
        }
    }
    std::vector<rf::Diagnostic> diagnostics;
    rf::validateGraph(graph, registry(), diagnostics);
    rf::throwIfAny(diagnostics);
    return graph;
}

/// --aa-peer: the lit triangles of the anti-aliasing graph (shade.lighting's output, world
/// space: each triangle in its face colour, or its vertices' colours) drawn by GL without
/// lighting, with `samples` samples per pixel (a multisample framebuffer object resolved into
/// OSMesa's buffer by glBlitFramebuffer; 0: straight into it, no multisampling). A frame is
/// clear + draw + blit + glFinish. Prints "samples S" (what GL gave), "error E" against the
/// reference PNG, "peer MEDIAN MIN FRAMES", or "unsupported" above GL_MAX_SAMPLES.
int runAaPeer(const fs::path& graphFile, int samples, int width, int height,
              const fs::path& reference, const fs::path& save, double seconds) {
    const rf::Graph full = aaScene(graphFile, width, height, {"", 1, false});
    std::vector<std::string> unused;
    const rf::Graph graph = withoutSinks(registry(), full, unused);
    const rf::GraphNode& lighting = nodeOfType(graph, "shade.lighting");
    const rf::GraphNode& visibility = nodeOfType(graph, "visibility.zbuffer");
    const std::string meshOut = lighting.id + ".mesh";
    const std::string cameraOut = linkedOutput(graph, lighting.id, "camera");
    rf::ExecOptions options;
    options.outputDir = fs::temp_directory_path();
    const rf::RunResult run = execute(registry(), graph, {meshOut, cameraOut}, options);
    auto mesh = std::dynamic_pointer_cast<const rf::Mesh>(run.values.at(meshOut));
    auto camera = std::dynamic_pointer_cast<const rf::Camera>(run.values.at(cameraOut));
    if (!mesh || !camera)
        throw rf::RunError(graph.file + ": no lit mesh and camera at \"" + lighting.id + "\"");
    const bool faceColors = mesh->faceColors.size() == mesh->triangleCount();
    if (!faceColors && mesh->colors.size() != mesh->vertexCount())
        throw rf::InputError(graph.file + ": the lit mesh has no colours");
    std::vector<float> positions, colors;
    for (size_t f = 0; f < mesh->triangleCount(); ++f)
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh->indices[3 * f + size_t(k)];
            const rf::Vec3 c = faceColors ? mesh->faceColors[f] : mesh->colors[v];
            for (int i = 0; i < 3; ++i) {
                positions.push_back(float(mesh->positions[v][i]));
                colors.push_back(float(std::clamp(c[i], 0.0, 1.0)));
            }
        }
    const rf::Json vis = rf::effectiveParams(visibility, declOf(registry(), visibility));
    const rf::Json& bg = vis["background"];
    const rf::Vec3 background(bg[0].get<double>(), bg[1].get<double>(), bg[2].get<double>());

    OsMesa gl(camera->width, camera->height);
    GLint maxSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    if (samples > maxSamples) {
        std::cout << "unsupported\n";
        return 0;
    }
    glViewport(0, 0, camera->width, camera->height);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(glm::value_ptr(camera->clipFromCamera));
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(glm::value_ptr(camera->cameraFromWorld));
    glDisable(GL_LIGHTING);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClearDepth(1.0);
    glClearColor(GLfloat(background.x), GLfloat(background.y), GLfloat(background.z), 0.0f);
    if (vis["cull_backfaces"].get<bool>()) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        glFrontFace(GL_CCW);
    }
    GLuint buffer = 0;
    glGenBuffers(1, &buffer);
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    const size_t bytes = positions.size() * sizeof(float);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(2 * bytes), nullptr, GL_STATIC_DRAW);
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), positions.data());
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(bytes), GLsizeiptr(bytes), colors.data());
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(3, GL_FLOAT, 0, reinterpret_cast<const void*>(bytes));
    const GLsizei count = GLsizei(positions.size() / 3);
    GLuint fbo = 0, renderbuffers[2] = {0, 0};
    GLint gotSamples = 0;
    if (samples > 0) {
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(2, renderbuffers);
        glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers[0]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, camera->width,
                                         camera->height);
        glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &gotSamples);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  renderbuffers[0]);
        glBindRenderbuffer(GL_RENDERBUFFER, renderbuffers[1]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24,
                                         camera->width, camera->height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  renderbuffers[1]);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            throw rf::RunError("the multisample framebuffer of " + std::to_string(samples) +
                               " samples is not complete");
        glEnable(GL_MULTISAMPLE);
    }
    glCheck("setting up the anti-aliasing peer");
    const int w = camera->width, h = camera->height;
    const auto frame = [&] {
        const auto start = Clock::now();
        if (fbo)
            glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDrawArrays(GL_TRIANGLES, 0, count);
        if (fbo) {
            glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
            glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        }
        glFinish();
        return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    };
    double estimate = 0;
    for (int i = 0; i < 2; ++i)
        estimate = frame();
    glCheck("drawing");
    std::vector<uint8_t> drawn = topDown(gl);
    for (size_t i = 3; i < drawn.size(); i += 4)
        drawn[i] = 255;
    if (!save.empty()) {
        rf::Image out;
        out.width = w;
        out.height = h;
        out.rgba = drawn;
        rf::writePng(save, out);
    }
    const int frames = countFor(seconds, estimate, 5);
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i)
        ms.push_back(frame());
    glCheck("drawing");
    const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    std::cout << "renderer " << renderer << "\n";
    std::cout << "samples " << gotSamples << "\n";
    std::cout << "error " << meanByteError(drawn, rf::readPng(reference).rgba) << "\n";
    std::cout << "peer " << rf::median(ms) << " " << *std::min_element(ms.begin(), ms.end()) << " "
              << frames << std::endl;
    return 0;
}

/// --antialiasing: per sample count (1, 4 and 16 per pixel), RasterFlow's supersampling and
/// multisampling of that count (1 and 2 threads) and llvmpipe's multisampling (LP_NUM_THREADS 1
/// and 2), interleaved; the error of each against RasterFlow's 8 × 8 supersampled box; a
/// Markdown table on stdout and in antialiasing.md.
int benchAntialiasing(const fs::path& file, const fs::path& outDir, int width, int height,
                      double seconds) {
    fs::create_directories(outDir);
    const auto render = [&](const rf::Graph& graph, rf::ValueCache* cache,
                            std::vector<std::string>& probes, rf::Graph& timed) {
        timed = withoutSinks(registry(), graph, probes);
        rf::ExecOptions once;
        once.outputDir = outDir;
        once.cache = cache;
        once.cacheable = isSceneBuilding;
        const rf::RunResult run = execute(registry(), timed, probes, once);
        auto fb = std::dynamic_pointer_cast<const rf::Framebuffer>(run.values.at(probes.at(0)));
        double firstMs = 0;
        for (const rf::NodeRun& n : run.nodes)
            if (n.ran && !isSceneBuilding(timed.nodes[size_t(timed.findNode(n.id))]))
                firstMs += rf::median(n.ms);
        return std::pair{rf::imageFromFramebuffer(*fb, rf::FramebufferPlane::Color), firstMs};
    };
    std::vector<std::string> refProbes;
    rf::Graph refTimed;
    const rf::Image refImage =
        render(aaScene(file, width, height, {"", 8, false}), nullptr, refProbes, refTimed).first;
    const fs::path reference = outDir / "reference.png";
    rf::writePng(reference, refImage);
    std::ostringstream table;
    table << "| samples per pixel | RasterFlow | RasterFlow error | RasterFlow 1T ms | "
             "RasterFlow 2T ms | llvmpipe | llvmpipe error | llvmpipe 1T ms | llvmpipe 2T ms | "
             "ratio 1T | ratio 2T |\n"
          << "|---:|---|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
    for (int n : {1, 2, 4}) {
        const int glSamples = n == 1 ? 0 : n * n;
        std::cerr << "== " << n * n << " samples per pixel\n";
        const std::string glName = glSamples ? "MSAA " + std::to_string(glSamples) : "no MSAA";
        const GlPeerResult gl1 = timeGlPeer(
            "--aa-peer", file, "--samples " + std::to_string(glSamples), 1, width, height,
            reference, outDir / ("llvmpipe-" + std::to_string(n * n) + ".png"), seconds);
        const GlPeerResult gl2 =
            timeGlPeer("--aa-peer", file, "--samples " + std::to_string(glSamples), 2, width,
                       height, reference, {}, seconds);
        std::vector<AaVariant> variants = {
            {n == 1 ? "one sample" : "SSAA " + std::to_string(n) + "×" + std::to_string(n), n,
             false}};
        if (n > 1)
            variants.push_back({"MSAA " + std::to_string(n) + "×" + std::to_string(n), n, true});
        for (const AaVariant& v : variants) {
            rf::Graph graph;
            try {
                graph = aaScene(file, width, height, v);
            } catch (const rf::InputError& e) {
                std::cerr << "note: " << v.name << " left out: " << e.what() << "\n";
                continue;
            }
            std::vector<std::string> probes;
            rf::Graph timed;
            rf::ValueCache cache;
            const auto [image, firstMs] = render(graph, &cache, probes, timed);
            rf::writePng(outDir / ("rasterflow-" + std::to_string(n * n) +
                                   (v.multisample ? "-msaa" : "-ssaa") + ".png"),
                         image);
            const double rfError = meanByteError(image.rgba, refImage.rgba);
            const int repeat = countFor(seconds, firstMs, 5);
            const RfTiming rf1 =
                timeRasterFlow(timed, probes, cache, 1, repeat, fs::temp_directory_path());
            const RfTiming rf2 =
                timeRasterFlow(timed, probes, cache, 2, repeat, fs::temp_directory_path());
            const std::string glSampleName =
                gl1.supported && glSamples && gl1.samples != glSamples
                    ? glName + " (GL gave " + std::to_string(gl1.samples) + ")"
                    : glName;
            table << "| " << n * n << " | " << v.name << " | " << fixed(rfError, 5) << " | "
                  << fixed(rf1.stagesMs) << " | " << fixed(rf2.stagesMs) << " | "
                  << (gl1.supported ? glSampleName : glName + ": not offered") << " | "
                  << (gl1.supported ? fixed(gl1.error, 5) : "") << " | "
                  << (gl1.supported ? fixed(gl1.ms) : "") << " | "
                  << (gl2.supported ? fixed(gl2.ms) : "") << " | "
                  << (gl1.supported ? fixed(ratio(rf1.stagesMs, gl1.ms)) : "") << " | "
                  << (gl2.supported ? fixed(ratio(rf2.stagesMs, gl2.ms)) : "") << " |\n";
        }
    }
    return printSideBySide(file, width, height, table.str(), outDir / "antialiasing.md",
                           "sample count");
}

int usage() {
    std::cerr << "usage: rasterflow_bench_mesa [--scenes DIR] [--out DIR] [--only NAME,...] "
                 "[--seconds S] [--cpu N]\n"
                 "       rasterflow_bench_mesa --peer GRAPH [--save DIR] [--seconds S]\n"
                 "       rasterflow_bench_mesa --textures GRAPH [--size WxH] [--out DIR] "
                 "[--seconds S]\n"
                 "       rasterflow_bench_mesa --antialiasing GRAPH [--size WxH] [--out DIR] "
                 "[--seconds S]\n";
    return 2;
}

} // namespace

int main(int argc, char** argv) {
    rf::keepFreedMemory();
    fs::path scenesDir = RF_SOURCE_DIR "/bench/scenes", outDir = "bench-mesa", peer, save;
    fs::path textures, texturePeer, reference, antialiasing, aaPeer;
    std::string filter = "trilinear";
    int width = 0, height = 0, samples = 0;
    std::set<std::string> only;
    double seconds = 2.0;
    int cpu = -1;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (i + 1 >= argc)
            return usage();
        const std::string value = argv[++i];
        if (arg == "--scenes")
            scenesDir = value;
        else if (arg == "--out")
            outDir = value;
        else if (arg == "--peer")
            peer = value;
        else if (arg == "--save")
            save = value;
        else if (arg == "--seconds")
            seconds = std::atof(value.c_str());
        else if (arg == "--textures")
            textures = value;
        else if (arg == "--texture-peer")
            texturePeer = value;
        else if (arg == "--filter")
            filter = value;
        else if (arg == "--antialiasing")
            antialiasing = value;
        else if (arg == "--aa-peer")
            aaPeer = value;
        else if (arg == "--samples") {
            samples = std::atoi(value.c_str());
            if (samples < 0 || samples > 64)
                return usage();
        } else if (arg == "--reference")
            reference = value;
        else if (arg == "--cpu") {
            char* end = nullptr;
            const long c = std::strtol(value.c_str(), &end, 10);
            if (end == value.c_str() || *end != '\0' || c < 0 || c >= CPU_SETSIZE)
                return usage();
            cpu = int(c);
        } else if (arg == "--size") {
            if (std::sscanf(value.c_str(), "%dx%d", &width, &height) != 2 || width < 1 ||
                height < 1 || width > 8192 || height > 8192)
                return usage();
        } else if (arg == "--only") {
            std::istringstream names(value);
            for (std::string n; std::getline(names, n, ',');)
                only.insert(n);
        } else
            return usage();
    }
    if (!(seconds > 0))
        return usage();
    try {
        if (cpu >= 0 && !CPU_ISSET(cpu, &startCpus())) {
            std::cerr << "error: --cpu " << cpu << ": the process may not run on that CPU\n";
            return 2;
        }
        oneThreadCpu() = cpu >= 0 ? cpu : firstCpu(startCpus());
        // A peer child given --cpu runs on that CPU alone (a one-thread run of its parent).
        std::optional<OneCpu> pinnedChild;
        if (cpu >= 0 && (!peer.empty() || !texturePeer.empty() || !aaPeer.empty()))
            pinnedChild.emplace(1);
        if (!peer.empty())
            return runPeer(peer, save, seconds);
        if (!texturePeer.empty())
            return runTexturePeer(texturePeer, filter, width, height, reference, save, seconds);
        if (!textures.empty())
            return benchTextures(textures, outDir, width, height, seconds);
        if (!aaPeer.empty())
            return runAaPeer(aaPeer, samples, width, height, reference, save, seconds);
        if (!antialiasing.empty())
            return benchAntialiasing(antialiasing, outDir, width, height, seconds);
        // The order of the table: by size within each kind.
        const std::vector<std::string> order = {"sphere5k", "sphere82k", "sphere1m", "grid131k",
                                                "soup100k"};
        std::vector<fs::path> files;
        for (auto& name : order)
            if (fs::exists(scenesDir / (name + ".json")) && (only.empty() || only.count(name)))
                files.push_back(scenesDir / (name + ".json"));
        for (auto& entry : fs::directory_iterator(scenesDir)) {
            const std::string name = entry.path().stem().string();
            if (entry.path().extension() == ".json" &&
                std::find(order.begin(), order.end(), name) == order.end() &&
                (only.empty() || only.count(name)))
                files.push_back(entry.path());
        }
        if (files.empty()) {
            std::cerr << "error: no scenes in " << scenesDir << "\n";
            return 2;
        }
        fs::create_directories(outDir);
        const std::string loadBefore = loadAverage();
        std::vector<SceneResult> results;
        for (auto& file : files)
            results.push_back(benchScene(file, outDir, seconds));
        writeResults(results, outDir, loadBefore);
        return 0;
    } catch (const rf::InputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    }
}
