// `mpirun -np K rasterflow run`: for K = 1 … 4 every file a run writes (images, the exact depth
// and id planes of sink.image's raw output, probes) is byte-identical to the single-process
// run's, for graphs with odd face counts, ties, clipping, ray casting and stages that run on
// rank 0 alone; stats.json's per-rank traffic matches the binary-swap cost model; a failing
// rank stops every rank and leaves no output; an error before running is printed once.
// `mpirun -np K rasterflow compare`: for K = 1 … 4 compare.csv and compare.json hold what the
// single-process compare's hold but the times, and every image is byte-identical.
#include "tests/Requires.h"
#include "tests/TempDirTest.h"
#include "tests/cli/RunProcess.h"

#include "core/engine/Json.h"
#include "core/raster/Composite.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace rf {
namespace {

namespace fs = std::filesystem;

bool mpiBuilt() { return RF_WITH_MPI != 0 && fs::exists(RF_MPIEXEC); }

// The leak suppressions of OpenMPI's own allocations under LeakSanitizer, passed to every rank:
// OpenMPI's components stay loaded to the end (no dlclose at MPI_Finalize) and malloc stacks
// are unwound in full, so LeakSanitizer can tell their allocations by library.
std::vector<std::string> mpiOptions() {
    return {"-x",
            "LSAN_OPTIONS=suppressions=" + std::string(RF_SOURCE_DIR) +
                "/tests/cli/mpi-lsan.supp:print_suppressions=0:fast_unwind_on_malloc=0",
            "-x", "OMPI_MCA_mca_base_component_disable_dlclose=1"};
}

// mpirun -np K with the options a test machine needs: more ranks than cores, root in CI
// containers, and the leak suppressions of OpenMPI's own allocations under LeakSanitizer.
test::ProcessResult mpirun(int ranks, const std::vector<std::string>& args) {
    std::vector<std::string> all{"--oversubscribe", "-np", std::to_string(ranks)};
    if (::geteuid() == 0)
        all.push_back("--allow-run-as-root");
    for (const auto& option : mpiOptions())
        all.push_back(option);
    all.push_back(test::rasterflowExe());
    all.insert(all.end(), args.begin(), args.end());
    return test::runProcess(RF_MPIEXEC, all, RF_SOURCE_DIR, 300);
}

// Every file under `dir` but stats.json and report.html, by relative path, with its bytes.
std::map<std::string, std::string> outputFiles(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (auto& entry : fs::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file())
            continue;
        const std::string rel = fs::relative(entry.path(), dir).string();
        if (rel == "stats.json" || rel == "report.html")
            continue;
        files[rel] = test::readText(entry.path());
    }
    return files;
}

struct MpiCase {
    std::string name;
    std::string graph;
    std::vector<std::string> args;
    bool sharesAtSource = false; ///< the source makes each rank's share alone
};
void PrintTo(const MpiCase& c, std::ostream* os) { *os << c.name; }

// --set SINK.raw=true for each sink.image that shows a framebuffer, --probe for each
// visibility node: the exact depth and id planes and the probes' images join the comparison.
std::vector<std::string> planeArgs(const std::string& graphFile) {
    std::vector<std::string> args;
    const Json graph = Json::parse(test::readText(fs::path(RF_SOURCE_DIR) / graphFile));
    std::map<std::string, std::string> typeOf;
    for (auto& [id, node] : graph["nodes"].items())
        typeOf[id] = node["type"].get<std::string>();
    for (auto& link : graph["links"]) {
        const std::string from = link[0].get<std::string>(), to = link[1].get<std::string>();
        const std::string src = from.substr(0, from.find('.')), dst = to.substr(0, to.find('.'));
        if (typeOf[dst] == "sink.image" && typeOf[src].rfind("visibility.", 0) == 0)
            args.insert(args.end(), {"--set", dst + ".raw=true"});
    }
    for (auto& [id, type] : typeOf)
        if (type.rfind("visibility.", 0) == 0)
            args.insert(args.end(), {"--probe", id + ".framebuffer"});
    return args;
}

class MpiRunTest : public test::TempDirTest, public ::testing::WithParamInterface<MpiCase> {};

