#pragma once
// VSA stage 2, matching cost: truncated SAD between normalised windows along the scanline, for
// every pixel x and disparity d in [min_d, max_d], by incremental box filtering — each row's
// window costs are the previous row's plus the window sums along x of the entering row's
// truncated |L - R| minus the leaving row's. The cost of a (2r+1)^2 window costs O(1) per (x, d)
// whatever r. Borders are replicated, so
//   cost(x, y, d) = sum_{i,j in [-r, r]} min(T, |L(cx(x+i), cy(y+j)) - R(cx(x+i-d), cy(y+j))|)
// with cx, cy clamping to the image and T the truncation (StereoParams::cost_truncation). Costs are
// exact sums below 2^16 (window <= 15, T <= 255).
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

// The matching costs of one row at a time, updated row by row, in the layout the SIMD level's
// kernels take for the range (kernels/kernels.hpp): disparity planes (one row of costs per
// disparity, pixels consecutive; in bytes where every cost fits one and the level has such
// kernels) or disparity lanes (each pixel's costs consecutive).
class SadRowCost {
public:
    // truncation: T above, 1..255; level: the SIMD kernels to use (all give identical costs); must
    // be supported by the CPU.
    void configure(int width, int height, int min_disparity, int max_disparity, int window, int truncation,
                   SimdLevel level = SimdLevel::best);
    // Start at row y of the normalised pair (O(width * disparities * window)); with `winners`,
    // the row's winners are written there too (and in the disparity-lane layout the costs, cost(),
    // are then not kept: the kernel takes the winners from its registers).
    void start(const ImageU8& left, const ImageU8& right, int y, const WinnerRow* winners = nullptr);
    void next(const WinnerRow* winners = nullptr);  // advance to row y + 1 (O(width * disparities))
    int y() const { return y_; }

    // Cost of pixel x of the current row at disparity min_d + k, k < disparity_count().
    std::uint16_t cost(int x, int k) const {
        if (byte_layout_) return static_cast<std::uint16_t>(bytes_.first_plane[static_cast<std::size_t>(k) * plane_stride_ + static_cast<std::size_t>(x)] ^ 0x80);
        if (lane_layout_) return lanes_.cost[static_cast<std::size_t>(x) * lanes_.stride + static_cast<std::size_t>(k)];
        return static_cast<std::uint16_t>(planes_.data[static_cast<std::size_t>(k) * plane_stride_ + static_cast<std::size_t>(x)] ^ 0x8000);
    }
    bool lane_layout() const { return lane_layout_; }
    bool byte_layout() const { return byte_layout_; }
    int disparity_count() const { return count_; }
    int min_disparity() const { return min_d_; }

private:
    template <class T>
    void load_row(int image_row, T* left_row, T* right_row) const;
    void step(int row_in, int row_out, const WinnerRow* winners);
    void byte_step(int row_in, int row_out, const WinnerRow* winners);
    void load_lane_row(int image_row, std::uint32_t* left_row, std::uint16_t* right_row) const;
    void lane_step(int row_in, int row_out, bool with_cost, const WinnerRow* winners);

    const ImageU8* left_ = nullptr;
    const ImageU8* right_ = nullptr;
    int width_ = 0, height_ = 0, min_d_ = 0, max_d_ = 0, count_ = 0, radius_ = 0, truncation_ = 255, y_ = 0;
    std::size_t plane_stride_ = 0;
    bool lane_layout_ = false, byte_layout_ = false;
    const void* kernels_ = nullptr;
    // Padded 16-bit rows entering and leaving the window (kernels.hpp, PlaneStep).
    // Each buffer starts on a 64-byte boundary (a cache line): every plane (its stride a multiple
    // of 64 values) and the left rows are read and written in whole vectors that split no line.
    template <class T>
    struct Aligned {
        std::vector<T> storage;
        T* data = nullptr;
        void assign(std::size_t n, T value);
    };
    Aligned<std::int16_t> left_in_, right_in_, left_out_, right_out_;
    Aligned<std::uint16_t> planes_;  // disparity planes of the current row, biased (kernels.hpp)
    Aligned<std::int16_t> runs_, scratch_;  // scratch of the plane step
    // The byte planes (kernels.hpp, BytePlaneStep): the planes and the padded rows of bytes, each
    // buffer kByteRowMargin bytes before its data.
    struct ByteBuffers {
        Aligned<std::uint8_t> planes, left_in, right_in, left_out, right_out, right_parts;
        std::uint8_t* first_plane = nullptr;  // plane 0, past the margin
    } bytes_;
    // The disparity-lane layout: padded rows entering and leaving the window (left[u] = L(u - r)
    // twice in 32 bits; right reversed, so that consecutive disparities read consecutive 16-bit
    // values: kernels.hpp, SadStep), the column sums of |L - R| ((width + 2r) x stride), the
    // window costs of the current row (width x stride) and the winner kernels' scratch (2 x width).
    struct LaneBuffers {
        int stride = 0, right_offset = 0;
        std::vector<std::uint32_t> left_in, left_out;
        std::vector<std::uint16_t> right_in, right_out;
        std::vector<std::uint16_t> column, cost;
        std::vector<std::uint32_t> records;
    } lanes_;
};

}  // namespace videt::stereo
