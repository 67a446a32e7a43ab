#pragma once
// FixedHistogram: a histogram of fixed bins over [0, bins · bin_width), in the caller's units
// (ms for the pipeline's times). add() is O(1) and never allocates — fit for the haptic loop and
// a device's I/O thread; values past the range go to the last bin (max() stays exact).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace videt::realtime {

class FixedHistogram {
public:
    FixedHistogram(double bin_width, int bins) : bin_width_(bin_width), counts_(static_cast<std::size_t>(bins), 0) {}
    void add(double value) {
        if (!(value >= 0.0)) value = 0.0;
        const double b = value / bin_width_;
        const std::size_t i = b < static_cast<double>(counts_.size() - 1) ? static_cast<std::size_t>(b) : counts_.size() - 1;
        ++counts_[i];
        ++count_;
        sum_ += value;
        if (value > max_) max_ = value;
    }
    std::int64_t count() const { return count_; }
    double max() const { return max_; }
    double mean() const { return count_ ? sum_ / count_ : 0.0; }
    // The q-quantile (q in [0, 1]) to within one bin (the bin's upper edge, capped at max()); 0 when empty.
    double quantile(double q) const;

private:
    double bin_width_;
    std::vector<std::int64_t> counts_;
    std::int64_t count_ = 0;
    double sum_ = 0.0;
    double max_ = 0.0;
};

}  // namespace videt::realtime
