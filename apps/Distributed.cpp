#include "apps/Distributed.h"

#include "apps/MpiComposite.h"
#include "apps/Probes.h"
#include "apps/Report.h"
#include "core/Memory.h"
#include "core/engine/Distribute.h"
#include "core/geometry/MeshSlice.h"
#include "core/io/TextFile.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

namespace rf::cli {

MpiSession::MpiSession() {
    if (launcherWorldSize() <= 0)
        return;
    int provided = 0;
    if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return;
    active_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
    if (active_)
        MPI_Finalize();
}

bool builtWithMpi() { return true; }

namespace {

std::string tagged(const std::string& message) {
    return message.find("error: ") == std::string::npos ? "error: " + message : message;
}

// What one rank reports to rank 0 for stats.json, as doubles (one MPI_Gather).
struct RankReport {
    double triangles = 0, wallMs = 0, nodesMs = 0, compositeMs = 0, gatherMs = 0;
    double bytesSent = 0, bytesReceived = 0, swapRounds = 0, foldTo = -1, foldFrom = -1;
    double composites = 0, haloTriangles = 0, peakRssBytes = 0;
};
constexpr int kReportDoubles = int(sizeof(RankReport) / sizeof(double));
static_assert(sizeof(RankReport) == kReportDoubles * sizeof(double));

std::string ruleText(const CompositeRule& rule) {
    if (rule.kind == CompositeRule::Kind::RayNearest)
        return "ray casting: larger 1/w, then smaller depth, then earlier triangle";
    return std::string("z-buffer: compare ") + depthCompareName(rule.compare) +
           (rule.depthWrite ? ", depth writes" : ", no depth writes") +
           "; equal depths keep the fragment one pass in mesh order keeps";
}

} // namespace

int problemOfAnyRank(int code, const std::string& message, const MpiSession& mpi) {
    const int rank = mpi.rank(), size = mpi.size();
    int failing = code ? rank : size;
    MPI_Allreduce(MPI_IN_PLACE, &failing, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (failing == size)
        return 0;
    MPI_Bcast(&code, 1, MPI_INT, failing, MPI_COMM_WORLD);
    if (rank == failing)
        printWholeLine((rank ? "rank " + std::to_string(rank) + " of " + std::to_string(size) + ": "
                             : std::string()) +
                       tagged(withTargetPaths(message)));
    return code;
}

void printWholeLine(const std::string& line) {
    std::cerr.flush();
    const std::string whole = line + "\n";
    // stderr is unbuffered: one fwrite is one write(2) of the whole line.
    std::fwrite(whole.data(), 1, whole.size(), stderr);
    std::fflush(stderr);
}

int distributedRunCommand(const RunOptions& options, std::ostream& out, const MpiSession& mpi) {
    const int rank = mpi.rank(), size = mpi.size();
    const MPI_Comm comm = MPI_COMM_WORLD;

    // Before running: every rank loads and checks the graph; the lowest rank that found a
    // problem prints it, and every rank returns its exit code.
    Registry registry;
    std::optional<PreparedGraph> prepared;
    DistributedPlan distribution;
    std::unique_ptr<StagingDir> staging;
    std::filesystem::path outDir;
    int code = 0;
    std::string message;
    try {
        if (!options.sweep.empty())
            throw InputError("--sweep " + options.sweep +
                             ": error: a sweep is not rendered over MPI; run it without "
                             "mpirun, or one mpirun per frame");
        prepared = prepareGraph(registry, options);
        distribution = planDistribution(prepared->graph, registry, prepared->plan, size);
        outDir = options.outDir.empty() ? std::filesystem::path("out") / prepared->graph.name
                                        : std::filesystem::path(options.outDir);
        if (rank == 0)
            staging = std::make_unique<StagingDir>(outDir);
    } catch (const InputError& e) {
        code = 2, message = e.what();
    } catch (const RunError& e) {
        code = 1, message = e.what();
    } catch (const std::exception& e) {
        code = 1, message = e.what();
    }
    if (const int first = problemOfAnyRank(code, message, mpi))
        return first;
    const Graph& graph = prepared->graph;

    // What this rank runs: rank 0 everything, the others what the composites read.
    Plan plan = prepared->plan;
    if (rank != 0)
        for (size_t i = 0; i < graph.nodes.size(); ++i)
            if (plan.runs[i] && !distribution.everyRank[i]) {
                plan.runs[i] = false;
                plan.reasons[i] = "runs on rank 0 alone";
            }
    // Cuts by (node, port) → chain; a chain is cut once, at the first cut that accepts.
    std::map<std::pair<int, std::string>, size_t> cutOf;
    std::map<int, size_t> chainOf;
    for (size_t c = 0; c < distribution.chains.size(); ++c) {
        chainOf[distribution.chains[c].visibility] = c;
        for (const auto& cut : distribution.chains[c].cuts)
            cutOf[{cut.node, cut.port}] = c;
    }
    std::vector<std::string> cutAt(distribution.chains.size());
    RankReport report;
    CompositeTraffic traffic;
    std::vector<Json> composites;

    ExecOptions exec;
    exec.threads = options.threads;
    exec.repeat = options.repeat;
    if (staging)
        exec.outputDir = staging->path();
    exec.noPrune = options.noPrune;
    exec.keepOnly.emplace(); // a value lives until its last reader ran: probes are kept
    for (auto& probe : plan.probes)
        exec.keepOnly->insert(probe.str());
    if (size > 1)
        for (const auto& chain : distribution.chains)
            if (chain.shareSource >= 0)
                exec.faceShares[chain.shareSource] = {size, rank};
    exec.adaptInput = [&](int node, const std::string& port, ValuePtr value) -> ValuePtr {
        const auto it = cutOf.find({node, port});
        if (it == cutOf.end() || !cutAt[it->second].empty())
            return value;
        auto mesh = std::dynamic_pointer_cast<const Mesh>(value);
        const GraphNode& gn = graph.nodes[size_t(node)];
        if (!mesh || !acceptsCut(gn.type, *mesh)) {
            if (node != distribution.chains[it->second].visibility)
                return value;
            if (!mesh)
                throw RunError("expected a mesh to cut on input \"" + port + "\"");
        }
        cutAt[it->second] = gn.id + "." + port;
        if (mesh->isShare()) { // made at the source: its halo goes here
            report.triangles += double(mesh->share.end - mesh->share.begin);
            report.haloTriangles += double(mesh->share.haloBefore + mesh->share.haloAfter);
            return std::make_shared<Mesh>(dropHalo(*mesh));
        }
        const auto [begin, end] = faceShare(mesh->triangleCount(), size, rank);
        report.triangles += double(end - begin);
        return std::make_shared<Mesh>(sliceFaces(*mesh, begin, end));
    };
    // The composite reads every plane of the visibility's framebuffer.
    exec.readByCaller = [&chainOf](int node) { return chainOf.count(node) > 0; };
    exec.adaptOutputs = [&](int node, std::map<std::string, ValuePtr>& outputs) {
        const auto it = chainOf.find(node);
        if (it == chainOf.end())
            return;
        const DistributedPlan::Chain& chain = distribution.chains[it->second];
        auto fb = std::dynamic_pointer_cast<const Framebuffer>(outputs.at("framebuffer"));
        if (!fb)
            throw RunError("no framebuffer to composite");
        CompositeTraffic one;
        // The visibility node's own framebuffer, read by nothing yet: composited in place.
        auto whole = compositeOverRanksInPlace(comm, std::const_pointer_cast<Framebuffer>(fb),
                                               chain.rule, one);
        traffic += one;
        report.composites += 1;
        composites.push_back({{"visibility", graph.nodes[size_t(node)].id},
                              {"cut_at", cutAt[it->second]},
                              {"rule", ruleText(chain.rule)},
                              {"bytes_per_pixel", compositeBytesPerPixel(chain.rule)},
                              {"pixels", fb->depth.size()},
                              {"composite_ms", one.compositeMs},
                              {"gather_ms", one.gatherMs}});
        if (whole)
            outputs["framebuffer"] = std::move(whole);
    };
    // Composites this run holds on every rank.
    size_t compositesDue = 0;
    for (const auto& chain : distribution.chains)
        compositesDue += plan.runs[size_t(chain.visibility)] ? 1 : 0;
    RunResult result;
    int failedCode = 0;
    try {
        result = executeGraph(graph, registry, plan, exec);
    } catch (const AnotherRankFailed& failed) { // it has said why
        staging.reset();                        // nothing half-written stays
        MPI_Abort(comm, failed.exitCode);
        return failed.exitCode;
    } catch (const std::exception& e) {
        const int exitCode = dynamic_cast<const InputError*>(&e) ? 2 : 1;
        // Rank 0 failing after its last composite (a sink, a probe): every other rank is done
        // and waits for the reports below, so the ranks end together, without MPI_Abort.
        const bool together = rank == 0 && size_t(report.composites) == compositesDue;
        printWholeLine("rasterflow: rank " + std::to_string(rank) + " of " + std::to_string(size) +
                       ": " + tagged(withTargetPaths(e.what())) +
                       (together ? "" : "; stopping every rank"));
        staging.reset(); // nothing half-written stays
        if (together) {
            failedCode = exitCode;
        } else {
            if (rank != 0) {
                // Rank 0 learns of it in the composite it waits in, removes its unfinished output
                // and stops every rank; should it not within 10 s (still drawing, or past its last
                // composite), this rank does, and rank 0's stop handler removes the output.
                MPI_Send(&exitCode, 1, MPI_INT, 0, kRankFailedTag, comm);
                std::this_thread::sleep_for(std::chrono::seconds(10));
            }
            MPI_Abort(comm, exitCode);
            return exitCode;
        }
    }
    report.wallMs = result.wallMs;
    report.nodesMs = result.totalMs;
    report.compositeMs = traffic.compositeMs;
    report.gatherMs = traffic.gatherMs;
    report.bytesSent = double(traffic.bytesSent);
    report.bytesReceived = double(traffic.bytesReceived);
    report.swapRounds = traffic.swapRounds;
    report.foldTo = traffic.foldTo;
    report.foldFrom = traffic.foldFrom;
    report.peakRssBytes = peakResidentBytes();
    // Per rank: its report, its node times (−1 where it did not run) and its host.
    std::vector<double> nodeMs(graph.nodes.size(), -1.0);
    for (size_t i = 0; i < result.nodes.size(); ++i)
        if (plan.runs[i])
            nodeMs[i] = median(result.nodes[i].ms);
    char host[MPI_MAX_PROCESSOR_NAME] = {};
    int hostLength = 0;
    MPI_Get_processor_name(host, &hostLength);
    std::vector<RankReport> reports(rank == 0 ? size_t(size) : 0);
    std::vector<double> allNodeMs(rank == 0 ? size_t(size) * nodeMs.size() : 0);
    std::vector<char> hosts(rank == 0 ? size_t(size) * MPI_MAX_PROCESSOR_NAME : 0);
    MPI_Gather(&report, kReportDoubles, MPI_DOUBLE, reports.data(), kReportDoubles, MPI_DOUBLE, 0,
               comm);
    MPI_Gather(nodeMs.data(), int(nodeMs.size()), MPI_DOUBLE, allNodeMs.data(),
               int(nodeMs.size()), MPI_DOUBLE, 0, comm);
    MPI_Gather(host, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, hosts.data(), MPI_MAX_PROCESSOR_NAME,
               MPI_CHAR, 0, comm);
    if (rank != 0)
        return 0;
    if (failedCode)
        return failedCode;

    for (auto& probe : plan.probes)
        writeProbe(*result.values.at(probe.str()), probe.str(), staging->path() / "probes");
    Json stats = statsJson(graph, plan, result);
    Json ranks = Json::array();
    for (int r = 0; r < size; ++r) {
        const RankReport& rr = reports[size_t(r)];
        Json nodes = Json::object();
        for (size_t i = 0; i < graph.nodes.size(); ++i)
            if (const double ms = allNodeMs[size_t(r) * graph.nodes.size() + i]; ms >= 0)
                nodes[graph.nodes[i].id] = ms;
        Json entry = {{"rank", r},
                      {"host", std::string(&hosts[size_t(r) * MPI_MAX_PROCESSOR_NAME])},
                      {"triangles", rr.triangles},
                      {"halo_triangles", rr.haloTriangles},
                      {"wall_ms", rr.wallMs},
                      {"total_ms", rr.nodesMs},
                      {"node_ms", nodes},
                      {"composite_ms", rr.compositeMs},
                      {"gather_ms", rr.gatherMs},
                      {"bytes_sent", rr.bytesSent},
                      {"bytes_received", rr.bytesReceived},
                      {"swap_rounds", rr.swapRounds},
                      {"peak_rss_bytes", rr.peakRssBytes}};
        if (rr.foldTo >= 0)
            entry["fold"] = "sent its whole piece to rank " + std::to_string(int(rr.foldTo));
        else if (rr.foldFrom >= 0)
            entry["fold"] = "received the whole piece of rank " + std::to_string(int(rr.foldFrom));
        ranks.push_back(entry);
    }
    int p = 1;
    while (p * 2 <= size)
        p *= 2;
    stats["mpi"] = {{"ranks", size},
                    {"scheme", "binary swap over " + std::to_string(p) + " ranks" +
                                   (size > p ? ", ranks 2i+1 < " + std::to_string(2 * (size - p)) +
                                                   " folded into rank 2i first"
                                             : std::string()) +
                                   "; then a gather to rank 0"},
                    {"composites", composites},
                    {"notes", distribution.notes},
                    {"per_rank", ranks}};
    writeFileChecked(staging->path() / "stats.json",
                     stats.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
    if (options.report)
        writeRunReport(staging->path(), stats, &graph, &registry, &result, options.commandLine);
    staging->commit();
    if (!options.quiet)
        printWrote(out, outDir, result.wallMs,
                   " on " + std::to_string(size) + (size == 1 ? " rank" : " ranks"));
    return 0;
}

} // namespace rf::cli
