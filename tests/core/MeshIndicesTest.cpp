// firstIndexAtLeast: the first index that names no vertex, against a plain search.
#include "core/Values.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace rf {
namespace {

size_t plainSearch(const std::vector<uint32_t>& idx, size_t limit) {
    for (size_t i = 0; i < idx.size(); ++i)
        if (idx[i] >= limit)
            return i;
    return idx.size();
}

TEST(MeshIndices, FirstIndexAtLeastFindsTheFirstBadIndexAnywhere) {
    std::mt19937 rng(3);
    const size_t limit = 1000;
    std::uniform_int_distribution<uint32_t> good(0, uint32_t(limit - 1));
    // Block edges (4096 indices a block), a short tail, and a single index.
    for (const size_t n :
         {size_t(1), size_t(7), size_t(4095), size_t(4096), size_t(4097), size_t(3 * 4096 + 11)}) {
        std::vector<uint32_t> idx(n);
        for (uint32_t& v : idx)
            v = good(rng);
        EXPECT_EQ(firstIndexAtLeast(idx.data(), n, limit), n) << n << " good indices";
        for (const size_t at : {size_t(0), n / 2, n - 1, std::min(n - 1, size_t(4095)),
                                std::min(n - 1, size_t(4096))}) {
            std::vector<uint32_t> bad = idx;
            bad[at] = uint32_t(limit); // the first value that names no vertex
            if (at + 1 < n)
                bad[n - 1] = std::numeric_limits<uint32_t>::max(); // a later one too
            EXPECT_EQ(firstIndexAtLeast(bad.data(), n, limit), plainSearch(bad, limit))
                << "n " << n << ", bad at " << at;
            EXPECT_EQ(firstIndexAtLeast(bad.data(), n, limit), at) << "n " << n;
        }
    }
}

TEST(MeshIndices, FirstIndexAtLeastEdgeCases) {
    const std::vector<uint32_t> idx = {0, 5, std::numeric_limits<uint32_t>::max()};
    EXPECT_EQ(firstIndexAtLeast(idx.data(), 0, 1), 0u); // nothing to check
    EXPECT_EQ(firstIndexAtLeast(idx.data(), 3, 0), 0u); // no vertices: every index is bad
    EXPECT_EQ(firstIndexAtLeast(idx.data(), 3, 6), 2u);
    // More vertices than a 32-bit index can name: every index is good.
    EXPECT_EQ(firstIndexAtLeast(idx.data(), 3, size_t(1) << 33), 3u);
    EXPECT_EQ(firstIndexAtLeast(idx.data(), 3, size_t(std::numeric_limits<uint32_t>::max())), 2u);
}

} // namespace
} // namespace rf
