#pragma once
// VSA stage 5c, final smoothing of the dense map in quarter pixels (disparity_q.hpp): a
// separable median after the fill.
#include <cstdint>

#include "videt/simd.hpp"
#include "videt/stereo/disparity_q.hpp"

namespace videt::stereo {

// A separable median of `window` taps (odd, 3..15; 0 or 1: copy), borders replicated — the
// vertical pass over rows [y_begin, y_end) into `out`, then the horizontal pass. It levels the
// row-to-row streaks that a scanline fill leaves and the residual matching noise, while a
// straight depth edge (a step) passes through a median unchanged.
// scratch: horizontal_median_scratch(width, window) values.
void vertical_median_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                          SimdLevel level = SimdLevel::best);
void horizontal_median_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                            std::int16_t* scratch, SimdLevel level = SimdLevel::best);
constexpr int horizontal_median_scratch(int width, int window) { return 3 * width + 3 * window + 8; }

}  // namespace videt::stereo
