// The reference level: plain loops, compiled without auto-vectorisation.
#include <cstdlib>

#include "kernels.hpp"
#include "median_network.inc"
#include "row_kernels.inc"
#include "videt/stereo/subpixel.hpp"
#include "videt/stereo/validate.hpp"

namespace videt::stereo::kernels {
namespace {

void sad_step_scalar(const SadStep& s) {
    const int columns = s.width + 2 * s.radius;
    for (int u = 0; u < columns; ++u) {
        std::uint16_t* col = s.column + static_cast<std::size_t>(u) * s.stride;
        const int l_in = s.left_in[u];
        const std::uint8_t* r_in = s.right_in + s.right_offset - u;
        if (s.left_out) {
            const int l_out = s.left_out[u];
            const std::uint8_t* r_out = s.right_out + s.right_offset - u;
            for (int k = 0; k < s.stride; ++k)
                col[k] = static_cast<std::uint16_t>(col[k] + std::abs(l_in - r_in[k]) - std::abs(l_out - r_out[k]));
        } else {
            for (int k = 0; k < s.stride; ++k) col[k] = static_cast<std::uint16_t>(col[k] + std::abs(l_in - r_in[k]));
        }
    }
    if (!s.cost) return;
    const int window = 2 * s.radius + 1;
    std::uint16_t* acc = s.cost;
    for (int k = 0; k < s.stride; ++k) acc[k] = 0;
    for (int u = 0; u < window; ++u)
        for (int k = 0; k < s.stride; ++k)
            acc[k] = static_cast<std::uint16_t>(acc[k] + s.column[static_cast<std::size_t>(u) * s.stride + k]);
    for (int x = 1; x < s.width; ++x) {
        const std::uint16_t* prev = s.cost + static_cast<std::size_t>(x - 1) * s.stride;
        std::uint16_t* cur = s.cost + static_cast<std::size_t>(x) * s.stride;
        const std::uint16_t* in = s.column + static_cast<std::size_t>(x + window - 1) * s.stride;
        const std::uint16_t* out = s.column + static_cast<std::size_t>(x - 1) * s.stride;
        for (int k = 0; k < s.stride; ++k) cur[k] = static_cast<std::uint16_t>(prev[k] + in[k] - out[k]);
    }
}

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

bool no_fused_step(const SadStep&, const WinnerJob&) { return false; }

}  // namespace

const Kernels& scalar_kernels() {
    static const Kernels k{SimdLevel::scalar,  sad_step_scalar,  winners_scalar, no_fused_step,
                           box_row_step_impl, preprocess_row_impl, median3_row_impl, median_taps_impl<ScalarMedianOps>, semi_dense_row_impl, quarters_to_pixels_impl, own_checks_row_impl};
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
