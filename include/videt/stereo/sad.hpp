#pragma once
// VSA stage 2, matching cost: SAD between normalised windows along the scanline, for every
// pixel x and disparity d in [min_d, max_d], by incremental box filtering — running column
// sums of absolute differences updated by one row in, one row out, then a running sum along x.
// The cost of a (2r+1)^2 window costs O(1) per (x, d) whatever r. Borders are replicated, so
// cost(x, y, d) = sum_{i,j in [-r, r]} |L(cx(x+i), cy(y+j)) - R(cx(x+i-d), cy(y+j))| with
// cx, cy clamping to the image. Costs are exact 16-bit sums (window <= 15 keeps them < 2^16).
#include <cstdint>
#include <vector>

#include "videt/image.hpp"

namespace videt::stereo {

class SadRowCost {
public:
    // Disparity lanes per pixel in the cost row: (max_d - min_d + 1) rounded up to 32, so that
    // every SIMD width divides it. Lanes past the range hold 0xFFFF.
    static int padded_disparities(int disparity_count);

    void configure(int width, int height, int min_disparity, int max_disparity, int window);
    // Start at row y of the normalised pair (O(width * disparities * window)).
    void start(const ImageU8& left, const ImageU8& right, int y);
    void next();  // advance to row y + 1 (O(width * disparities))
    int y() const { return y_; }

    // Costs of pixel x of the current row: padded_disparities() values, lane k = disparity min_d + k.
    const std::uint16_t* cost(int x) const { return cost_.data() + static_cast<std::size_t>(x) * stride_; }
    int stride() const { return stride_; }
    int disparity_count() const { return count_; }
    int min_disparity() const { return min_d_; }

private:
    void load_rows(int image_row);
    void accumulate_row(int image_row, int sign);
    void horizontal_pass();

    const ImageU8* left_ = nullptr;
    const ImageU8* right_ = nullptr;
    int width_ = 0, height_ = 0, min_d_ = 0, max_d_ = 0, count_ = 0, stride_ = 0, radius_ = 0, y_ = 0;
    std::vector<std::uint8_t> left_row_, right_row_;  // one padded row of each image
    std::vector<std::uint16_t> column_;  // (width + 2r) x stride: column sums of |L - R|
    std::vector<std::uint16_t> cost_;    // width x stride: window costs of the current row
};

}  // namespace videt::stereo
