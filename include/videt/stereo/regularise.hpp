#pragma once
// VSA stage 5, regularisation of a semi-dense disparity map in quarter pixels (int16,
// kInvalidDisparity where unknown): a median filter to clean noise, then propagation of the
// known disparities into unmatched pixels under a disparity-gradient constraint.
#include <cstdint>

#include "videt/image.hpp"
#include "videt/simd.hpp"

namespace videt::stereo {

using DisparityQ = Image<std::int16_t>;  // disparity in quarter pixels
inline constexpr std::int16_t kInvalidDisparity = -1;

// Median of the window x window neighbourhood (borders replicated), unknown pixels counting as
// the smallest value: isolated matches (fewer than half the window known) are removed and holes
// that most of the window knows are closed. Rows [y_begin, y_end) of `out` are written.
// scratch: 3 * width values, used by the 3x3 kernel.
void median_filter_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                        std::int16_t* scratch, SimdLevel level = SimdLevel::best);

// Fills the unknown runs of one row. A run between known values dl and dr is interpolated
// linearly when the disparity gradient |dr - dl| / (run length + 1) is at most max_gradient
// (px per px): a surface seen through a hole. Otherwise it lies across a depth jump — an
// occlusion — and takes the background (smaller) disparity. A run touching the row's end takes
// its one known neighbour. A row with no known pixel is left unknown.
void fill_row(std::int16_t* disparity, int width, double max_gradient);

// Final smoothing of the dense map: a separable median of `window` taps (odd, 3..15; 0 or 1:
// copy), borders replicated — the vertical pass over rows [y_begin, y_end) into `out`, then the
// horizontal pass. It levels the row-to-row streaks that a scanline fill leaves and the residual
// matching noise, while a straight depth edge (a step) passes through a median unchanged.
// scratch: horizontal_median_scratch(width, window) values.
void vertical_median_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                          SimdLevel level = SimdLevel::best);
void horizontal_median_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                            std::int16_t* scratch, SimdLevel level = SimdLevel::best);
constexpr int horizontal_median_scratch(int width, int window) { return 3 * width + 3 * window + 8; }

// Rows that fill_row left entirely unknown take the nearest filled row above or below
// (the nearer one; the smaller disparity when both are as near).
void fill_empty_rows(DisparityQ& disparity);

}  // namespace videt::stereo
