#include "apps/MpiComposite.h"

#include "core/Error.h"

#include <climits>
#include <string>
#include <vector>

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

constexpr int kFoldTag = 7101, kSwapTag = 7102;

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

} // namespace

std::shared_ptr<const Framebuffer> compositeOverRanks(MPI_Comm comm,
                                                      std::shared_ptr<const Framebuffer> piece,
                                                      const CompositeRule& rule,
                                                      CompositeTraffic& traffic) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    if (size == 1)
        return piece; // the whole mesh was drawn here
    const Framebuffer& fb = *piece;
    const double t0 = MPI_Wtime();
    // Every rank must hold a framebuffer of the same size.
    long long dims[2] = {fb.width, -fb.width}, heights[2] = {fb.height, -fb.height};
    check(MPI_Allreduce(MPI_IN_PLACE, dims, 2, MPI_LONG_LONG, MPI_MAX, comm), "sizes");
    check(MPI_Allreduce(MPI_IN_PLACE, heights, 2, MPI_LONG_LONG, MPI_MAX, comm), "sizes");
    if (dims[0] != -dims[1] || heights[0] != -heights[1])
        throw RunError("composite: the ranks drew framebuffers of different sizes");
    const size_t pixels = fb.depth.size();
    const size_t bpp = compositeBytesPerPixel(rule);
    auto mine = std::make_shared<Framebuffer>(fb);
    if (rule.kind == CompositeRule::Kind::RayNearest && mine->hitInvW.size() != pixels)
        mine->hitInvW.assign(pixels, 0.0);
    const CompositePlan plan = compositePlan(size, rank, pixels);
    traffic.foldTo = plan.foldTo;
    traffic.foldFrom = plan.foldFrom;
    traffic.swapRounds = int(plan.rounds.size());
    std::vector<std::byte> sendBuffer, receiveBuffer;
    if (plan.foldTo >= 0) {
        packPixels(rule, *mine, 0, pixels, sendBuffer);
        check(MPI_Send(sendBuffer.data(), countOf(sendBuffer.size()), MPI_BYTE, plan.foldTo,
                       kFoldTag, comm),
              "fold");
        traffic.bytesSent += sendBuffer.size();
    }
    if (plan.foldFrom >= 0) {
        receiveBuffer.resize(pixels * bpp);
        check(MPI_Recv(receiveBuffer.data(), countOf(receiveBuffer.size()), MPI_BYTE,
                       plan.foldFrom, kFoldTag, comm, MPI_STATUS_IGNORE),
              "fold");
        traffic.bytesReceived += receiveBuffer.size();
        compositePixels(rule, planesOf(*mine, 0, pixels),
                        packedPlanes(rule, receiveBuffer, pixels), true);
    }
    for (const CompositeStep& step : plan.rounds) {
        packPixels(rule, *mine, step.sendBegin, step.sendEnd, sendBuffer);
        const size_t keep = step.keepEnd - step.keepBegin;
        receiveBuffer.resize(keep * bpp);
        check(MPI_Sendrecv(sendBuffer.data(), countOf(sendBuffer.size()), MPI_BYTE, step.partner,
                           kSwapTag, receiveBuffer.data(), countOf(receiveBuffer.size()),
                           MPI_BYTE, step.partner, kSwapTag, comm, MPI_STATUS_IGNORE),
              "swap");
        traffic.bytesSent += sendBuffer.size();
        traffic.bytesReceived += receiveBuffer.size();
        compositePixels(rule, planesOf(*mine, step.keepBegin, step.keepEnd),
                        packedPlanes(rule, receiveBuffer, keep), step.partnerIsLater);
    }
    const double t1 = MPI_Wtime();
    traffic.compositeMs += 1e3 * (t1 - t0);

    // The gather: every rank's final range to rank 0 (rank 0's own is already in place).
    std::vector<int> counts, offsets;
    std::vector<CompositePlan> plans;
    if (rank == 0) {
        int total = 0;
        for (int r = 0; r < size; ++r) {
            plans.push_back(r == 0 ? plan : compositePlan(size, r, pixels));
            const size_t n = r == 0 ? 0 : plans.back().finalEnd - plans.back().finalBegin;
            counts.push_back(countOf(n * bpp));
            offsets.push_back(total);
            total = countOf(size_t(total) + n * bpp);
        }
        receiveBuffer.resize(size_t(total));
    }
    if (rank == 0)
        sendBuffer.clear();
    else
        packPixels(rule, *mine, plan.finalBegin, plan.finalEnd, sendBuffer);
    check(MPI_Gatherv(sendBuffer.data(), countOf(sendBuffer.size()), MPI_BYTE,
                      receiveBuffer.data(), counts.data(), offsets.data(), MPI_BYTE, 0, comm),
          "gather");
    traffic.bytesSent += sendBuffer.size();
    if (rank != 0) {
        traffic.gatherMs += 1e3 * (MPI_Wtime() - t1);
        return nullptr;
    }
    for (int r = 1; r < size; ++r) {
        const size_t n = plans[size_t(r)].finalEnd - plans[size_t(r)].finalBegin;
        traffic.bytesReceived += n * bpp;
        unpackPixels(rule,
                     std::span<const std::byte>(receiveBuffer).subspan(size_t(offsets[size_t(r)]),
                                                                        n * bpp),
                     n, *mine, plans[size_t(r)].finalBegin);
    }
    traffic.gatherMs += 1e3 * (MPI_Wtime() - t1); // unpacking included
    return mine;
}

} // namespace rf::cli
