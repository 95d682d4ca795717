#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bixels/parallel.hpp"

using namespace bixels;

namespace {

// Every worker waits until all have arrived: true when they did within 20 s, which they
// do only if they run at once.
bool barrier_of(int workers) {
    std::atomic<int> arrived{0};
    std::atomic<bool> met{true};
    parallel_for(0, std::size_t(workers), workers, 1, [&](std::size_t, std::size_t) {
        ++arrived;
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (arrived.load() < workers)
            if (std::chrono::steady_clock::now() > give_up) {
                met = false;
                return;
            } else {
                std::this_thread::yield();
            }
    });
    return met;
}

}  // namespace

TEST(Parallel, CoversTheRangeOnceAndRethrows) {
    std::vector<std::atomic<int>> hits(1000);
    parallel_for(0, hits.size(), 4, 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) ++hits[i];
    });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
    EXPECT_THROW(parallel_for(0, 100, 3, 1, [](std::size_t b, std::size_t) {
                     if (b > 0) throw std::runtime_error("worker");
                 }),
                 std::runtime_error);
}

TEST(Parallel, NestedCallsRunSerially) {
    std::atomic<int> inner_threads{0};
    parallel_for(0, 4, 4, 1, [&](std::size_t, std::size_t) {
        inner_threads += resolve_threads(0);
        parallel_for(0, 10, 8, 1, [](std::size_t, std::size_t) {});
    });
    EXPECT_EQ(inner_threads.load(), 4);  // each worker sees one thread
}

TEST(Parallel, WorkersThatWaitOnEachOtherRunAtOnceEvenForTwoCallers) {
    for (int round = 0; round < 20; ++round) {
        bool other_met = false;
        std::thread other([&] { other_met = barrier_of(5); });
        EXPECT_TRUE(barrier_of(5));
        other.join();
        EXPECT_TRUE(other_met);
    }
}

TEST(Parallel, DynamicCoversTheRangeOnceInChunksAndRethrows) {
    for (std::size_t chunk : {1, 3, 7, 64, 5000}) {
        std::vector<std::atomic<int>> hits(1000);
        parallel_for_dynamic(10, hits.size(), 3, chunk, [&](std::size_t b, std::size_t e) {
            EXPECT_LE(e - b, chunk);
            EXPECT_EQ((b - 10) % chunk, 0u);
            for (std::size_t i = b; i < e; ++i) ++hits[i];
        });
        for (std::size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i].load(), i < 10 ? 0 : 1) << i;
    }
    EXPECT_THROW(parallel_for_dynamic(0, 100, 3, 4, [](std::size_t b, std::size_t) {
                     if (b == 40) throw std::runtime_error("worker");
                 }),
                 std::runtime_error);
}

TEST(Parallel, DynamicHandsTheRestToAFreeThreadWhileOneChunkIsSlow) {
    // The first chunk finishes only once every other has: a static split would leave some
    // of them to its own thread, behind it, and the wait would give up.
    constexpr std::size_t kChunks = 40;
    std::atomic<std::size_t> done{0};
    std::atomic<bool> waited_out{false};
    parallel_for_dynamic(0, kChunks, 2, 1, [&](std::size_t b, std::size_t) {
        if (b == 0) {
            const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
            while (done.load() < kChunks - 1)
                if (std::chrono::steady_clock::now() > give_up) {
                    waited_out = true;
                    break;
                } else {
                    std::this_thread::yield();
                }
        }
        ++done;
    });
    EXPECT_FALSE(waited_out.load());
    EXPECT_EQ(done.load(), kChunks);
}
