// The reference level: plain loops, compiled without auto-vectorisation.
#include <algorithm>
#include <cstdlib>

#include "kernels.hpp"
#include "median_network.inc"
#include "row_kernels.inc"
#include "videt/stereo/subpixel.hpp"
#include "videt/stereo/validate.hpp"

namespace videt::stereo::kernels {
namespace {

// Plane k of the row: each pixel's window of column differences summed by a running sum along
// the row (plain loops; the vector levels sum runs of 2, 4 ... columns instead).
void plane_step_scalar(const PlaneStep& s) {
    const int columns = s.width + 2 * s.radius, count = s.disparity_count;
    std::int16_t* diff = s.runs;
    for (int k = 0; k < count; ++k) {
        const int shift = count - 1 - k;
        for (int u = 0; u < columns; ++u) {
            int d = std::min(s.truncation, std::abs(s.left_in[u] - s.right_in[u + shift]));
            if (s.left_out) d -= std::min(s.truncation, std::abs(s.left_out[u] - s.right_out[u + shift]));
            diff[u] = static_cast<std::int16_t>(d);
        }
        std::uint16_t* plane = s.planes + static_cast<std::size_t>(k) * s.plane_stride;
        int window_sum = 0;
        for (int u = 0; u < 2 * s.radius; ++u) window_sum += diff[u];
        for (int x = 0; x < s.width; ++x) {
            window_sum += diff[x + 2 * s.radius];
            plane[x] = static_cast<std::uint16_t>(plane[x] + window_sum);
            window_sum -= diff[x];
        }
    }
}

// Winners by their definitions (validate.hpp) on the unbiased costs.
void plane_winners_scalar(const PlaneWinners& j) {
    const int width = j.width, min_d = j.min_disparity, count = j.disparity_count;
    auto cost = [&](int x, int k) {
        return static_cast<std::uint16_t>(j.planes[static_cast<std::size_t>(k) * j.plane_stride + x] ^ 0x8000);
    };
    for (int x = 0; x < width; ++x) {
        const int last = std::min(count - 1, x - min_d);  // the largest k whose right pixel is inside
        int best_k = -1;
        std::uint16_t best = 0xFFFF;
        for (int k = 0; k <= last; ++k)
            if (cost(x, k) < best) best = cost(x, k), best_k = k;
        j.out.left_d[x] = static_cast<std::int16_t>(best_k < 0 ? -1 : min_d + best_k);
        j.out.left_cost[x] = best;
        if (j.out.cost_before) {
            const bool inside = best_k > 0 && best_k < last;
            j.out.cost_before[x] = inside ? cost(x, best_k - 1) : kNoNeighbourCost;
            j.out.cost_after[x] = inside ? cost(x, best_k + 1) : kNoNeighbourCost;
        }
    }
    if (!j.out.right_d) return;
    for (int xr = 0; xr < width; ++xr) {
        int best_k = -1;
        std::uint16_t best = 0xFFFF;
        for (int k = 0; k < count && xr + min_d + k < width; ++k)
            if (cost(xr + min_d + k, k) < best) best = cost(xr + min_d + k, k), best_k = k;
        j.out.right_d[xr] = static_cast<std::int16_t>(best_k < 0 ? -1 : min_d + best_k);
    }
}

// The winners of a cost row in the disparity-lane layout (kernels.hpp), the reference of the levels
// that have that layout.
void winners_scalar(const WinnerJob& j) {
    const CostRow row{j.cost, j.width, j.stride, j.min_disparity, j.disparity_count};
    select_left_winners(row, j.out.left_d, j.out.left_cost);
    if (j.out.cost_before)
        for (int x = 0; x < j.width; ++x) {
            const int d = j.out.left_d[x];
            const bool inside = d > j.min_disparity && d < row.max_disparity_at(x);
            const std::uint16_t* c = row.at(x) + (d - j.min_disparity);
            j.out.cost_before[x] = inside ? c[-1] : kNoNeighbourCost;
            j.out.cost_after[x] = inside ? c[1] : kNoNeighbourCost;
        }
    if (j.out.right_d) select_right_winners(row, j.out.right_d);
}

void match_row_scalar(const PlaneStep& s, const PlaneWinners* winners) {
    plane_step_scalar(s);
    if (winners) plane_winners_scalar(*winners);
}

}  // namespace

const Kernels& scalar_kernels() {
    static const Kernels k{
        .level = SimdLevel::scalar,
        .match_row = match_row_scalar,
        .plane_winners = plane_winners_scalar,
        .winners = winners_scalar,  // the reference the levels' lane winners are held against
        .box_row_step = box_row_step_impl,
        .preprocess_row = preprocess_row_impl,
        .median3_row = median3_row_impl,
        .median_taps = median_taps_impl<ScalarMedianOps>,
        .semi_dense_row = semi_dense_row_impl,
        .quarters_to_pixels = quarters_to_pixels_impl,
        .own_checks_row = own_checks_row_impl,
    };
    return k;
}

const Kernels& kernels_for(SimdLevel level) {
    switch (resolve_simd(level)) {
        case SimdLevel::sse2: return sse2_kernels();
        case SimdLevel::avx2: return avx2_kernels();
        case SimdLevel::avx512: return avx512_kernels();
        default: return scalar_kernels();
    }
}

}  // namespace videt::stereo::kernels
