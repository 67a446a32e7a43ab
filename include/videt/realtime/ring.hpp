#pragma once
// SpscRing<T>: a single-producer single-consumer ring of fixed capacity (the haptic thread → the
// trace writer): push() never allocates and never waits — a full ring refuses the value — and
// drain() hands the consumer every value pushed so far, in order.
#include <atomic>
#include <cstddef>
#include <vector>

namespace videt::realtime {

template <typename T>
class SpscRing {
public:
    explicit SpscRing(std::size_t capacity) : values_(capacity) {}
    bool push(const T& value) {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_.load(std::memory_order_acquire) >= values_.size()) return false;
        values_[head % values_.size()] = value;
        head_.store(head + 1, std::memory_order_release);
        return true;
    }
    template <typename Fn>
    void drain(Fn&& fn) {
        const std::size_t head = head_.load(std::memory_order_acquire);
        std::size_t tail = tail_.load(std::memory_order_relaxed);
        for (; tail != head; ++tail) fn(values_[tail % values_.size()]);
        tail_.store(tail, std::memory_order_release);
    }

private:
    std::vector<T> values_;
    std::atomic<std::size_t> head_{0}, tail_{0};
};

}  // namespace videt::realtime