TEST_P(MpiRunTest, EveryRankCountWritesTheBytesOfOneProcess) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun: install libopenmpi-dev and "
                           "openmpi-bin (scripts/install-deps.sh) and reconfigure");
    const MpiCase& c = GetParam();
    std::vector<std::string> args{"run", c.graph, "-q"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const std::vector<std::string> planes = planeArgs(c.graph);
    args.insert(args.end(), planes.begin(), planes.end());
    std::vector<std::string> single = args;
    single.insert(single.end(), {"-o", tmp("single")});
    const test::ProcessResult one = test::runProcess(test::rasterflowExe(), single, RF_SOURCE_DIR,
                                                     300);
    ASSERT_EQ(one.exitCode, 0) << test::describe(one);
    const auto reference = outputFiles(tmp("single"));
    ASSERT_FALSE(reference.empty());
    for (int ranks = 1; ranks <= 4; ++ranks) {
        std::vector<std::string> distributed = args;
        const std::string dir = tmp("np" + std::to_string(ranks));
        distributed.insert(distributed.end(), {"-o", dir});
        const test::ProcessResult r = mpirun(ranks, distributed);
        ASSERT_EQ(r.exitCode, 0) << ranks << " ranks: " << test::describe(r);
        const auto files = outputFiles(dir);
        std::vector<std::string> names, expected;
        for (auto& [name, bytes] : files)
            names.push_back(name);
        for (auto& [name, bytes] : reference)
            expected.push_back(name);
        EXPECT_EQ(names, expected) << ranks << " ranks";
        for (auto& [name, bytes] : reference)
            if (files.count(name)) {
                EXPECT_TRUE(files.at(name) == bytes)
                    << ranks << " ranks: " << name << " differs from the single-process run";
            }
        const Json stats = Json::parse(test::readText(fs::path(dir) / "stats.json"));
        ASSERT_TRUE(stats.contains("mpi"));
        EXPECT_EQ(stats["mpi"]["ranks"], ranks);
        EXPECT_EQ(stats["mpi"]["per_rank"].size(), size_t(ranks));
        if (c.sharesAtSource && ranks > 1) {
            // Rank 0's source made its share alone and reports the whole mesh's counters.
            const Json& mesh = stats["nodes"]["mesh"]["counters"];
            const Json whole = Json::parse(test::readText(fs::path(tmp("single")) / "stats.json"));
            EXPECT_TRUE(mesh.contains("share_triangles")) << ranks << " ranks";
            EXPECT_EQ(mesh["triangles"], whole["nodes"]["mesh"]["counters"]["triangles"]);
            EXPECT_EQ(mesh["vertices"], whole["nodes"]["mesh"]["counters"]["vertices"]);
            double triangles = 0;
            for (const Json& rank : stats["mpi"]["per_rank"])
                triangles += rank["triangles"].get<double>();
            EXPECT_EQ(triangles, mesh["triangles"].get<double>()) << ranks << " ranks";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Graphs, MpiRunTest,
    ::testing::Values(
        // 97 × 47 × 2 = 9118 triangles: not a multiple of 3 or 4.
        MpiCase{"TorusOddFaceCount", "graphs/default.json", {"--set", "mesh.segments=[97,47]"}},
        MpiCase{"TorusRaycast",
                "graphs/default.json",
                {"--set", "mesh.segments=[97,47]", "--swap", "visibility=visibility.raycast"}},
        MpiCase{"TorusLequalUnorm16",
                "graphs/default.json",
                {"--set", "visibility.compare=lequal", "--set", "visibility.depth_format=unorm16",
                 "--threads", "2"}},
        MpiCase{"LectureDecimalDepthTies", "graphs/depth_decimal.json", {}},
        MpiCase{"ZFightUnorm16", "tests/cli/graphs/zfight.json", {}},
        MpiCase{"FourVisibilityMethods", "graphs/visibility_ab.json", {}},
        MpiCase{"NearPlaneClipping", "graphs/clip_near_plane.json", {}},
        MpiCase{"Instancing", "graphs/instancing.json", {}},
        MpiCase{"PolygonOffset", "graphs/polygon_offset.json", {}},
        MpiCase{"ResolveAfterComposite", "graphs/tradeoff_antialiasing.json", {}},
        MpiCase{"GBufferOnRankZero", "graphs/tradeoff_texture_filter.json", {}},
        // Shares made at the source: 2 × 37² = 2738 faces, not a multiple of 3 or 4.
        MpiCase{"GridSharesAtTheSource",
                "bench/scenes/grid131k.json",
                {"--set", "mesh.n=37", "--set", "camera.width=320", "--set", "camera.height=180",
                 "--set", "normals.weighting=angle"},
                true},
        MpiCase{"SoupSharesAtTheSource", "tests/cli/graphs/share_soup.json", {}, true},
        // A mesh file read whole, each rank keeping its share and halo: 7680 faces.
        MpiCase{"FileSharesAtTheSource",
                "graphs/default.json",
                {"--set", "mesh.shape=file", "--set", "mesh.path=meshes/knot.obj", "--set",
                 "normals.orient=false", "--set", "model.pivot=[140,-35,60]", "--set",
                 "model.scale=[0.03,0.03,0.03]", "--set", "model.translate=[-140,35,-60]"},
                true},
        // Every piece covers every pixel; none covers any; the last piece covers none (4 ranks)
        // or one triangle (3 ranks) beside pieces that cover all: what travels is the covered
        // pixels only.
        MpiCase{"EveryPieceCoversAll", "tests/cli/graphs/layers.json", {}},
        MpiCase{"NoPieceCoversAny",
                "tests/cli/graphs/layers.json",
                {"--set", "camera.target=[0,0,20]"}},
        MpiCase{"LastPieceCoversNone",
                "tests/cli/graphs/layers.json",
                {"--set", "layer3_model.translate=[0,0,20]"}}),
    [](const auto& test) { return test.param.name; });

class MpiStatsTest : public test::TempDirTest {};

// Bytes sent and received per rank when each piece covers every pixel (`covers[r]`) or none,
// from the schedule alone: a message over n pixels is the coverage mask, 8·⌈n/64⌉ bytes, and
// bpp bytes for each pixel its sender covers (its own piece or any merged into it).
void uniformCoverageBytes(const std::vector<bool>& covers, size_t pixels, double bpp,
                          std::vector<double>& sent, std::vector<double>& received) {
    const int ranks = int(covers.size());
    sent.assign(covers.size(), 0.0);
    received.assign(covers.size(), 0.0);
    std::vector<bool> now = covers;
    auto message = [&](int from, int to, size_t n) {
        const double bytes = double((n + 63) / 64 * 8) + (now[size_t(from)] ? double(n) * bpp : 0);
        sent[size_t(from)] += bytes;
        received[size_t(to)] += bytes;
    };
    std::vector<CompositePlan> plans;
    for (int r = 0; r < ranks; ++r)
        plans.push_back(compositePlan(ranks, r, pixels));
    for (int r = 0; r < ranks; ++r)
        if (const int from = plans[size_t(r)].foldFrom; from >= 0) {
            message(from, r, pixels);
            now[size_t(r)] = now[size_t(r)] || now[size_t(from)];
        }
    for (size_t k = 0; k < plans[0].rounds.size(); ++k) {
        std::vector<bool> next = now;
        for (int r = 0; r < ranks; ++r)
            if (k < plans[size_t(r)].rounds.size()) {
                const CompositeStep& s = plans[size_t(r)].rounds[k];
                message(r, s.partner, s.sendEnd - s.sendBegin);
                next[size_t(r)] = now[size_t(r)] || now[size_t(s.partner)];
            }
        now = next;
    }
    for (int r = 1; r < ranks; ++r)
        if (plans[size_t(r)].foldTo < 0)
            message(r, 0, plans[size_t(r)].finalEnd - plans[size_t(r)].finalBegin);
}

// Only covered pixels travel. Where the pieces cover every pixel or none the bytes of each rank
// are known exactly: with every pixel covered, the dense model of a binary swap over P = 2^k
// ranks ((1 − 1/P) of the image in the rounds, each rank's 1/P in the gather, the folded pieces
// whole) plus the masks; with none, the masks alone. On the torus, which covers part of the
// screen, each rank sends less than the dense model, and all ranks together send what they
// receive.
TEST_F(MpiStatsTest, TrafficFollowsTheCostModel) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    struct Case {
        std::string name;
        std::vector<std::string> args;
        std::function<bool(int ranks, int rank)> covers;
    };
    const std::vector<Case> cases{
        {"every piece covers all", {}, [](int, int) { return true; }},
        {"no piece covers any",
         {"--set", "camera.target=[0,0,20]"},
         [](int, int) { return false; }},
        // Layer 3 (faces 6 and 7) behind the eye: with 4 ranks the last piece covers nothing.
        {"the last piece covers none",
         {"--set", "layer3_model.translate=[0,0,20]"},
         [](int ranks, int rank) { return !(ranks == 4 && rank == 3); }}};
    for (const Case& c : cases)
        for (int ranks : {2, 3, 4}) {
            if (c.name == "the last piece covers none" && ranks != 4)
                continue;
            const std::string dir = tmp("layers" + std::to_string(ranks));
            std::vector<std::string> args{"run", "tests/cli/graphs/layers.json", "-q", "-o", dir};
            args.insert(args.end(), c.args.begin(), c.args.end());
            const test::ProcessResult r = mpirun(ranks, args);
            ASSERT_EQ(r.exitCode, 0) << test::describe(r);
            const Json mpi = Json::parse(test::readText(fs::path(dir) / "stats.json"))["mpi"];
            ASSERT_EQ(mpi["composites"].size(), 1u);
            const size_t pixels = mpi["composites"][0]["pixels"].get<size_t>();
            const double bpp = mpi["composites"][0]["bytes_per_pixel"].get<double>();
            EXPECT_EQ(pixels, 81u * 61u);
            EXPECT_EQ(bpp, 25.0);
            std::vector<bool> covers;
            for (int rank = 0; rank < ranks; ++rank)
                covers.push_back(c.covers(ranks, rank));
            std::vector<double> sent, received;
            uniformCoverageBytes(covers, pixels, bpp, sent, received);
            for (auto& rank : mpi["per_rank"]) {
                const int id = rank["rank"].get<int>();
                EXPECT_EQ(rank["bytes_sent"].get<double>(), sent[size_t(id)])
                    << c.name << ", " << ranks << " ranks, rank " << id;
                EXPECT_EQ(rank["bytes_received"].get<double>(), received[size_t(id)])
                    << c.name << ", " << ranks << " ranks, rank " << id;
            }
        }
    for (int ranks : {2, 3, 4}) {
        const std::string dir = tmp("np" + std::to_string(ranks));
        const test::ProcessResult r =
            mpirun(ranks, {"run", "graphs/default.json", "-q", "-o", dir});
        ASSERT_EQ(r.exitCode, 0) << test::describe(r);
        const Json mpi = Json::parse(test::readText(fs::path(dir) / "stats.json"))["mpi"];
        ASSERT_EQ(mpi["composites"].size(), 1u);
        const double pixels = mpi["composites"][0]["pixels"].get<double>();
        const double bpp = mpi["composites"][0]["bytes_per_pixel"].get<double>();
        EXPECT_EQ(bpp, 25.0);
        EXPECT_EQ(mpi["composites"][0]["cut_at"], "lighting.mesh");
        const int p = ranks == 3 ? 2 : ranks;
        double sent = 0, received = 0, triangles = 0;
        for (auto& rank : mpi["per_rank"]) {
            sent += rank["bytes_sent"].get<double>();
            received += rank["bytes_received"].get<double>();
            triangles += rank["triangles"].get<double>();
            const int id = rank["rank"].get<int>();
            const bool folded = ranks == 3 && id == 1;
            const double swap = folded ? pixels * bpp : pixels * bpp * (1.0 - 1.0 / p);
            const double gather = folded || id == 0 ? 0.0 : pixels * bpp / p;
            // The torus leaves most of the screen uncovered: well under the dense model.
            EXPECT_GT(rank["bytes_sent"].get<double>(), 0.0) << ranks << " ranks, rank " << id;
            EXPECT_LT(rank["bytes_sent"].get<double>(), 0.75 * (swap + gather))
                << ranks << " ranks, rank " << id;
            EXPECT_EQ(rank["swap_rounds"].get<int>(), folded ? 0 : (p == 4 ? 2 : 1));
        }
        EXPECT_EQ(sent, received);
        EXPECT_EQ(triangles, 96.0 * 48.0 * 2.0);
    }
}

// No staging folder of output folder `name` is left in the test's folder: nothing
// half-written stays behind a failed run.
void expectNoStagingLeft(const fs::path& folder, const std::string& name) {
    for (auto& entry : fs::directory_iterator(folder))
        EXPECT_EQ(entry.path().filename().string().find("." + name + ".partial-"),
                  std::string::npos)
            << entry.path();
}

class MpiFailureTest : public test::TempDirTest {};

// A sink fails on rank 0 while the other ranks wait for it: every rank stops with that rank's
// message, exit 1, and neither the output folder nor its staging folder is left.
TEST_F(MpiFailureTest, AFailingRankStopsEveryRankAndLeavesNothing) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    // Two sinks: "x.png/a.png" makes folder x.png, then writing the file "x.png" fails (on
    // rank 0, while the other ranks wait for it).
    const std::string graph = writeFile("two_sinks.json", [] {
        Json g = Json::parse(test::readText(fs::path(RF_SOURCE_DIR) / "graphs/default.json"));
        g["nodes"]["mesh"]["params"]["segments"] = {24, 12};
        g["nodes"]["image"]["params"]["file"] = "x.png/a.png";
        g["nodes"]["image2"] = {{"type", "sink.image"}, {"params", {{"file", "x.png"}}}};
        g["links"].push_back({"visibility.framebuffer", "image2.image"});
        return g.dump(2);
    }());
    const std::string failing = tmp("failing");
    const test::ProcessResult f = mpirun(3, {"run", graph, "-q", "-o", failing});
    EXPECT_EQ(f.exitCode, 1) << test::describe(f);
    EXPECT_NE(f.err.find("rank 0 of 3"), std::string::npos) << test::describe(f);
    EXPECT_NE(f.err.find("image2"), std::string::npos) << test::describe(f);
    // Past its composites, rank 0 ends with the others, without MPI_Abort.
    EXPECT_EQ(f.err.find("MPI_ABORT"), std::string::npos) << test::describe(f);
    EXPECT_FALSE(fs::exists(failing));
    expectNoStagingLeft(tmp(""), "failing");
}

