// rasterflow_bench_composite (under mpirun): the sort-last composite alone, time and bytes per
// rank for each image size, against the binary-swap cost model.
//   mpirun -np N build/bin/rasterflow_bench_composite [--sizes 640x480,1920x1080] [--repeat R]
// Each rank fills a framebuffer with its own pseudo-random fragments (half the pixels covered,
// depths in [0, 1)), composites it with apps/MpiComposite as `rasterflow run` does, and rank 0
// prints one markdown row per rank and size: median composite and gather milliseconds over R
// repeats, bytes sent and received, the model's bytes and measured / model.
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

// The model's bytes of rank `rank` of `ranks` for s = pixels × bytes per pixel (see README,
// "Rendering on several machines").
void modelBytes(int ranks, int rank, double s, double& sent, double& received) {
    const int p = int(std::bit_floor(unsigned(ranks)));
    const int extra = ranks - p;
    sent = received = 0;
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
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--sizes")
            sizesText = argv[i + 1];
        else if (a == "--repeat")
            repeat = std::max(1, std::atoi(argv[i + 1]));
    }
    const std::vector<Size> sizes = parseSizes(sizesText);
    if (sizes.empty()) {
        if (rank == 0)
            std::fprintf(stderr, "error: --sizes expects WxH[,WxH...], got %s\n", sizesText.c_str());
        MPI_Finalize();
        return 2;
    }
    const rf::CompositeRule rule; // the z-buffer's less, depth writes
    if (rank == 0)
        std::printf("| ranks | image | rank | composite ms | gather ms | bytes sent | bytes "
                    "received | model sent | model received | measured / model |\n"
                    "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const Size& size : sizes) {
        auto piece = std::make_shared<rf::Framebuffer>(size.width, size.height);
        rf::Framebuffer& fb = *piece;
        std::mt19937 rng(uint32_t(1234 + rank));
        std::uniform_real_distribution<double> depth(0.0, 1.0);
        for (size_t i = 0; i < fb.depth.size(); ++i)
            if (rng() % 2) {
                fb.depth[i] = depth(rng);
                fb.primId[i] = int32_t(rank * 1000 + int(i % 1000));
                fb.color[i] = rf::Vec3f(float(rank) / float(ranks), 0.5f, 0.25f);
            }
        std::vector<double> compositeMs, gatherMs;
        rf::cli::CompositeTraffic last;
        for (int k = 0; k < repeat; ++k) {
            MPI_Barrier(MPI_COMM_WORLD);
            rf::cli::CompositeTraffic t;
            rf::cli::compositeOverRanks(MPI_COMM_WORLD, piece, rule, t);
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
        const double s = double(fb.depth.size()) * double(rf::compositeBytesPerPixel(rule));
        for (int r = 0; r < ranks; ++r) {
            double sent = 0, received = 0;
            modelBytes(ranks, r, s, sent, received);
            const double* m = &rows[size_t(4 * r)];
            const double model = sent + received, measured = m[2] + m[3];
            std::printf("| %d | %dx%d | %d | %.2f | %.2f | %.0f | %.0f | %.0f | %.0f | %s |\n",
                        ranks, size.width, size.height, r, m[0], m[1], m[2], m[3], sent, received,
                        model > 0 ? std::to_string(measured / model).substr(0, 6).c_str() : "-");
        }
        std::fflush(stdout);
    }
    MPI_Finalize();
    return 0;
}
