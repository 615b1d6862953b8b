// `mpirun -np N rasterflow compare`: the variants spread over the ranks one at a time (dynamic
// assignment), the outcomes gathered to rank 0, which writes what one process writes.
#include "apps/Compare.h"
#include "apps/Distributed.h"

#include "core/Error.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace rf::cli {

namespace {

// worker → rank 0: "ready", with the index of the variant it just finished (−1: none yet),
// then that variant's outcome as a length and its bytes; rank 0 → worker: the next index
// (−1: no more, stop); at the end, rank 0 → each worker: the exit code.
// A worker that fails tells rank 0 (kFailTag, its exit code), so that rank 0 removes its
// staging folder itself before it stops every rank: mpirun's kill may not wait for that.
constexpr int kReadyTag = 7201, kLengthTag = 7202, kBytesTag = 7203, kAssignTag = 7204,
              kExitTag = 7205, kFailTag = 7206;

// Thrown on rank 0 when a worker reported that it failed (it printed why).
struct WorkerFailed {
    int exitCode = 1;
};
constexpr size_t kChunk = size_t(1) << 30; // MPI counts are ints: long outcomes go in parts

// How the variants are handed out, with the order (CompareJob::handOutOrder) in `how`.
std::string assignmentNote(const std::string& how) {
    return "dynamic: rank 0 hands the next variant, " + how +
           ", to whichever rank asks first; a rank asks when it starts and when it has sent back "
           "the variant it finished. Rank 0 runs no variant itself when there are other ranks.";
}

void check(int status, const char* what) {
    if (status != MPI_SUCCESS) {
        char text[MPI_MAX_ERROR_STRING];
        int length = 0;
        MPI_Error_string(status, text, &length);
        throw RunError(std::string("compare over MPI: ") + what + ": " +
                       std::string(text, size_t(length)));
    }
}

/// Waits until a message from `source` with `tag` has arrived, without keeping a core busy
/// (OpenMPI's blocking receive polls at full speed, which would take a core from the ranks that
/// run variants): probe, else sleep a millisecond.
MPI_Status waitFor(int source, int tag) {
    for (;;) {
        int arrived = 0;
        MPI_Status status;
        check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status), "probe");
        if (arrived)
            return status;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
}

void sendBytes(const std::string& bytes, int to) {
    uint64_t length = bytes.size();
    check(MPI_Send(&length, 1, MPI_UINT64_T, to, kLengthTag, MPI_COMM_WORLD), "send");
    for (size_t at = 0; at < bytes.size(); at += kChunk) {
        const int count = int(std::min(kChunk, bytes.size() - at));
        check(MPI_Send(bytes.data() + at, count, MPI_BYTE, to, kBytesTag, MPI_COMM_WORLD), "send");
    }
}

