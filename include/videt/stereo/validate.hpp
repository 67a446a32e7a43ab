#pragma once
// VSA stage 3, winner selection and validation of one row of matches.
// Disparities here are integers (px); -1 means "no disparity". Rejection reasons are kept per
// pixel; a check only looks at pixels that every earlier check accepted. The order is
// border, texture, left-right (each pixel alone: the kernels' own_checks_row), uniqueness.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace videt::stereo {

// Why a pixel of the semi-dense map has no disparity (kept per pixel, one byte: to_byte).
enum class Rejection : std::uint8_t { none = 0, border = 1, texture = 2, left_right = 3, uniqueness = 4 };
constexpr std::uint8_t to_byte(Rejection r) { return static_cast<std::uint8_t>(r); }

// One row of the cost volume: cost(x, k) = costs[x * stride + k], k = d - min_d.
struct CostRow {
    const std::uint16_t* costs = nullptr;
    int width = 0;
    int stride = 0;
    int min_disparity = 0;
    int disparity_count = 0;
    const std::uint16_t* at(int x) const { return costs + static_cast<std::size_t>(x) * stride; }
    // Largest disparity whose right pixel x - d is inside the image.
    int max_disparity_at(int x) const { return std::min(min_disparity + disparity_count - 1, x); }
};

// Left winners: for each x the smallest disparity of minimum cost over [min_d, min(max_d, x)];
// -1 (and cost 0xFFFF) where x < min_d.
void select_left_winners(const CostRow& row, std::int16_t* disparity, std::uint16_t* cost);

// Right winners: for each right pixel xr the smallest d of minimum cost(xr + d, d) over the
// disparities whose left pixel xr + d is inside the image; -1 where there is none.
void select_right_winners(const CostRow& row, std::int16_t* right_disparity);

// Uniqueness by a single matching phase (Di Stefano, Marchionni & Mattoccia 2004), over the
// pixels listed in `accepted` (in x order: those that passed every check a pixel takes alone,
// kernels' own_checks_row, which lists them and their right pixels x - d in accepted_xr), so that
// no branch looks at the others. Each claims its right pixel: a claim on a right pixel already
// held by a strictly worse (higher) cost evicts the holder (reason `uniqueness`); otherwise the
// newcomer is rejected. claimed_by/claimed_cost are scratch of `width` entries. The checks one
// at a time, as the tests' plain reference of this path, are in tests/reference.hpp.
void claim_accepted(const std::int32_t* accepted, const std::int32_t* accepted_xr, int count, int width,
                    const std::uint16_t* cost, std::uint8_t* reason, std::int32_t* claimed_by,
                    std::uint16_t* claimed_cost);

}  // namespace videt::stereo
