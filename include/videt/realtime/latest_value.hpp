#pragma once
// LatestValue<T>: lock-free "latest wins" publication from one writer thread to one reader
// thread (a triple buffer). The writer fills write_slot() and publish()es it; the reader calls
// refresh() and then reads read_slot(), which stays its own (never touched by the writer) until
// its next refresh(). Neither side ever waits for the other, and nothing is allocated after
// construction: the three slots are built once and reused. A value published before the reader
// took the previous one replaces it (publish() says so: the caller counts it as dropped).
#include <atomic>
#include <cstdint>

namespace videt::realtime {

template <typename T>
class LatestValue {
public:
    LatestValue() = default;
    template <typename Make>
    explicit LatestValue(Make&& make) : slots_{make(), make(), make()} {}
    LatestValue(const LatestValue&) = delete;
    LatestValue& operator=(const LatestValue&) = delete;

    // Writer side. The slot the writer fills next; its contents are whatever it held before
    // (reuse its storage).
    T& write_slot() { return slots_[back_]; }
    // Makes the write slot the latest value. Returns true when the previous latest value had
    // not been taken by the reader (it is replaced, never seen).
    bool publish() {
        const std::uint8_t previous = state_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
        back_ = previous & kIndex;
        return (previous & kFresh) != 0;
    }

    // Reader side. Takes the latest value if one was published since the last refresh();
    // returns whether it did. read_slot() is the reader's current value (the first slot,
    // default-made, before anything was published).
    bool refresh() {
        if ((state_.load(std::memory_order_acquire) & kFresh) == 0) return false;
        const std::uint8_t previous = state_.exchange(front_, std::memory_order_acq_rel);
        front_ = previous & kIndex;
        return true;
    }
    const T& read_slot() const { return slots_[front_]; }
    T& read_slot() { return slots_[front_]; }
    // Whether a value is waiting for the reader (either thread may ask).
    bool fresh() const { return (state_.load(std::memory_order_acquire) & kFresh) != 0; }

    // Every slot (i < kSlots), for set-up and tear-down while neither thread runs.
    static constexpr int kSlots = 3;
    T& slot(int i) { return slots_[i]; }

private:
    static constexpr std::uint8_t kIndex = 3;
    static constexpr std::uint8_t kFresh = 4;
    T slots_[kSlots]{};
    std::uint8_t front_ = 0;                 // reader's
    std::uint8_t back_ = 2;                  // writer's
    std::atomic<std::uint8_t> state_{1};     // middle slot index | fresh flag
};

}  // namespace videt::realtime
