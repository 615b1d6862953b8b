#include "apps/MpiComposite.h"

#include "core/Error.h"

#include <bit>
#include <climits>
#include <string>
#include <utility>

namespace rf::cli {

CompositeTraffic& CompositeTraffic::operator+=(const CompositeTraffic& o) {
    compositeMs += o.compositeMs;
    gatherMs += o.gatherMs;
    bytesSent += o.bytesSent;
    bytesReceived += o.bytesReceived;
    swapRounds += o.swapRounds;
    if (o.foldTo >= 0)
        foldTo = o.foldTo;
    if (o.foldFrom >= 0)
        foldFrom = o.foldFrom;
    return *this;
}

namespace {

constexpr int kFoldTag = 7101, kSwapTag = 7102, kGatherTag = 7103;

int countOf(size_t bytes) {
    if (bytes > size_t(INT_MAX))
        throw RunError("composite: a message of " + std::to_string(bytes) +
                       " bytes exceeds MPI's int count; use fewer pixels per framebuffer");
    return int(bytes);
}

void check(int status, const char* what) {
    if (status != MPI_SUCCESS) {
        char text[MPI_MAX_ERROR_STRING];
        int length = 0;
        MPI_Error_string(status, text, &length);
        throw RunError(std::string("composite: ") + what + ": " + std::string(text, size_t(length)));
    }
}

// Throws AnotherRankFailed when a rank has said it failed.
void stopIfARankFailed(MPI_Comm comm) {
    int failed = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kRankFailedTag, comm, &failed, &status), "stop");
    if (!failed)
        return;
    int exitCode = 1;
    check(
        MPI_Recv(&exitCode, 1, MPI_INT, status.MPI_SOURCE, kRankFailedTag, comm, MPI_STATUS_IGNORE),
        "stop");
    throw AnotherRankFailed{exitCode};
}

// MPI_Wait that gives up when a rank fails meanwhile (MPI's own waits poll the same way).
void waitFor(MPI_Comm comm, MPI_Request& request, const char* what) {
    for (int done = 0;;) {
        check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), what);
        if (done)
            return;
        stopIfARankFailed(comm);
    }
}

// The next message with `tag` from `source` (or any rank), however long, into `into`; returns
// the rank it came from. Gives up when a rank fails meanwhile.
int receive(MPI_Comm comm, int source, int tag, CompositeBuffer& into, CompositeTraffic& traffic,
            const char* what) {
    MPI_Message message;
    MPI_Status status;
    for (int arrived = 0;;) {
        check(MPI_Improbe(source, tag, comm, &arrived, &message, &status), what);
        if (arrived)
            break;
        stopIfARankFailed(comm);
    }
    int count = 0;
    check(MPI_Get_count(&status, MPI_BYTE, &count), what);
    into.resize(size_t(count));
    check(MPI_Mrecv(into.data(), count, MPI_BYTE, &message, MPI_STATUS_IGNORE), what);
    traffic.bytesReceived += size_t(count);
    return status.MPI_SOURCE;
}

int sizeOf(MPI_Comm comm) {
    int size = 1;
    MPI_Comm_size(comm, &size);
    return size;
}

