// rasterflow_bench_composite (under mpirun): the sort-last composite alone, time and bytes per
// rank for each image size, against the cost model of the sparse binary swap.
//   mpirun -np N build/bin/rasterflow_bench_composite [--sizes 640x480,1920x1080] [--repeat R]
//          [--coverage F]
// Each rank fills a framebuffer with its own pseudo-random fragments (each pixel covered with
// probability F, default 0.5; depths in [0, 1)), composites it in place with apps/MpiComposite
// as `rasterflow run` does, and rank 0 prints one markdown row per rank and size: median
// composite and gather milliseconds over R repeats, bytes sent and received, the model's bytes
// (from every piece's coverage, see modelBytes), measured / model and the dense bound (every
// pixel at full width). Exit 1 when a measured count differs from the model's.
#include "apps/MpiComposite.h"

#include <mpi.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

struct Size {
    int width, height;
};

std::vector<Size> parseSizes(const std::string& text) {
    std::vector<Size> sizes;
    size_t from = 0;
    while (from < text.size()) {
        const size_t comma = std::min(text.find(',', from), text.size());
        const std::string part = text.substr(from, comma - from);
        const size_t x = part.find('x');
        if (x == std::string::npos)
            return {};
        sizes.push_back({std::atoi(part.substr(0, x).c_str()), std::atoi(part.substr(x + 1).c_str())});
        if (sizes.back().width <= 0 || sizes.back().height <= 0)
            return {};
        from = comma + 1;
    }
    return sizes;
}

double medianOf(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Rank `rank`'s piece: pixel i covered with probability `coverage`, at a random depth.
rf::Framebuffer makePiece(int rank, int ranks, const Size& size, double coverage) {
    rf::Framebuffer fb(size.width, size.height);
    std::mt19937 rng(uint32_t(1234 + rank));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (size_t i = 0; i < fb.depth.size(); ++i)
        if (unit(rng) < coverage) {
            fb.depth[i] = unit(rng);
            fb.primId[i] = int32_t(rank * 1000 + int(i % 1000));
            fb.color[i] = rf::Vec3f(float(rank) / float(ranks), 0.5f, 0.25f);
        }
    return fb;
}

struct Bytes {
    double sent = 0, received = 0;
};

// The sparse model, from the pieces' coverage alone: a message for a run of n pixels of which
// c are covered is 8·⌈n/64⌉ + c·b bytes (mask, then the covered pixels). A rank's coverage grows
// as it composites: after the fold and each round its kept range is covered where it or its
// partner covered it. Rank 0 receives every other swapping rank's final range.
std::vector<Bytes> modelBytes(std::vector<std::vector<uint8_t>> covered, size_t b) {
    const int ranks = int(covered.size());
    const size_t pixels = covered.empty() ? 0 : covered[0].size();
    std::vector<Bytes> bytes(static_cast<size_t>(ranks));
    if (ranks == 1)
        return bytes;
    auto message = [&](int r, size_t begin, size_t end) {
        size_t c = 0;
        for (size_t i = begin; i < end; ++i)
            c += covered[size_t(r)][i];
        return double((end - begin + 63) / 64 * 8 + c * b);
    };
    auto merge = [&](int into, int from, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i)
            covered[size_t(into)][i] |= covered[size_t(from)][i];
    };
    std::vector<rf::CompositePlan> plans;
    for (int r = 0; r < ranks; ++r)
        plans.push_back(rf::compositePlan(ranks, r, pixels));
    for (int r = 0; r < ranks; ++r)
        if (const int to = plans[size_t(r)].foldTo; to >= 0) {
            const double m = message(r, 0, pixels);
            bytes[size_t(r)].sent += m;
            bytes[size_t(to)].received += m;
            merge(to, r, 0, pixels);
        }
    for (size_t k = 0; k < plans[0].rounds.size(); ++k) {
        // What each rank sends this round, before any of them merges (a rank merges into the
        // range it keeps, which it does not send).
        for (int r = 0; r < ranks; ++r)
            if (k < plans[size_t(r)].rounds.size()) {
                const rf::CompositeStep& s = plans[size_t(r)].rounds[k];
                const double m = message(r, s.sendBegin, s.sendEnd);
                bytes[size_t(r)].sent += m;
                bytes[size_t(s.partner)].received += m;
            }
        for (int r = 0; r < ranks; ++r)
            if (k < plans[size_t(r)].rounds.size()) {
                const rf::CompositeStep& s = plans[size_t(r)].rounds[k];
                merge(r, s.partner, s.keepBegin, s.keepEnd);
            }
    }
    for (int r = 1; r < ranks; ++r)
        if (plans[size_t(r)].foldTo < 0) {
            const double m = message(r, plans[size_t(r)].finalBegin, plans[size_t(r)].finalEnd);
            bytes[size_t(r)].sent += m;
            bytes[0].received += m;
        }
    return bytes;
}

