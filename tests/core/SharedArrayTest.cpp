// SharedArray: copies share one buffer, a write detaches only the array written to.
#include "core/SharedArray.h"

#include <gtest/gtest.h>

#include <numeric>
#include <span>
#include <thread>
#include <utility>
#include <vector>

namespace rf {
namespace {

SharedArray<int> iota(int n) {
    std::vector<int> v(static_cast<size_t>(n));
    std::iota(v.begin(), v.end(), 0);
    return SharedArray<int>(std::move(v));
}

TEST(SharedArray, CopiesShareTheBuffer) {
    const SharedArray<int> a = iota(1000);
    const SharedArray<int> b = a;
    EXPECT_TRUE(a.sharesWith(b));
    EXPECT_EQ(a.data(), b.data());
    EXPECT_EQ(a.useCount(), 2);
    EXPECT_EQ(a, b);
}

TEST(SharedArray, WritingACopyLeavesTheOriginal) {
    SharedArray<int> a = iota(10);
    const int* before = std::as_const(a).data();
    SharedArray<int> b = a;
    b[3] = 42; // detaches b
    EXPECT_FALSE(a.sharesWith(b));
    EXPECT_EQ(std::as_const(a).data(), before);
    EXPECT_EQ(std::as_const(a)[3], 3);
    EXPECT_EQ(std::as_const(b)[3], 42);
    b.push_back(10);
    EXPECT_EQ(a.size(), 10u);
    EXPECT_EQ(b.size(), 11u);
    // Every other element of b is still a copy of a's.
    for (size_t i = 0; i < 10; ++i) {
        if (i != 3) {
            EXPECT_EQ(std::as_const(b)[i], std::as_const(a)[i]);
        }
    }
}

TEST(SharedArray, TheOnlyOwnerWritesInPlace) {
    SharedArray<int> a = iota(100);
    const int* before = std::as_const(a).data();
    a[0] = 7;
    a.mutableData()[1] = 8;
    EXPECT_EQ(std::as_const(a).data(), before); // taken over, not copied
    {
        SharedArray<int> b = a;
        EXPECT_NE(a.mutableData(), std::as_const(b).data()); // shared: copied
    }
    const int* detached = std::as_const(a).data();
    a[2] = 9; // b is gone: a owns its copy again
    EXPECT_EQ(std::as_const(a).data(), detached);
}

TEST(SharedArray, ConstReadsNeverDetach) {
    const SharedArray<int> a = iota(50);
    SharedArray<int> b = a;
    const SharedArray<int>& view = b;
    long sum = 0;
    for (int x : view)
        sum += x;
    sum += view[10] + view.front() + view.back() + long(view.size());
    const std::vector<int>& asVector = view;
    std::span<const int> asSpan = view;
    EXPECT_EQ(asVector.size(), 50u);
    EXPECT_EQ(asSpan.data(), a.data());
    EXPECT_GT(sum, 0);
    EXPECT_TRUE(a.sharesWith(b));
}

TEST(SharedArray, EmptyAndClear) {
    SharedArray<int> e;
    EXPECT_TRUE(e.empty());
    EXPECT_EQ(std::as_const(e).data(), nullptr);
    EXPECT_EQ(std::as_const(e).begin(), std::as_const(e).end());
    EXPECT_TRUE(e.vec().empty());
    SharedArray<int> a = iota(5), b = a;
    b.clear();
    EXPECT_TRUE(b.empty());
    EXPECT_EQ(a.size(), 5u);
    b.assign(3, 1);
    EXPECT_EQ(b, std::vector<int>({1, 1, 1}));
    EXPECT_EQ(a.size(), 5u);
}

TEST(SharedArray, InsertAppendAndResize) {
    SharedArray<int> a = {1, 2, 3};
    SharedArray<int> b = a;
    b.insert(std::as_const(b).end(), {4, 5}); // a position read before the detach
    b.insert(b.begin(), 0);
    EXPECT_EQ(b, std::vector<int>({0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(a, std::vector<int>({1, 2, 3}));
    SharedArray<int> c;
    c.append(a); // nothing to concatenate to: shared
    EXPECT_TRUE(c.sharesWith(a));
    c.append(a);
    EXPECT_EQ(c, std::vector<int>({1, 2, 3, 1, 2, 3}));
    EXPECT_EQ(a, std::vector<int>({1, 2, 3}));
    SharedArray<int> d = a;
    d.resize(3); // same size: no write, still shared
    EXPECT_TRUE(d.sharesWith(a));
    d.resize(5, 9);
    EXPECT_EQ(d, std::vector<int>({1, 2, 3, 9, 9}));
    EXPECT_EQ(a.size(), 3u);
}

// Each test uses its own element type, so that the pools (one per type) start empty.
struct Cell {
    int64_t a, b;
};
struct Tile {
    int32_t v;
};

TEST(SharedArrayRecycled, ABufferLetGoIsReusedForTheSameSizeOnly) {
    const Cell* first = nullptr;
    {
        SharedArray<Cell> a = SharedArray<Cell>::recycled(1000);
        ASSERT_EQ(a.size(), 1000u);
        Cell* w = a.mutableData();
        for (size_t i = 0; i < a.size(); ++i)
            w[i] = Cell{int64_t(i), -int64_t(i)};
        first = std::as_const(a).data();
        SharedArray<Cell> b = a; // shared: nothing returns to the pool yet
        a.clear();
        const SharedArray<Cell> c = SharedArray<Cell>::recycled(1000);
        EXPECT_NE(c.data(), first) << "a buffer still read by b was handed out";
        EXPECT_EQ(b[999].a, 999);
    } // b and c let go: both kept
    const SharedArray<Cell> other = SharedArray<Cell>::recycled(999);
    EXPECT_EQ(other.size(), 999u);
    EXPECT_NE(other.data(), first);
    SharedArray<Cell> again = SharedArray<Cell>::recycled(1000);
    EXPECT_EQ(again.size(), 1000u);
    // One of the two kept buffers of 1000, the one written above or c's.
    const SharedArray<Cell> again2 = SharedArray<Cell>::recycled(1000);
    EXPECT_TRUE(again.data() == first || again2.data() == first);
    // A recycled buffer written through mutableData is the array's own: no copy.
    const Cell* before = std::as_const(again).data();
    again.mutableData()[0] = Cell{7, 7};
    EXPECT_EQ(std::as_const(again).data(), before);
    EXPECT_EQ(SharedArray<Cell>::recycled(0).size(), 0u);
}

TEST(SharedArrayRecycled, ThreadsTakeAndReleaseWithoutSharingABuffer) {
    // Every thread writes its id into a recycled array and checks it is still there: a buffer
    // handed to two owners at once would show the other thread's id.
    std::vector<std::thread> threads;
    std::vector<int> wrong(4, 0);
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([t, &wrong] {
            for (int round = 0; round < 200; ++round) {
                SharedArray<Tile> a = SharedArray<Tile>::recycled(size_t(64 + round % 3));
                Tile* w = a.mutableData();
                for (size_t i = 0; i < a.size(); ++i)
                    w[i] = Tile{t};
                std::this_thread::yield();
                for (size_t i = 0; i < a.size(); ++i)
                    wrong[size_t(t)] += std::as_const(a)[i].v != t ? 1 : 0;
            }
        });
    for (std::thread& th : threads)
        th.join();
    EXPECT_EQ(wrong, std::vector<int>(4, 0));
}

} // namespace
} // namespace rf
