// `mpirun -np N rasterflow run GRAPH`: sort-last rendering over MPI. Each rank keeps its share
// of the triangles, the visibility framebuffers are depth-composited by binary swap and
// gathered to rank 0, which runs the rest of the graph and writes the output.
#pragma once

#include "apps/Commands.h"

#include <cstdlib>
#include <iosfwd>
#include <string>

namespace rf::cli {

struct CompareOptions;

/// The number of processes of the MPI job this process was started in (OpenMPI's mpirun or
/// a PMIx launcher), or 0 when it was not started by one: read from the launcher's
/// environment, so it is known before (and without) MPI.
inline int launcherWorldSize() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"})
        if (const char* v = std::getenv(name))
            return std::atoi(v);
    return 0;
}

/// MPI for the life of main: initialised (threads funneled: only the main thread calls MPI)
/// when the process was started by mpirun and the build has MPI, finalised at the end.
class MpiSession {
public:
    MpiSession();
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    bool active() const { return active_; }
    int rank() const { return rank_; }
    int size() const { return size_; }

private:
    bool active_ = false;
    int rank_ = 0;
    int size_ = 1;
};

/// Whether this build can render over MPI (RASTERFLOW_WITH_MPI).
bool builtWithMpi();

/// `run` over the ranks of `mpi` (active). Errors found before running (graph, params, output
/// folder) are printed once, by the lowest rank that found one, and every rank returns its exit
/// code; an error while running is printed by the rank that met it, which then stops every
/// rank (MPI_Abort with the exit code), the unfinished output removed.
int distributedRunCommand(const RunOptions& options, std::ostream& out, const MpiSession& mpi);

/// `compare` over the ranks of `mpi` (active), the variants handed out one at a time: rank 0
/// coordinates (with one rank it runs every variant itself), each other rank asks it for the
/// next variant in row order whenever it has none, runs and times it (the stages upstream of
/// what the variant changes computed once per rank, through the rank's own value cache) and
/// sends back what it drew, wrote and measured. Rank 0 measures every variant against the
/// reference and writes what a single-process compare writes, byte for byte but the times.
/// Errors before running are printed once, as for distributedRunCommand; a rank that fails
/// while variants run prints its message and stops every rank (MPI_Abort), the output removed.
int distributedCompareCommand(const CompareOptions& options, std::ostream& out,
                              const MpiSession& mpi);

/// Collective, before any work: each rank passes its exit code (0: no problem) and message;
/// the lowest rank with a problem prints it (naming its rank unless it is 0), and every rank
/// gets that rank's exit code (0 when no rank had a problem).
int problemOfAnyRank(int code, const std::string& message, const MpiSession& mpi);

/// `line` and a newline to stderr in one write: under mpirun, the launcher's own messages and
/// other ranks' lines land between writes, never inside this one.
void printWholeLine(const std::string& line);

} // namespace rf::cli
