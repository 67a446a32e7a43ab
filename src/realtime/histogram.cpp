// FixedHistogram's quantiles.
#include "videt/realtime/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace videt::realtime {

double FixedHistogram::quantile(double q) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::int64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
    std::int64_t seen = 0;
    for (std::size_t i = 0; i < counts_.size(); ++i) {
        seen += counts_[i];
        if (seen >= std::max<std::int64_t>(rank, 1)) return std::min(max_, (static_cast<double>(i) + 1.0) * bin_width_);
    }
    return max_;
}

}  // namespace videt::realtime
