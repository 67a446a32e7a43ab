#pragma once
// TraceRing: a single-producer single-consumer ring of trace rows, haptic thread → the writer,
// of fixed capacity (push() never allocates and never waits; a full ring refuses the row).
#include <atomic>
#include <cstddef>
#include <vector>

#include "videt/haptics/session/trace.hpp"

namespace videt::pipeline {

class TraceRing {
public:
    explicit TraceRing(std::size_t capacity) : rows_(capacity) {}
    bool push(const haptics::TraceRow& row) {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_.load(std::memory_order_acquire) >= rows_.size()) return false;
        rows_[head % rows_.size()] = row;
        head_.store(head + 1, std::memory_order_release);
        return true;
    }
    template <typename Fn>
    void drain(Fn&& fn) {
        const std::size_t head = head_.load(std::memory_order_acquire);
        std::size_t tail = tail_.load(std::memory_order_relaxed);
        for (; tail != head; ++tail) fn(rows_[tail % rows_.size()]);
        tail_.store(tail, std::memory_order_release);
    }

private:
    std::vector<haptics::TraceRow> rows_;
    std::atomic<std::size_t> head_{0}, tail_{0};
};

}  // namespace videt::pipeline
