#pragma once
// VSA stage 4, sub-pixel refinement to 1/4 px. Disparities leave this stage in quarter pixels.
// The fit is the equiangular (symmetric V) line through the costs at d-1, d, d+1, which suits
// SAD better than a parabola (Shimizu & Okutomi 2001); the offset is rounded to the nearest
// quarter in exact integer arithmetic.
#include <cstdint>

namespace videt::stereo {

// Offset of the true minimum from d, in quarter pixels (-2..2), from the costs at d-1, d, d+1
// (cost_at_d is the minimum of the three). Equiangular fit: offset = (c- - c+) / (2 (max(c-, c+) - c0)),
// rounded to the nearest quarter (halves away from zero) by comparisons instead of a division:
// with t = 4 (c- - c+) and den = 2 (max - c0), |round(t / den)| = [2|t| >= den] + [2|t| >= 3 den].
// Stands for "no cost at this neighbour" (the winner is at an end of its range): real window
// costs stay below 255 * 15^2 < 0xFFFF.
inline constexpr std::uint16_t kNoNeighbourCost = 0xFFFF;

constexpr int subpixel_offset_quarters(int cost_before, int cost_at_d, int cost_after) {
    // Written without early returns so that a loop calling it vectorises.
    const int den = 2 * ((cost_before > cost_after ? cost_before : cost_after) - cost_at_d);
    const int t = 4 * (cost_before - cost_after);
    const int twice = 2 * (t < 0 ? -t : t);
    const int magnitude = (twice >= den) + (twice >= 3 * den);
    const int offset = t < 0 ? -magnitude : magnitude;
    return den > 0 ? offset : 0;  // den <= 0: flat, no information
}

}  // namespace videt::stereo