// Rank 2 of 3 meets a broken mesh file while running (mpirun's second app context gives it
// another path): it reports and tells rank 0, which learns of it in the composite, removes its
// unfinished output and stops every rank with that exit code.
TEST_F(MpiFailureTest, ANonRootRankFailingStopsRankZero) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    const std::string dir = tmp("out");
    std::vector<std::string> args{"--oversubscribe"};
    if (::geteuid() == 0)
        args.push_back("--allow-run-as-root");
    for (const auto& option : mpiOptions())
        args.push_back(option);
    const std::string bad = std::string(RF_SOURCE_DIR) + "/tests/data/meshes/bad_index.obj";
    for (const std::string& part :
         {std::string("-np 2 RF run graphs/model.json -q -o ") + dir,
          std::string(": -np 1 RF run graphs/model.json -q -o ") + dir + " --set mesh.path=\"" +
              bad + "\""}) {
        std::istringstream words(part);
        for (std::string w; words >> w;)
            args.push_back(w == "RF" ? test::rasterflowExe() : w);
    }
    const test::ProcessResult r = test::runProcess(RF_MPIEXEC, args, RF_SOURCE_DIR, 300);
    EXPECT_EQ(r.exitCode, 2) << test::describe(r);
    // One line, whole: mpirun's own message about the abort comes before or after it.
    const size_t line = r.err.find("rasterflow: rank 2 of 3: graphs/model.json:");
    ASSERT_NE(line, std::string::npos) << test::describe(r);
    EXPECT_NE(r.err.substr(line, r.err.find('\n', line) - line)
                  .find("bad_index.obj:5: face index 7 is out of range (the file has 3 "
                        "vertices); stopping every rank"),
              std::string::npos)
        << test::describe(r);
    EXPECT_FALSE(fs::exists(dir));
    expectNoStagingLeft(tmp(""), "out");
}

