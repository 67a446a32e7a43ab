#pragma once
// VSA stage 5b, fill: propagation of the known disparities (quarter pixels, disparity_q.hpp)
// into unmatched pixels under a disparity-gradient constraint, so depth edges stay sharp.
#include <cstdint>

#include "videt/stereo/disparity_q.hpp"

namespace videt::stereo {

// Fills the unknown runs of one row. A run between known values dl and dr is interpolated
// linearly when the disparity gradient |dr - dl| / (run length + 1) is at most max_gradient
// (px per px): a surface seen through a hole. Otherwise it lies across a depth jump — an
// occlusion — and takes the background (smaller) disparity. A run touching the row's end takes
// its one known neighbour. A row with no known pixel is left unknown.
void fill_row(std::int16_t* disparity, int width, double max_gradient);

// Rows that fill_row left entirely unknown take the nearest filled row above or below
// (the nearer one; the smaller disparity when both are as near).
void fill_empty_rows(DisparityQ& disparity);

}  // namespace videt::stereo
