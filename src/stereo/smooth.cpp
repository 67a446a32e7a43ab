#include <algorithm>
#include <cstring>

#include "kernels/kernels.hpp"
#include "copy_rows.hpp"
#include "videt/stereo/regularise.hpp"

namespace videt::stereo {

void vertical_median_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                          SimdLevel level) {
    const int w = in.width(), h = in.height();
    if (window <= 1) return copy_rows(in, y_begin, y_end, out);
    const kernels::Kernels& k = kernels::kernels_for(level);
    kernels::MedianTaps job;
    job.taps = window;
    job.width = w;
    const int r = window / 2;
    for (int y = y_begin; y < y_end; ++y) {
        for (int i = 0; i < window; ++i) job.sources[i] = in.row(std::clamp(y + i - r, 0, h - 1));
        job.out = out.row(y);
        k.median_taps(job);
    }
}

void horizontal_median_rows(const DisparityQ& in, int window, int y_begin, int y_end, DisparityQ& out,
                            std::int16_t* scratch, SimdLevel level) {
    const int w = in.width();
    if (window <= 1) return copy_rows(in, y_begin, y_end, out);
    const kernels::Kernels& k = kernels::kernels_for(level);
    kernels::MedianTaps job;
    job.taps = window;
    job.width = w;
    const int r = window / 2;
    for (int i = 0; i < window; ++i) job.sources[i] = scratch + i;
    for (int y = y_begin; y < y_end; ++y) {
        const std::int16_t* src = in.row(y);
        std::fill(scratch, scratch + r, src[0]);  // scratch[j] = in(clamp(j - r), y)
        std::memcpy(scratch + r, src, sizeof(std::int16_t) * static_cast<std::size_t>(w));
        std::fill(scratch + r + w, scratch + 2 * r + w, src[w - 1]);
        job.out = out.row(y);
        k.median_taps(job);
    }
}

}  // namespace videt::stereo
