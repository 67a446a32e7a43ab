#include "videt/thread_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>
#include <stdexcept>
#include <vector>

using videt::ThreadPool;

TEST(ThreadPool, RunsEveryIndexExactlyOnce) {
    for (int threads : {1, 2, 3, 8}) {
        ThreadPool pool(threads);
        EXPECT_EQ(pool.size(), threads);
        for (int n : {0, 1, 2, 7, 100, 1000}) {
            std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
            pool.parallel_for(n, [&](int i) { hits[static_cast<std::size_t>(i)]++; });
            for (int i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << threads << " " << n;
        }
    }
}

TEST(ThreadPool, IsReusableManyTimes) {
    ThreadPool pool(4);
    std::atomic<long> sum{0};
    for (int round = 0; round < 2000; ++round) pool.parallel_for(5, [&](int i) { sum += i; });
    EXPECT_EQ(sum.load(), 2000L * 10);
}

TEST(ThreadPool, RethrowsTheTaskException) {
    ThreadPool pool(3);
    EXPECT_THROW(pool.parallel_for(10, [](int i) { if (i == 7) throw std::runtime_error("boom"); }),
                 std::runtime_error);
    // The pool still works afterwards.
    std::atomic<int> count{0};
    pool.parallel_for(10, [&](int) { count++; });
    EXPECT_EQ(count.load(), 10);
}

TEST(ThreadPool, UsesMoreThanOneThreadWhenGiven) {
    ThreadPool pool(2);
    std::atomic<int> inside{0};
    std::atomic<int> max_inside{0};
    pool.parallel_for(2, [&](int) {
        int now = ++inside;
        int prev = max_inside.load();
        while (now > prev && !max_inside.compare_exchange_weak(prev, now)) {}
        // Wait (bounded) for the other task to arrive, proving both run at once.
        for (int spin = 0; spin < 200000000 && inside.load() < 2; ++spin) {}
        --inside;
    });
    EXPECT_EQ(max_inside.load(), 2);
}

TEST(ThreadPool, WakesWorkersThatStoppedSpinning) {
    // Idle workers spin for 200 us, then block: jobs posted after longer pauses still run on
    // every thread, and a pool destroyed while its workers block or spin joins them.
    ThreadPool pool(3);
    for (int round = 0; round < 5; ++round) {
        std::this_thread::sleep_for(std::chrono::milliseconds(round % 2 == 0 ? 5 : 0));
        std::vector<std::atomic<int>> hits(64);
        pool.parallel_for(64, [&](int i) { hits[static_cast<std::size_t>(i)]++; });
        for (auto& h : hits) ASSERT_EQ(h.load(), 1) << "round " << round;
    }
    { ThreadPool spinning(2); spinning.parallel_for(2, [](int) {}); }  // destroyed mid-spin
    {
        ThreadPool blocked(2);
        blocked.parallel_for(2, [](int) {});
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

TEST(ThreadPool, EveryWorkerTakesPartAfterBlocking) {
    // Each task waits until as many distinct threads as the pool has have entered a task:
    // only a pool that wakes its blocked workers gets there (a caller running every task itself
    // never does). The wait is bounded so that a broken pool fails instead of hanging.
    constexpr int kThreads = 4;
    ThreadPool pool(kThreads);
    for (int round = 0; round < 3; ++round) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));  // workers stop spinning and block
        std::mutex m;
        std::condition_variable all_in;
        std::set<std::thread::id> seen;
        pool.parallel_for(kThreads, [&](int) {
            std::unique_lock lock(m);
            seen.insert(std::this_thread::get_id());
            all_in.notify_all();
            all_in.wait_for(lock, std::chrono::seconds(10), [&] { return static_cast<int>(seen.size()) == kThreads; });
        });
        EXPECT_EQ(static_cast<int>(seen.size()), kThreads) << "round " << round;
    }
}