// The composite over the ranks of `comm` (more than one) into `piece`; t0 is when it began.
std::shared_ptr<const Framebuffer> compositeInto(MPI_Comm comm, std::shared_ptr<Framebuffer> piece,
                                                 const CompositeRule& rule,
                                                 CompositeTraffic& traffic, double t0) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    const int size = sizeOf(comm);
    Framebuffer& fb = *piece;
    // Every rank must hold a framebuffer of the same size: max of (w, −w, h, −h).
    long long dims[4] = {fb.width, -fb.width, fb.height, -fb.height};
    MPI_Request sizes;
    check(MPI_Iallreduce(MPI_IN_PLACE, dims, 4, MPI_LONG_LONG, MPI_MAX, comm, &sizes), "sizes");
    waitFor(comm, sizes, "sizes");
    if (dims[0] != -dims[1] || dims[2] != -dims[3])
        throw RunError("composite: the ranks drew framebuffers of different sizes");
    const size_t pixels = fb.depth.size();
    if (rule.kind == CompositeRule::Kind::RayNearest && fb.hitInvW.size() != pixels)
        fb.hitInvW.assign(pixels, 0.0);
    const CompositePlan plan = compositePlan(size, rank, pixels);
    traffic.foldTo = plan.foldTo;
    traffic.foldFrom = plan.foldFrom;
    traffic.swapRounds = int(plan.rounds.size());
    // Reused from round to round, with room for the largest message each may carry: pages
    // never written cost nothing.
    CompositeBuffer sendBuffer, receiveBuffer;
    const size_t largest = plan.foldTo >= 0 || plan.foldFrom >= 0 ? pixels : pixels - pixels / 2;
    sendBuffer.reserve(coveredBytes(rule, largest, largest));
    receiveBuffer.reserve(coveredBytes(rule, largest, largest));
    if (plan.foldTo >= 0) {
        packCovered(rule, planesOf(std::as_const(fb), 0, pixels), sendBuffer);
        check(MPI_Send(sendBuffer.data(), countOf(sendBuffer.size()), MPI_BYTE, plan.foldTo,
                       kFoldTag, comm),
              "fold");
        traffic.bytesSent += sendBuffer.size();
    }
    if (plan.foldFrom >= 0) {
        receive(comm, plan.foldFrom, kFoldTag, receiveBuffer, traffic, "fold");
        compositeCovered(rule, planesOf(fb, 0, pixels),
                         coveredPlanes(rule, receiveBuffer.bytes(), pixels), true);
    }
    for (const CompositeStep& step : plan.rounds) {
        packCovered(rule, planesOf(std::as_const(fb), step.sendBegin, step.sendEnd), sendBuffer);
        MPI_Request request;
        check(MPI_Isend(sendBuffer.data(), countOf(sendBuffer.size()), MPI_BYTE, step.partner,
                        kSwapTag, comm, &request),
              "swap");
        traffic.bytesSent += sendBuffer.size();
        receive(comm, step.partner, kSwapTag, receiveBuffer, traffic, "swap");
        // The pixels sent and the ones composited are disjoint: merge while the send drains.
        compositeCovered(rule, planesOf(fb, step.keepBegin, step.keepEnd),
                         coveredPlanes(rule, receiveBuffer.bytes(), step.keepEnd - step.keepBegin),
                         step.partnerIsLater);
        waitFor(comm, request, "swap");
    }
    const double t1 = MPI_Wtime();
    traffic.compositeMs += 1e3 * (t1 - t0);

    // The gather: the covered pixels of every swapping rank's final range to rank 0, whose own
    // range is in place. A pixel no rank covers holds the cleared values on every rank, rank
    // 0's among them, so only covered pixels need to travel.
    if (rank != 0) {
        if (plan.foldTo < 0) {
            packCovered(rule, planesOf(std::as_const(fb), plan.finalBegin, plan.finalEnd),
                        sendBuffer);
            check(MPI_Send(sendBuffer.data(), countOf(sendBuffer.size()), MPI_BYTE, 0, kGatherTag,
                           comm),
                  "gather");
            traffic.bytesSent += sendBuffer.size();
        }
        traffic.gatherMs += 1e3 * (MPI_Wtime() - t1);
        return nullptr;
    }
    // In the order they arrive (the ranges are disjoint). A later composite's gather cannot be
    // taken for this one's: every rank passes the next composite's size check, which needs
    // rank 0, before it sends again.
    const int p = int(std::bit_floor(unsigned(size)));
    for (int k = 1; k < p; ++k) {
        const int from =
            receive(comm, MPI_ANY_SOURCE, kGatherTag, receiveBuffer, traffic, "gather");
        const CompositePlan theirs = compositePlan(size, from, pixels);
        if (theirs.foldTo >= 0)
            throw RunError("composite: a gathered piece from folded rank " + std::to_string(from));
        unpackCovered(
            rule, coveredPlanes(rule, receiveBuffer.bytes(), theirs.finalEnd - theirs.finalBegin),
            planesOf(fb, theirs.finalBegin, theirs.finalEnd));
    }
    traffic.gatherMs += 1e3 * (MPI_Wtime() - t1); // unpacking included
    return piece;
}

} // namespace

std::shared_ptr<const Framebuffer> compositeOverRanks(MPI_Comm comm,
                                                      std::shared_ptr<const Framebuffer> piece,
                                                      const CompositeRule& rule,
                                                      CompositeTraffic& traffic) {
    if (sizeOf(comm) == 1)
        return piece; // the whole mesh was drawn here
    const double t0 = MPI_Wtime(); // the copy counts in the composite's time
    return compositeInto(comm, std::make_shared<Framebuffer>(copyOnHugePages(*piece)), rule,
                         traffic, t0);
}

std::shared_ptr<const Framebuffer> compositeOverRanksInPlace(MPI_Comm comm,
                                                             std::shared_ptr<Framebuffer> piece,
                                                             const CompositeRule& rule,
                                                             CompositeTraffic& traffic) {
    if (sizeOf(comm) == 1)
        return piece;
    return compositeInto(comm, std::move(piece), rule, traffic, MPI_Wtime());
}

} // namespace rf::cli