// An error found before running is printed once, not once per rank, with exit 2.
TEST_F(MpiFailureTest, ABadGraphIsReportedOnceWithExitTwo) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    const test::ProcessResult r = mpirun(3, {"run", "graphs/default.json", "-q", "-o",
                                             tmp("out"), "--set", "visibility.compare=closest"});
    EXPECT_EQ(r.exitCode, 2) << test::describe(r);
    const std::string what = "param \"compare\"";
    const size_t first = r.err.find(what);
    ASSERT_NE(first, std::string::npos) << test::describe(r);
    EXPECT_EQ(r.err.find(what, first + 1), std::string::npos) << test::describe(r);
    EXPECT_FALSE(fs::exists(tmp("out")));
}

// compare.csv as rows of fields (RFC 4180: quoted fields with doubled quotes).
std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> row;
    std::string field;
    bool quoted = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
                field += text[++i];
            else if (c == '"')
                quoted = false;
            else
                field += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            row.push_back(field);
            field.clear();
        } else if (c == '\n') {
            row.push_back(field);
            field.clear();
            rows.push_back(row);
            row.clear();
        } else {
            field += c;
        }
    }
    if (!field.empty() || !row.empty()) {
        row.push_back(field);
        rows.push_back(row);
    }
    return rows;
}

