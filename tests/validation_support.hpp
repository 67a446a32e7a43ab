#pragma once
// Random rows of winners to validate, and their rejection reasons two ways: the plain checks
// run one after the other (reference.hpp), and the matcher's path (a SIMD level's own checks,
// then the claims of the accepted pixels).
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "reference.hpp"
#include "stereo/kernels/kernels.hpp"
#include "videt/stereo/validate.hpp"

namespace videt::test {

// One row with many ties, rejections and conflicts: disparity in [-1, max_disparity] (and <= x),
// right-view winners (width + 1 entries, the last -1), costs in [0, 30], texture flags mostly
// set.
struct ValidationRow {
    std::vector<std::int16_t> disparity, right_disparity;
    std::vector<std::uint16_t> cost;
    std::vector<std::uint8_t> texture_ok;
    int max_disparity = 0;
    int width() const { return static_cast<int>(disparity.size()); }
};
inline ValidationRow random_validation_row(std::mt19937& rng, int w, int max_disparity = 12) {
    std::uniform_int_distribution<int> disp(-1, max_disparity), cost(0, 30), bit(0, 5);
    ValidationRow r{std::vector<std::int16_t>(w), std::vector<std::int16_t>(w + 1, -1), std::vector<std::uint16_t>(w),
                    std::vector<std::uint8_t>(w), max_disparity};
    for (int x = 0; x < w; ++x) {
        r.disparity[x] = static_cast<std::int16_t>(std::min(disp(rng), x));
        r.right_disparity[x] = static_cast<std::int16_t>(disp(rng));
        r.cost[x] = static_cast<std::uint16_t>(cost(rng));
        r.texture_ok[x] = bit(rng) != 0;
    }
    // Over wide ranges random right winners would almost never agree: make half the left
    // pixels' right winners agree within [-2, 2] px, so that all checks have work.
    std::uniform_int_distribution<int> near(-2, 2);
    for (int x = 0; x < w; ++x)
        if (r.disparity[x] >= 0 && bit(rng) < 3)
            r.right_disparity[x - r.disparity[x]] = static_cast<std::int16_t>(std::clamp(r.disparity[x] + near(rng), -1, max_disparity));
    return r;
}

// Which checks run, and the left-right tolerance (px).
struct Checks {
    bool texture = true, left_right = true, uniqueness = true;
    int left_right_tolerance_px = 1;
};

inline std::vector<std::uint8_t> reasons_in_sequence(const ValidationRow& r, Checks checks) {
    const int w = r.width();
    std::vector<std::uint8_t> reason(w);
    plain_border_and_texture_check(w, r.disparity.data(), checks.texture ? r.texture_ok.data() : nullptr, reason.data());
    if (checks.left_right)
        plain_left_right_check(w, r.disparity.data(), r.right_disparity.data(), checks.left_right_tolerance_px,
                               reason.data());
    if (checks.uniqueness) plain_uniqueness_check(w, r.disparity.data(), r.cost.data(), reason.data());
    return reason;
}

inline std::vector<std::uint8_t> reasons_as_the_matcher(const ValidationRow& r, Checks checks,
                                                         const stereo::kernels::Kernels& level) {
    const int w = r.width();
    std::vector<std::uint8_t> reason(w);
    std::vector<std::int32_t> claimed(w), accepted(w + 16), accepted_xr(w + 16);
    std::vector<std::uint16_t> claimed_cost(w);
    stereo::kernels::OwnChecksRow own;
    own.disparity = r.disparity.data();
    own.texture_ok = checks.texture ? r.texture_ok.data() : nullptr;
    own.right_d = checks.left_right ? r.right_disparity.data() : nullptr;
    own.tolerance = checks.left_right_tolerance_px;
    own.max_disparity = r.max_disparity;
    own.width = w;
    own.reason = reason.data();
    own.accepted = accepted.data();
    own.accepted_xr = accepted_xr.data();
    const int n = level.own_checks_row(own);
    if (checks.uniqueness)
        stereo::claim_accepted(accepted.data(), accepted_xr.data(), n, w, r.cost.data(), reason.data(), claimed.data(),
                               claimed_cost.data());
    return reason;
}

}  // namespace videt::test
