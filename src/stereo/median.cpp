#include <algorithm>
#include <array>

#include "kernels/kernels.hpp"
#include "copy_rows.hpp"
#include "videt/stereo/median.hpp"

namespace videt::stereo {
namespace {
inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
}  // namespace

void median_filter_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                        std::int16_t* scratch, SimdLevel level) {
    const int w = in.width();
    const int h = in.height();
    if (window <= 1) return copy_rows(in, y_begin, y_end, out);
    if (window == 3) {  // the default: sorted columns, vectorised per SIMD level
        const kernels::Kernels& k = kernels::kernels_for(level);
        kernels::Median3Row job;
        job.width = w;
        job.scratch = scratch;
        for (int y = y_begin; y < y_end; ++y) {
            job.above = in.row(clamp_index(y - 1, h));
            job.row = in.row(y);
            job.below = in.row(clamp_index(y + 1, h));
            job.out = out.row(y);
            k.median3_row(job);
        }
        return;
    }
    // Larger windows: selection over the gathered window (same result on every level).
    const int r = window / 2;
    const int n = window * window;
    std::array<std::int16_t, 15 * 15> values{};
    for (int y = y_begin; y < y_end; ++y) {
        std::int16_t* dst = out.row(y);
        for (int x = 0; x < w; ++x) {
            int k = 0;
            for (int j = -r; j <= r; ++j) {
                const std::int16_t* src = in.row(clamp_index(y + j, h));
                for (int i = -r; i <= r; ++i) values[k++] = src[clamp_index(x + i, w)];
            }
            std::nth_element(values.begin(), values.begin() + n / 2, values.begin() + n);
            dst[x] = values[n / 2];
        }
    }
}

}  // namespace videt::stereo