// The dense bound of rank `rank` of `ranks` for s = pixels × bytes per pixel: every pixel of
// every message at full width (see README, "Rendering on several machines").
void denseBytes(int ranks, int rank, double s, double& sent, double& received) {
    const int p = int(std::bit_floor(unsigned(ranks)));
    const int extra = ranks - p;
    sent = received = 0;
    if (ranks == 1)
        return;
    if (rank < 2 * extra && rank % 2) {
        sent = s; // folded into rank − 1
        return;
    }
    if (rank < 2 * extra)
        received += s;
    sent += s * (1.0 - 1.0 / p);
    received += s * (1.0 - 1.0 / p);
    if (rank == 0)
        received += s * (1.0 - 1.0 / p); // the gather of the other P − 1 pieces
    else
        sent += s / p;
}

} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    std::string sizesText = "640x480,1280x720,1920x1080,3840x2160";
    int repeat = 5;
    double coverage = 0.5;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--sizes")
            sizesText = argv[i + 1];
        else if (a == "--repeat")
            repeat = std::max(1, std::atoi(argv[i + 1]));
        else if (a == "--coverage")
            coverage = std::clamp(std::atof(argv[i + 1]), 0.0, 1.0);
    }
    const std::vector<Size> sizes = parseSizes(sizesText);
    if (sizes.empty()) {
        if (rank == 0)
            std::fprintf(stderr, "error: --sizes expects WxH[,WxH...], got %s\n", sizesText.c_str());
        MPI_Finalize();
        return 2;
    }
    const rf::CompositeRule rule; // the z-buffer's less, depth writes
    const size_t b = rf::compositeBytesPerPixel(rule);
    if (rank == 0)
        std::printf("| ranks | image | coverage | rank | composite ms | gather ms | bytes sent | "
                    "bytes received | model sent | model received | measured / model | dense "
                    "sent | dense received |\n"
                    "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    int status = 0;
    for (const Size& size : sizes) {
        const rf::Framebuffer piece = makePiece(rank, ranks, size, coverage);
        std::vector<double> compositeMs, gatherMs;
        rf::cli::CompositeTraffic last;
        for (int k = 0; k < repeat; ++k) {
            // A fresh piece each time, its pages written as the raster writes them.
            auto work = std::make_shared<rf::Framebuffer>(piece);
            MPI_Barrier(MPI_COMM_WORLD);
            rf::cli::CompositeTraffic t;
            rf::cli::compositeOverRanksInPlace(MPI_COMM_WORLD, std::move(work), rule, t);
            compositeMs.push_back(t.compositeMs);
            gatherMs.push_back(t.gatherMs);
            last = t;
        }
        double row[4] = {medianOf(compositeMs), medianOf(gatherMs), double(last.bytesSent),
                         double(last.bytesReceived)};
        std::vector<double> rows(rank == 0 ? size_t(4 * ranks) : 0);
        MPI_Gather(row, 4, MPI_DOUBLE, rows.data(), 4, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        if (rank != 0)
            continue;
        std::vector<std::vector<uint8_t>> covered;
        for (int r = 0; r < ranks; ++r) {
            const rf::Framebuffer fb = r == 0 ? piece : makePiece(r, ranks, size, coverage);
            covered.emplace_back(fb.primId.size());
            for (size_t i = 0; i < fb.primId.size(); ++i)
                covered.back()[i] = fb.primId[i] >= 0;
        }
        const std::vector<Bytes> model = modelBytes(std::move(covered), b);
        const double s = double(piece.depth.size()) * double(b);
        for (int r = 0; r < ranks; ++r) {
            double denseSent = 0, denseReceived = 0;
            denseBytes(ranks, r, s, denseSent, denseReceived);
            const double* m = &rows[size_t(4 * r)];
            const Bytes& e = model[size_t(r)];
            if (m[2] != e.sent || m[3] != e.received)
                status = 1;
            const double total = e.sent + e.received, measured = m[2] + m[3];
            std::printf("| %d | %dx%d | %.2f | %d | %.2f | %.2f | %.0f | %.0f | %.0f | %.0f | %s | "
                        "%.0f | %.0f |\n",
                        ranks, size.width, size.height, coverage, r, m[0], m[1], m[2], m[3], e.sent,
                        e.received,
                        total > 0 ? std::to_string(measured / total).substr(0, 6).c_str() : "-",
                        denseSent, denseReceived);
        }
        std::fflush(stdout);
    }
    if (rank == 0 && status)
        std::fprintf(stderr, "error: measured bytes differ from the model's\n");
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Finalize();
    return status;
}
