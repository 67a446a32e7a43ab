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
#include "videt/simd.hpp"

namespace videt::stereo {

// Where SadRowCost writes the winners of each row when asked (validate.hpp gives their meaning):
// left winner and its cost per pixel; the costs at the winner's d - 1 and d + 1 for the
// sub-pixel fit (subpixel.hpp; kNoNeighbourCost where d is at an end of its range; may be
// null); the right view's winners (may be null).
struct WinnerRow {
    std::int16_t* left_d = nullptr;
    std::uint16_t* left_cost = nullptr;
    std::uint16_t* cost_before = nullptr;
    std::uint16_t* cost_after = nullptr;
    std::int16_t* right_d = nullptr;
};

class SadRowCost {
public:
    // Disparity lanes per pixel in the cost row: (max_d - min_d + 1) rounded up to 32, so that
    // every SIMD width divides it. Lanes past the range hold 0xFFFF.
    static int padded_disparities(int disparity_count);

    // level: the SIMD kernels to use (all give identical costs); must be supported by the CPU.
    void configure(int width, int height, int min_disparity, int max_disparity, int window,
                   SimdLevel level = SimdLevel::best);
    // Start at row y of the normalised pair (O(width * disparities * window)).
    // With `winners`, the row's winners are written there too — in the same pass where the SIMD
    // level allows, and the cost row (cost()) is then not kept.
    void start(const ImageU8& left, const ImageU8& right, int y, const WinnerRow* winners = nullptr);
    void next(const WinnerRow* winners = nullptr);  // advance to row y + 1 (O(width * disparities))
    int y() const { return y_; }

    // Costs of pixel x of the current row: padded_disparities() values, lane k = disparity
    // min_d + k for k < disparity_count(); the lanes past it hold unspecified values.
    const std::uint16_t* cost(int x) const { return cost_.data() + static_cast<std::size_t>(x) * stride_; }
    int stride() const { return stride_; }
    int disparity_count() const { return count_; }
    int min_disparity() const { return min_d_; }

private:
    void load_row(int image_row, std::uint8_t* left_row, std::uint8_t* right_row) const;
    void step(int row_in, int row_out, bool with_cost, const WinnerRow* winners);

    const ImageU8* left_ = nullptr;
    const ImageU8* right_ = nullptr;
    int width_ = 0, height_ = 0, min_d_ = 0, max_d_ = 0, count_ = 0, stride_ = 0, radius_ = 0, y_ = 0;
    int right_offset_ = 0;
    const void* kernels_ = nullptr;
    // Padded rows entering and leaving the window: left[u] = L(u - r); right is stored
    // reversed so that consecutive disparities read consecutive bytes.
    std::vector<std::uint8_t> left_in_, right_in_, left_out_, right_out_;
    std::vector<std::uint16_t> column_;  // (width + 2r) x stride: column sums of |L - R|
    std::vector<std::uint16_t> cost_;    // width x stride: window costs of the current row
    std::vector<std::uint32_t> records_; // 2 x width: scratch of the winner kernels
};

}  // namespace videt::stereo
