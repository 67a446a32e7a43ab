#include "videt/stereo/sad.hpp"

#include <algorithm>
#include <cstdlib>

namespace videt::stereo {
namespace {
inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
}  // namespace

int SadRowCost::padded_disparities(int disparity_count) { return (disparity_count + 31) / 32 * 32; }

void SadRowCost::configure(int width, int height, int min_disparity, int max_disparity, int window) {
    width_ = width;
    height_ = height;
    min_d_ = min_disparity;
    max_d_ = max_disparity;
    count_ = max_disparity - min_disparity + 1;
    stride_ = padded_disparities(count_);
    radius_ = window / 2;
    left_row_.assign(static_cast<std::size_t>(width + 2 * radius_), 0);
    right_row_.assign(static_cast<std::size_t>(width + 2 * radius_ + max_disparity), 0);
    column_.assign(static_cast<std::size_t>(width + 2 * radius_) * stride_, 0);
    cost_.assign(static_cast<std::size_t>(width) * stride_, 0xFFFF);
}

// left_row_[u] = L(u - r), right_row_[k] = R(k - r - max_d), both clamped to the image.
void SadRowCost::load_rows(int image_row) {
    const std::uint8_t* l = left_->row(image_row);
    const std::uint8_t* r = right_->row(image_row);
    const int lw = static_cast<int>(left_row_.size());
    const int rw = static_cast<int>(right_row_.size());
    for (int u = 0; u < lw; ++u) left_row_[u] = l[clamp_index(u - radius_, width_)];
    for (int k = 0; k < rw; ++k) right_row_[k] = r[clamp_index(k - radius_ - max_d_, width_)];
}

// column(u, k) += sign * |L(u - r) - R(u - r - (min_d + k))| for one image row.
void SadRowCost::accumulate_row(int image_row, int sign) {
    load_rows(image_row);
    const int columns = width_ + 2 * radius_;
    for (int u = 0; u < columns; ++u) {
        std::uint16_t* col = column_.data() + static_cast<std::size_t>(u) * stride_;
        const int l = left_row_[u];
        // R index for lane k: (u - r - min_d - k) + r + max_d = u + max_d - min_d - k
        const std::uint8_t* r = right_row_.data() + u + (max_d_ - min_d_);
        for (int k = 0; k < count_; ++k) {
            const int diff = std::abs(l - r[-k]);
            col[k] = static_cast<std::uint16_t>(col[k] + sign * diff);
        }
    }
}

void SadRowCost::horizontal_pass() {
    const int window = 2 * radius_ + 1;
    // cost(x) = sum of column(u) for u in [x, x + 2r]  (column u is image column u - r)
    std::uint16_t* acc = cost_.data();
    std::fill(acc, acc + count_, 0);
    for (int u = 0; u < window; ++u) {
        const std::uint16_t* col = column_.data() + static_cast<std::size_t>(u) * stride_;
        for (int k = 0; k < count_; ++k) acc[k] = static_cast<std::uint16_t>(acc[k] + col[k]);
    }
    for (int x = 1; x < width_; ++x) {
        const std::uint16_t* prev = cost_.data() + static_cast<std::size_t>(x - 1) * stride_;
        std::uint16_t* cur = cost_.data() + static_cast<std::size_t>(x) * stride_;
        const std::uint16_t* in = column_.data() + static_cast<std::size_t>(x + window - 1) * stride_;
        const std::uint16_t* out = column_.data() + static_cast<std::size_t>(x - 1) * stride_;
        for (int k = 0; k < count_; ++k) cur[k] = static_cast<std::uint16_t>(prev[k] + in[k] - out[k]);
    }
}

void SadRowCost::start(const ImageU8& left, const ImageU8& right, int y) {
    left_ = &left;
    right_ = &right;
    y_ = y;
    std::fill(column_.begin(), column_.end(), 0);
    for (int j = -radius_; j <= radius_; ++j) accumulate_row(clamp_index(y + j, height_), +1);
    horizontal_pass();
}

void SadRowCost::next() {
    accumulate_row(clamp_index(y_ - radius_, height_), -1);
    accumulate_row(clamp_index(y_ + radius_ + 1, height_), +1);
    ++y_;
    horizontal_pass();
}

}  // namespace videt::stereo