// compare.csv without the columns that come from the times: the intervals, the number of rounds,
// the verdict against the reference's time and the Pareto front (time against error).
std::vector<std::vector<std::string>> csvWithoutTimes(const std::string& text) {
    static const std::vector<std::string> timing = {"total_ms_median",
                                                    "total_ms_min",
                                                    "total_ms_ci_low",
                                                    "total_ms_ci_high",
                                                    "runs",
                                                    "changed_ms_median",
                                                    "changed_ms_ci_low",
                                                    "changed_ms_ci_high",
                                                    "shared_ms",
                                                    "vs_reference",
                                                    "pareto"};
    const auto rows = parseCsv(text);
    std::vector<std::vector<std::string>> kept;
    if (rows.empty())
        return kept;
    for (const auto& row : rows) {
        std::vector<std::string> fields;
        for (size_t c = 0; c < row.size(); ++c)
            if (c >= rows[0].size() ||
                std::find(timing.begin(), timing.end(), rows[0][c]) == timing.end())
                fields.push_back(row[c]);
        kept.push_back(fields);
    }
    return kept;
}

// compare.json without the times and what depends on them or on the process that ran a variant:
// the timing block, per node its times, its counters that are times or rates (build_ms,
// rays_per_s, ...) and whether its rank's cache held it, the Pareto flags, the rank and the
// "mpi" note.
Json jsonWithoutTimes(Json json) {
    json.erase("mpi");
    for (auto& v : json["variants"]) {
        for (const char* key : {"timing", "total_ms_median", "total_ms_min", "rank"})
            v.erase(key);
        if (v.contains("nodes"))
            for (auto& [id, node] : v["nodes"].items()) {
                for (const char* key : {"ms_median", "ms_min", "shared"})
                    node.erase(key);
                Json counters = Json::object();
                for (auto& [name, value] : node["counters"].items())
                    if (!name.ends_with("_ms") && !name.ends_with("_per_s"))
                        counters[name] = value;
                node["counters"] = counters;
            }
        if (v.contains("sinks"))
            for (auto& [id, sink] : v["sinks"].items())
                sink.erase("pareto");
    }
    return json;
}

