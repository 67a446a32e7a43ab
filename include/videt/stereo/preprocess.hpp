#pragma once
// VSA stage 1, preprocessing: box-filtered mean and variance of the gray level in a (2r+1)^2
// window (borders replicated), and the mean-subtracted ("normalised") image the matcher uses.
// Everything is exact integer arithmetic, O(1) per pixel whatever the window size.
#include <cstdint>
#include <vector>

#include "videt/image.hpp"
#include "videt/simd.hpp"

namespace videt::stereo {

// Window sums of I and I^2 over a (2r+1)^2 window with replicated borders, one row at a time,
// by running column sums: start(y) costs O(width * window), each next() O(width * window)
// additions along the row, all vectorised (kernels of `level`; every level gives the same sums).
class BoxSumRows {
public:
    // squares: also keep the sums of I^2 (sum_sq()).
    void start(const ImageU8& image, int radius, int y, bool squares = true, SimdLevel level = SimdLevel::best);
    void next();  // advance to row y + 1
    int y() const { return y_; }
    const std::uint32_t* sum() const { return sum_.data(); }      // width values
    const std::uint32_t* sum_sq() const { return sum_sq_.data(); }

private:
    void step(int row_in, int row_out, bool with_sums);
    const ImageU8* image_ = nullptr;
    const void* kernels_ = nullptr;
    int radius_ = 0;
    int y_ = 0;
    bool squares_ = true;
    // Column sums with `radius` padding entries on each side; window sums of the current row.
    std::vector<std::uint32_t> col_sum_, col_sum_sq_, sum_, sum_sq_, runs_;
};

// Offset added to the mean-subtracted gray level so it fits an unsigned byte (saturated).
inline constexpr int kNormalisedZero = 128;

// For rows [y_begin, y_end): normalised(x, y) = clamp(I - round(mean) + 128, 0, 255) with the
// mean over the `window`-sided box, and texture_ok(x, y) = 1 where the window variance is at
// least min_variance (gray levels^2), else 0 (skipped when texture_ok is null). The outputs
// must already have the image's size.
void preprocess_rows(const ImageU8& image, int window, double min_variance, int y_begin, int y_end,
                     BoxSumRows& scratch, ImageU8& normalised, ImageU8* texture_ok,
                     SimdLevel level = SimdLevel::best);

// The same, as plain floats, for reports and tests: mean and variance images.
void box_mean_variance(const ImageU8& image, int window, ImageF32& mean, ImageF32& variance);

}  // namespace videt::stereo