std::string receiveBytes(int from) {
    uint64_t length = 0;
    check(MPI_Recv(&length, 1, MPI_UINT64_T, from, kLengthTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "receive");
    std::string bytes(size_t(length), '\0');
    for (size_t at = 0; at < bytes.size(); at += kChunk) {
        const int count = int(std::min(kChunk, bytes.size() - at));
        check(MPI_Recv(bytes.data() + at, count, MPI_BYTE, from, kBytesTag, MPI_COMM_WORLD,
                       MPI_STATUS_IGNORE),
              "receive");
    }
    return bytes;
}

/// Rank 0 with other ranks: answers each rank's request with the next variant until none is
/// left and every rank was told to stop; takes each outcome as it arrives.
void coordinate(CompareJob& job, const std::vector<size_t>& order, int size,
                const std::filesystem::path& staging, bool quiet) {
    Progress progress(!quiet);
    const int count = int(job.variantCount());
    int next = 0, done = 0, stopped = 0;
    while (stopped < size - 1) {
        int failed = 0;
        MPI_Status status;
        for (;;) { // a request, or a failure report
            check(MPI_Iprobe(MPI_ANY_SOURCE, kFailTag, MPI_COMM_WORLD, &failed, &status), "probe");
            if (failed) {
                int exitCode = 1;
                check(MPI_Recv(&exitCode, 1, MPI_INT, status.MPI_SOURCE, kFailTag, MPI_COMM_WORLD,
                               MPI_STATUS_IGNORE),
                      "receive");
                progress.clear();
                throw WorkerFailed{exitCode};
            }
            int arrived = 0;
            check(MPI_Iprobe(MPI_ANY_SOURCE, kReadyTag, MPI_COMM_WORLD, &arrived, &status),
                  "probe");
            if (arrived)
                break;
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        const int from = status.MPI_SOURCE;
        int finished = -1;
        check(MPI_Recv(&finished, 1, MPI_INT, from, kReadyTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "receive");
        if (finished >= 0) {
            job.takeOutcome(receiveBytes(from), from, staging);
            ++done;
            progress.update("variant " + std::to_string(finished + 1) + "/" +
                                std::to_string(count) + " done on rank " + std::to_string(from),
                            double(done) / double(std::max(1, count)));
        }
        int assign = next < count ? int(order[size_t(next++)]) : -1;
        check(MPI_Send(&assign, 1, MPI_INT, from, kAssignTag, MPI_COMM_WORLD), "send");
        if (assign < 0)
            ++stopped;
    }
    progress.clear();
}

/// A rank other than 0: asks for a variant, runs it, sends the outcome back and asks again.
void work(CompareJob& job, const std::filesystem::path& scratch) {
    ValueCache cache; // the stages upstream of what the variants change run once per rank
    int finished = -1;
    std::string outcome;
    for (;;) {
        check(MPI_Send(&finished, 1, MPI_INT, 0, kReadyTag, MPI_COMM_WORLD), "send");
        if (finished >= 0)
            sendBytes(outcome, 0);
        int assign = -1;
        waitFor(0, kAssignTag);
        check(MPI_Recv(&assign, 1, MPI_INT, 0, kAssignTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
              "receive");
        if (assign < 0)
            return;
        outcome = job.runVariant(size_t(assign), cache, scratch);
        finished = assign;
    }
}

std::string tagged(const std::string& message) {
    return message.find("error: ") == std::string::npos ? "error: " + message : message;
}

int exitCodeOf(const std::exception& e) { return dynamic_cast<const InputError*>(&e) ? 2 : 1; }

} // namespace

int distributedCompareCommand(const CompareOptions& options, std::ostream& out,
                              const MpiSession& mpi) {
    const int rank = mpi.rank(), size = mpi.size();
    // Before running: every rank loads the graph and checks every variant; rank 0 makes the
    // staging folder, a rank that runs variants a scratch folder of its own for what their sinks
    // write (removed at the end, or by the stop handler when MPI_Abort ends the process).
    std::unique_ptr<CompareJob> job;
    std::unique_ptr<StagingDir> staging, scratch;
    int code = 0;
    std::string message;
    try {
        job = std::make_unique<CompareJob>(options);
        if (rank == 0)
            staging = std::make_unique<StagingDir>(job->outDir());
        if (rank != 0 || size == 1)
            scratch =
                std::make_unique<StagingDir>(std::filesystem::temp_directory_path() /
                                             ("rasterflow-compare-" + std::to_string(::getpid())));
    } catch (const std::exception& e) {
        code = exitCodeOf(e), message = e.what();
    }
    if (const int first = problemOfAnyRank(code, message, mpi))
        return first;
    // Read before anything runs: the output folder's compare.json is the previous compare's.
    std::string how;
    std::vector<size_t> order = job->handOutOrder(how);
    if (size == 1) {
        how = "in row order";
        for (size_t i = 0; i < order.size(); ++i)
            order[i] = i;
    }
    job->setDistribution(size, assignmentNote(how), order);

    try {
        if (size == 1) {
            ValueCache cache;
            for (size_t i = 0; i < job->variantCount(); ++i)
                job->takeOutcome(job->runVariant(i, cache, scratch->path()), 0, staging->path());
        } else if (rank == 0) {
            coordinate(*job, order, size, staging->path(), options.quiet);
        } else {
            work(*job, scratch->path());
        }
    } catch (const WorkerFailed& failed) {
        staging.reset(); // nothing half-written stays
        MPI_Abort(MPI_COMM_WORLD, failed.exitCode);
        return failed.exitCode;
    } catch (const std::exception& e) {
        const int exitCode = exitCodeOf(e);
        // A file of the rank's scratch folder is named as the output folder's, where it goes.
        std::string what = withTargetPaths(e.what());
        if (scratch) {
            const std::string from = scratch->target().string();
            const std::string to =
                std::filesystem::absolute(job->outDir()).lexically_normal().string();
            for (size_t at = what.find(from); at != std::string::npos;
                 at = what.find(from, at + to.size()))
                what.replace(at, from.size(), to);
        }
        printWholeLine("rasterflow: rank " + std::to_string(rank) + " of " + std::to_string(size) +
                       ": " + tagged(what) + "; stopping every rank");
        staging.reset(); // nothing half-written stays
        scratch.reset();
        if (rank != 0) {
            // Rank 0 removes its staging folder and stops every rank; should it not within
            // 10 s, this rank does.
            MPI_Send(&exitCode, 1, MPI_INT, 0, kFailTag, MPI_COMM_WORLD);
            std::this_thread::sleep_for(std::chrono::seconds(10));
        }
        MPI_Abort(MPI_COMM_WORLD, exitCode);
        return exitCode;
    }
    scratch.reset();

    // Rank 0 measures and writes while the others wait for its exit code, which every rank
    // returns.
    int exitCode = 0;
    if (rank == 0) {
        try {
            exitCode = job->finish(*staging, out);
        } catch (const std::exception& e) {
            exitCode = exitCodeOf(e);
            std::cerr << tagged(withTargetPaths(e.what())) << std::endl;
            staging.reset();
        }
        for (int r = 1; r < size; ++r)
            MPI_Send(&exitCode, 1, MPI_INT, r, kExitTag, MPI_COMM_WORLD);
    } else {
        waitFor(0, kExitTag);
        MPI_Recv(&exitCode, 1, MPI_INT, 0, kExitTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return exitCode;
}

} // namespace rf::cli
