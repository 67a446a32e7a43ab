#pragma once
// Rows [y_begin, y_end) of `in` copied to `out` (same size): what a filter of one tap does.
#include <algorithm>

#include "videt/stereo/disparity_q.hpp"

namespace videt::stereo {

inline void copy_rows(const DisparityQ& in, int y_begin, int y_end, DisparityQ& out) {
    for (int y = y_begin; y < y_end; ++y) std::copy(in.row(y), in.row(y) + in.width(), out.row(y));
}

}  // namespace videt::stereo
