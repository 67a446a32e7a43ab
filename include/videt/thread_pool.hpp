#pragma once
// ThreadPool: a fixed set of persistent worker threads that run an indexed job in parallel.
// parallel_for(n, fn) calls fn(i) for every i in [0, n) and returns when all are done; the
// calling thread takes part, so a pool of size 1 runs everything inline. Exceptions thrown by
// fn are rethrown (the first one) in the caller. Nothing is allocated per call. Idle workers
// and the waiting caller spin for up to 200 us before they block: the stages of one frame
// follow each other within microseconds, and waking a blocked thread can take longer than a
// stage (tens to hundreds of microseconds on a virtual machine).
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace videt {

class ThreadPool {
public:
    // threads <= 0 means std::thread::hardware_concurrency().
    explicit ThreadPool(int threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return static_cast<int>(workers_.size()) + 1; }

    template <typename Fn>
    void parallel_for(int n, Fn&& fn) {
        if (n <= 0) return;
        if (workers_.empty() || n == 1) {
            for (int i = 0; i < n; ++i) fn(i);
            return;
        }
        // A reference wrapper keeps this allocation-free: std::function stores the pointer inline.
        auto call = [&fn](int i) { fn(i); };
        run(n, std::ref(call));
    }

    static int hardware_threads();

private:
    void run(int n, const std::function<void(int)>& job);
    void worker_loop();
    void execute_tasks(std::unique_lock<std::mutex>& lock);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    const std::function<void(int)>* job_ = nullptr;
    int task_count_ = 0;
    int next_task_ = 0;
    std::atomic<int> tasks_done_{0};
    std::atomic<std::size_t> generation_{0};  // changed under mutex_; read without it while spinning
    std::atomic<bool> stopping_{false};
    std::exception_ptr error_;
};

}  // namespace videt
