#include "videt/stereo/sad.hpp"

#include <algorithm>
#include <cstring>

#include "kernels/kernels.hpp"

namespace videt::stereo {
namespace {
inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
const kernels::Kernels& kernels_of(const void* k) { return *static_cast<const kernels::Kernels*>(k); }
}  // namespace

int SadRowCost::padded_disparities(int disparity_count) { return (disparity_count + 31) / 32 * 32; }

void SadRowCost::configure(int width, int height, int min_disparity, int max_disparity, int window, SimdLevel level) {
    width_ = width;
    height_ = height;
    min_d_ = min_disparity;
    max_d_ = max_disparity;
    count_ = max_disparity - min_disparity + 1;
    stride_ = padded_disparities(count_);
    radius_ = window / 2;
    kernels_ = &kernels::kernels_for(level);
    // Reversed right row: right[j] = R(clamp(width - 1 + r - min_d - j)); lane k of padded column u
    // (image column u - r, disparity min_d + k) then reads right[right_offset - u + k].
    right_offset_ = width + 2 * radius_ - 1;
    const std::size_t columns = static_cast<std::size_t>(width + 2 * radius_);
    for (auto* row : {&left_in_, &left_out_}) row->assign(columns, 0);
    for (auto* row : {&right_in_, &right_out_}) row->assign(columns + stride_, 0);
    column_.assign(columns * stride_, 0);
    cost_.assign(static_cast<std::size_t>(width) * stride_, 0xFFFF);
    records_.assign(2 * static_cast<std::size_t>(width), 0);
}

void SadRowCost::load_row(int image_row, std::uint8_t* left_row, std::uint8_t* right_row) const {
    const std::uint8_t* l = left_->row(image_row);
    const std::uint8_t* r = right_->row(image_row);
    const int w = width_, pad = radius_;
    // left_row[u] = L(clamp(u - r))
    std::memset(left_row, l[0], static_cast<std::size_t>(pad));
    std::memcpy(left_row + pad, l, static_cast<std::size_t>(w));
    std::memset(left_row + pad + w, l[w - 1], static_cast<std::size_t>(pad));
    // right_row[j] = R(clamp(offset - j)): the row reversed, between its replicated ends.
    const int n = w + 2 * pad + stride_;
    const int offset = w - 1 + pad - min_d_;
    const int lead = std::clamp(offset - (w - 1), 0, n);
    const int body_end = std::clamp(offset + 1, 0, n);
    int j = 0;
    for (; j < lead; ++j) right_row[j] = r[w - 1];
    // Eight bytes at a time: right_row[j..j+7] = r[offset-j-7..offset-j] byte-reversed (a byte at
    // a time this loop was 6% of the whole matcher's time).
    for (; j + 8 <= body_end; j += 8) {
        std::uint64_t v;
        std::memcpy(&v, r + (offset - j - 7), 8);
        v = __builtin_bswap64(v);
        std::memcpy(right_row + j, &v, 8);
    }
    for (; j < body_end; ++j) right_row[j] = r[offset - j];
    for (; j < n; ++j) right_row[j] = r[0];
}

void SadRowCost::step(int row_in, int row_out, bool with_cost, const WinnerRow* winners) {
    load_row(row_in, left_in_.data(), right_in_.data());
    kernels::SadStep s;
    s.left_in = left_in_.data();
    s.right_in = right_in_.data();
    if (row_out >= 0) {
        load_row(row_out, left_out_.data(), right_out_.data());
        s.left_out = left_out_.data();
        s.right_out = right_out_.data();
    }
    s.column = column_.data();
    s.cost = with_cost ? cost_.data() : nullptr;
    s.width = width_;
    s.radius = radius_;
    s.stride = stride_;
    s.right_offset = right_offset_;
    const kernels::Kernels& k = kernels_of(kernels_);
    if (!winners) {
        k.sad_step(s);
        return;
    }
    kernels::WinnerJob j;
    j.cost = cost_.data();
    j.width = width_;
    j.stride = stride_;
    j.min_disparity = min_d_;
    j.disparity_count = count_;
    j.out = *winners;
    j.records = records_.data();
    if (k.sad_step_winners(s, j)) return;
    k.sad_step(s);
    k.winners(j);
}

void SadRowCost::start(const ImageU8& left, const ImageU8& right, int y, const WinnerRow* winners) {
    left_ = &left;
    right_ = &right;
    y_ = y;
    std::fill(column_.begin(), column_.end(), 0);
    for (int j = -radius_; j <= radius_; ++j)
        step(clamp_index(y + j, height_), -1, j == radius_, j == radius_ ? winners : nullptr);
}

void SadRowCost::next(const WinnerRow* winners) {
    step(clamp_index(y_ + radius_ + 1, height_), clamp_index(y_ - radius_, height_), true, winners);
    ++y_;
}

}  // namespace videt::stereo