class MpiCompareTest : public test::TempDirTest {};

// Seven variants (the exact reference and six), so 1 … 3 working ranks get uneven shares: the
// files of K ranks are those of one process but the times, whatever rank ran which variant.
TEST_F(MpiCompareTest, EveryRankCountWritesTheFilesOfOneProcess) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun: install libopenmpi-dev and "
                           "openmpi-bin (scripts/install-deps.sh) and reconfigure");
    // At 96 × 80 (the exact reference is derived from the graph as written: the size goes in
    // the file, not on the command line).
    const std::string graph = writeFile("shading.json", [] {
        Json g =
            Json::parse(test::readText(fs::path(RF_SOURCE_DIR) / "graphs/tradeoff_shading.json"));
        g["nodes"]["camera"]["params"]["width"] = 96;
        g["nodes"]["camera"]["params"]["height"] = 80;
        return g.dump(2);
    }());
    const std::vector<std::string> args{"compare",
                                        graph,
                                        "-q",
                                        "--set",
                                        "lighting.shading=flat,gouraud,phong",
                                        "--set",
                                        "lighting.model=phong,blinn",
                                        "--repeat",
                                        "2",
                                        "--max-runs",
                                        "2",
                                        "--report"};
    std::vector<std::string> single = args;
    single.insert(single.end(), {"-o", tmp("single")});
    const test::ProcessResult one =
        test::runProcess(test::rasterflowExe(), single, RF_SOURCE_DIR, 300);
    ASSERT_EQ(one.exitCode, 0) << test::describe(one);
    auto images = [](const fs::path& dir) {
        std::map<std::string, std::string> files;
        for (auto& [name, bytes] : outputFiles(dir))
            if (name != "compare.csv" && name != "compare.json" && name != "tradeoff.png")
                files[name] = bytes; // tradeoff.png plots the times
        return files;
    };
    const auto reference = images(tmp("single"));
    ASSERT_GE(reference.size(), 7u * 2u);
    const auto csv = csvWithoutTimes(test::readText(fs::path(tmp("single")) / "compare.csv"));
    ASSERT_EQ(csv.size(), 1u + 7u);
    const Json json =
        jsonWithoutTimes(Json::parse(test::readText(fs::path(tmp("single")) / "compare.json")));
    for (int ranks = 1; ranks <= 4; ++ranks) {
        std::vector<std::string> distributed = args;
        const std::string dir = tmp("np" + std::to_string(ranks));
        distributed.insert(distributed.end(), {"-o", dir});
        const test::ProcessResult r = mpirun(ranks, distributed);
        ASSERT_EQ(r.exitCode, 0) << ranks << " ranks: " << test::describe(r);
        EXPECT_EQ(csvWithoutTimes(test::readText(fs::path(dir) / "compare.csv")), csv)
            << ranks << " ranks";
        const Json got = Json::parse(test::readText(fs::path(dir) / "compare.json"));
        EXPECT_TRUE(jsonWithoutTimes(got) == json)
            << ranks << " ranks: compare.json differs: " << Json::diff(json, jsonWithoutTimes(got));
        EXPECT_TRUE(fs::exists(fs::path(dir) / "report.html"));
        const auto files = images(dir);
        std::vector<std::string> names, expected;
        for (auto& [name, bytes] : files)
            names.push_back(name);
        for (auto& [name, bytes] : reference)
            expected.push_back(name);
        EXPECT_EQ(names, expected) << ranks << " ranks";
        for (auto& [name, bytes] : reference)
            if (files.count(name)) {
                EXPECT_TRUE(files.at(name) == bytes)
                    << ranks << " ranks: " << name << " differs from the single-process compare";
            }
        // Which rank ran each variant: rank 0 alone with one rank, else any rank but 0.
        ASSERT_TRUE(got.contains("mpi"));
        EXPECT_EQ(got["mpi"]["ranks"], ranks);
        std::set<int> used;
        for (auto& v : got["variants"]) {
            const int rank = v["rank"].get<int>();
            EXPECT_TRUE(ranks == 1 ? rank == 0 : rank >= 1 && rank < ranks) << rank;
            used.insert(rank);
        }
        EXPECT_FALSE(used.empty());
    }
}

