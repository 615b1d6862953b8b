// framebuffer on every rank → framebuffer on rank 0: the binary-swap composite of
// core/raster/Composite.h carried out over MPI, then the gather.
#pragma once

#include "core/raster/Composite.h"

#include <mpi.h>

#include <cstdint>
#include <memory>

namespace rf::cli {

/// The tag of the message a rank that failed sends rank 0 (its exit code, one int) before it
/// stops every rank: rank 0, waiting in a composite, learns of it there and removes what it
/// wrote before anything is killed.
inline constexpr int kRankFailedTag = 7104;

/// Thrown by the composite on a rank that was told another rank failed (kRankFailedTag). Not
/// a std::exception, so nothing on the way rewords it as this rank's error: that rank has
/// printed its message; this one removes its unfinished output and stops every rank with
/// `exitCode`.
struct AnotherRankFailed {
    int exitCode = 1;
};

/// What one rank did in compositeOverRanks.
struct CompositeTraffic {
    double compositeMs = 0; ///< fold and swap rounds: sends, receives and merges
    double gatherMs = 0;    ///< the final gather to rank 0
    uint64_t bytesSent = 0;
    uint64_t bytesReceived = 0;
    int swapRounds = 0;
    int foldTo = -1, foldFrom = -1; ///< as CompositePlan
    CompositeTraffic& operator+=(const CompositeTraffic& o);
};

/// Composites the framebuffers `fb` of every rank of `comm` (rank r's drawn from the r-th run of
/// consecutive triangles) as compositePlan says and gathers the result: rank 0 gets the
/// framebuffer one pass over all triangles would draw (with one rank: `fb` itself), the other
/// ranks nullptr. Each message carries only the pixels its piece covers (packCovered: a
/// coverage mask, then the covered pixels' planes). Collective: every rank calls it with
/// framebuffers of one size. Throws RunError for framebuffers of different sizes or a message
/// beyond MPI's int count, AnotherRankFailed when a kRankFailedTag message comes while it waits.
///
/// This one leaves `fb` as it is and composites a copy of it (counted in compositeMs).
std::shared_ptr<const Framebuffer> compositeOverRanks(MPI_Comm comm,
                                                      std::shared_ptr<const Framebuffer> fb,
                                                      const CompositeRule& rule,
                                                      CompositeTraffic& traffic);
/// The same, compositing into `fb` itself, for a caller that gives it up (nothing else reads
/// it): rank 0 gets `fb` back holding the composite; on the other ranks `fb` is left holding
/// part of the composite and some of their own pixels, and is not to be read.
std::shared_ptr<const Framebuffer> compositeOverRanksInPlace(MPI_Comm comm,
                                                             std::shared_ptr<Framebuffer> fb,
                                                             const CompositeRule& rule,
                                                             CompositeTraffic& traffic);

} // namespace rf::cli
