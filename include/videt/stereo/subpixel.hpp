#pragma once
// VSA stage 4, sub-pixel refinement to 1/4 px. Disparities leave this stage in quarter pixels.
// The fit is the equiangular (symmetric V) line through the costs at d-1, d, d+1, which suits
// SAD better than a parabola (Shimizu & Okutomi 2001); the offset is rounded to the nearest
// quarter in exact integer arithmetic.
#include <cstdint>

namespace videt::stereo {

// Offset of the true minimum from d, in quarter pixels (-2..2), from the costs at d-1, d, d+1
// (cost_at_d is the minimum of the three). Equiangular fit: offset = (c- - c+) / (2 (max(c-, c+) - c0)).
int subpixel_offset_quarters(int cost_before, int cost_at_d, int cost_after);

}  // namespace videt::stereo
