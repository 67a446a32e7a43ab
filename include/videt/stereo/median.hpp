#pragma once
// VSA stage 5a, median filter of the semi-dense map in quarter pixels (disparity_q.hpp): it
// cleans the matching noise before the fill.
#include <cstdint>

#include "videt/simd.hpp"
#include "videt/stereo/disparity_q.hpp"

namespace videt::stereo {

// Median of the window x window neighbourhood (borders replicated), unknown pixels counting as
// the smallest value: isolated matches (fewer than half the window known) are removed and holes
// that most of the window knows are closed. Rows [y_begin, y_end) of `out` are written.
// scratch: 3 * width values, used by the 3x3 kernel.
void median_filter_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                        std::int16_t* scratch, SimdLevel level = SimdLevel::best);

}  // namespace videt::stereo