// An error found before running (a variant's bad value) is printed once, exit 2, no output.
// A compare into a folder that holds an earlier compare of the same graph hands the variants
// out slowest first by that compare's times (a variant it did not measure first of all), and
// writes the same rows and images: only the order of the hand-out changes.
TEST_F(MpiCompareTest, AnEarlierCompareInTheFolderHandsTheSlowestOutFirst) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    const std::string dir = tmp("out");
    std::vector<std::string> args{"compare",
                                  "graphs/tradeoff_shading.json",
                                  "-q",
                                  "-o",
                                  dir,
                                  "--set",
                                  "lighting.shading=flat,gouraud",
                                  "--set",
                                  "lighting.model=phong,blinn",
                                  "--repeat",
                                  "1",
                                  "--max-runs",
                                  "1"};
    const test::ProcessResult first = mpirun(3, args);
    ASSERT_EQ(first.exitCode, 0) << test::describe(first);
    const Json before = Json::parse(test::readText(fs::path(dir) / "compare.json"));
    EXPECT_NE(before["mpi"]["assignment"].get<std::string>().find("in row order"),
              std::string::npos);
    EXPECT_EQ(before["mpi"]["order"], Json({0, 1, 2, 3, 4}));
    const auto csv = csvWithoutTimes(test::readText(fs::path(dir) / "compare.csv"));
    std::map<std::string, std::string> images; // what the variants' sinks wrote
    for (auto& [name, bytes] : outputFiles(dir))
        if (name.rfind("variants/", 0) == 0)
            images[name] = bytes;
    ASSERT_EQ(images.size(), 5u);

    // The order the first compare's times give: slowest first, ties in row order; with one
    // more variant that compare did not run, which goes first.
    args[6] = "lighting.shading=flat,gouraud,phong";
    std::vector<std::pair<double, int>> times;
    for (const Json& v : before["variants"])
        times.push_back({v["total_ms_median"].get<double>(), v["variant"].get<int>()});
    std::stable_sort(times.begin(), times.end(),
                     [](auto& a, auto& b) { return a.first > b.first; });
    const test::ProcessResult second = mpirun(3, args);
    ASSERT_EQ(second.exitCode, 0) << test::describe(second);
    const Json after = Json::parse(test::readText(fs::path(dir) / "compare.json"));
    EXPECT_NE(after["mpi"]["assignment"].get<std::string>().find(
                  "slowest first, by the times the compare.json in the output folder measured "
                  "(5 of 7 variants"),
              std::string::npos)
        << after["mpi"]["assignment"];
    // Rows 1 … 4 (flat and gouraud, each with the Phong and the Blinn model) keep their
    // numbers; phong shading's rows 5 and 6 were not measured.
    std::vector<int> expected{5, 6};
    for (auto& [ms, v] : times)
        expected.push_back(v);
    EXPECT_EQ(after["mpi"]["order"], Json(expected));
    // The rows the two compares share hold the same (untimed) fields.
    const auto again = csvWithoutTimes(test::readText(fs::path(dir) / "compare.csv"));
    ASSERT_EQ(again.size(), csv.size() + 2);
    for (size_t row = 0; row < csv.size(); ++row)
        EXPECT_EQ(again[row], csv[row]) << "row " << row;
    const auto files = outputFiles(dir);
    for (auto& [name, bytes] : images) {
        ASSERT_TRUE(files.count(name)) << name;
        EXPECT_TRUE(files.at(name) == bytes) << name << " differs";
    }
}

