// The build without MPI: a run or compare started by mpirun with several ranks is refused.
#include "apps/Distributed.h"

#include "core/Error.h"

#include <cstdlib>
#include <string>

namespace rf::cli {

MpiSession::MpiSession() = default;
MpiSession::~MpiSession() = default;

bool builtWithMpi() { return false; }

int distributedRunCommand(const RunOptions&, std::ostream&, const MpiSession&) {
    throw InputError("error: this rasterflow was built without MPI (RASTERFLOW_WITH_MPI=OFF or "
                     "no libopenmpi-dev when it was configured): it cannot render over several "
                     "ranks; run it without mpirun");
}

int distributedCompareCommand(const CompareOptions&, std::ostream&, const MpiSession&) {
    throw InputError("error: this rasterflow was built without MPI (RASTERFLOW_WITH_MPI=OFF or "
                     "no libopenmpi-dev when it was configured): it cannot spread a compare over "
                     "several ranks; run it without mpirun");
}

int problemOfAnyRank(int code, const std::string&, const MpiSession&) { return code; }

} // namespace rf::cli
