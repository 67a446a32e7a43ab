#include "videt/thread_pool.hpp"

#include <algorithm>
#include <chrono>

namespace videt {
namespace {

// Busy-waits until done() or for at most 200 us; returns done().
template <class Done>
bool spin_until(Done&& done) {
    using Clock = std::chrono::steady_clock;
    const auto until = Clock::now() + std::chrono::microseconds(200);
    for (int i = 1;; ++i) {
        if (done()) return true;
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        if (i % 64 == 0 && Clock::now() > until) return done();
    }
}

}  // namespace

int ThreadPool::hardware_threads() {
    return std::max(1u, std::thread::hardware_concurrency());
}

ThreadPool::ThreadPool(int threads) {
    if (threads <= 0) threads = hardware_threads();
    workers_.reserve(static_cast<std::size_t>(threads - 1));
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
}

void ThreadPool::execute_tasks(std::unique_lock<std::mutex>& lock) {
    // Runs tasks of the current job until none is left; `lock` is held on entry and exit
    // and released while a task runs.
    while (next_task_ < task_count_) {
        const int task = next_task_++;
        const auto* job = job_;
        lock.unlock();
        try {
            (*job)(task);
        } catch (...) {
            std::lock_guard relock(mutex_);
            if (!error_) error_ = std::current_exception();
        }
        lock.lock();
        if (++tasks_done_ == task_count_) done_.notify_all();
    }
}

void ThreadPool::worker_loop() {
    std::unique_lock lock(mutex_);
    std::size_t seen = 0;  // generation_ at construction: a job posted before this thread starts still runs here
    for (;;) {
        if (!stopping_ && generation_ == seen) {
            lock.unlock();
            spin_until([&] { return stopping_ || generation_ != seen; });
            lock.lock();
        }
        wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
        execute_tasks(lock);
    }
}

void ThreadPool::run(int n, const std::function<void(int)>& job) {
    std::unique_lock lock(mutex_);
    job_ = &job;
    task_count_ = n;
    next_task_ = 0;
    tasks_done_ = 0;
    error_ = nullptr;
    ++generation_;
    wake_.notify_all();
    execute_tasks(lock);
    if (tasks_done_ != n) {
        lock.unlock();
        spin_until([&] { return tasks_done_ == n; });
        lock.lock();
    }
    done_.wait(lock, [&] { return tasks_done_ == task_count_; });
    job_ = nullptr;
    task_count_ = 0;
    next_task_ = 0;
    if (error_) {
        auto e = error_;
        error_ = nullptr;
        std::rethrow_exception(e);
    }
}

}  // namespace videt