TEST_F(MpiCompareTest, ABadVariantIsReportedOnceWithExitTwo) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    const test::ProcessResult r =
        mpirun(3, {"compare", "graphs/tradeoff_shading.json", "-q", "-o", tmp("out"), "--set",
                   "lighting.shading=flat,sideways"});
    EXPECT_EQ(r.exitCode, 2) << test::describe(r);
    const std::string what = "param \"shading\"";
    const size_t first = r.err.find(what);
    ASSERT_NE(first, std::string::npos) << test::describe(r);
    EXPECT_EQ(r.err.find(what, first + 1), std::string::npos) << test::describe(r);
    EXPECT_FALSE(fs::exists(tmp("out")));
}

// A sink that cannot write its file (a folder where it writes, on the rank that runs the
// variant) stops every rank: that rank's message, exit 1, neither the output folder nor a
// staging folder left.
TEST_F(MpiCompareTest, AFailingRankStopsEveryRankAndLeavesNothing) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    const std::string graph = writeFile("two_sinks.json", [] {
        Json g =
            Json::parse(test::readText(fs::path(RF_SOURCE_DIR) / "graphs/tradeoff_shading.json"));
        g["nodes"]["camera"]["params"]["width"] = 64;
        g["nodes"]["camera"]["params"]["height"] = 48;
        g["nodes"]["image"]["params"]["file"] = "x.png/a.png";
        g["nodes"]["image2"] = {{"type", "sink.image"}, {"params", {{"file", "x.png"}}}};
        g["links"].push_back({"visibility.framebuffer", "image2.image"});
        return g.dump(2);
    }());
    const std::string failing = tmp("failing");
    const test::ProcessResult f =
        mpirun(3, {"compare", graph, "-q", "-o", failing, "--set", "lighting.shading=flat,phong"});
    EXPECT_EQ(f.exitCode, 1) << test::describe(f);
    EXPECT_NE(f.err.find(" of 3: "), std::string::npos) << test::describe(f);
    EXPECT_NE(f.err.find("image2"), std::string::npos) << test::describe(f);
    EXPECT_NE(f.err.find("stopping every rank"), std::string::npos) << test::describe(f);
    // The file is named where it would have been written, not in the rank's scratch folder.
    EXPECT_NE(f.err.find(failing + "/variants/"), std::string::npos) << test::describe(f);
    EXPECT_FALSE(fs::exists(failing));
    expectNoStagingLeft(tmp(""), "failing");
}

// A sweep is one process's work: refused over several ranks.
TEST_F(MpiFailureTest, SweepIsRefused) {
    RF_REQUIRE(mpiBuilt(), "built without MPI or no mpirun (scripts/install-deps.sh)");
    const test::ProcessResult r = mpirun(2, {"run", "graphs/default.json", "-q", "-o", tmp("out"),
                                             "--sweep", "model.rotate_deg=[0,0,0],[0,10,0]"});
    EXPECT_EQ(r.exitCode, 2) << test::describe(r);
    EXPECT_NE(r.err.find("not rendered over MPI"), std::string::npos) << test::describe(r);
}

} // namespace
} // namespace rf
