#include "videt/stereo/sad.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "kernels/kernels.hpp"

namespace videt::stereo {
namespace {
inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
const kernels::Kernels& kernels_of(const void* k) { return *static_cast<const kernels::Kernels*>(k); }
}  // namespace

template <class T>
void SadRowCost::Aligned<T>::assign(std::size_t n, T value) {
    constexpr std::size_t extra = 64 / sizeof(T);
    storage.assign(n + extra, value);
    const auto address = reinterpret_cast<std::uintptr_t>(storage.data());
    data = storage.data() + ((64 - address % 64) % 64) / sizeof(T);
}

void SadRowCost::configure(int width, int height, int min_disparity, int max_disparity, int window, int truncation,
                           SimdLevel level) {
    width_ = width;
    height_ = height;
    min_d_ = min_disparity;
    max_d_ = max_disparity;
    count_ = max_disparity - min_disparity + 1;
    radius_ = window / 2;
    truncation_ = truncation;
    const kernels::Kernels& k = kernels::kernels_for(level);
    kernels_ = &k;
    byte_layout_ = count_ <= k.byte_plane_max_count && kernels::byte_costs_fit(window, truncation);
    lane_layout_ = !byte_layout_ && count_ <= k.lane_layout_max_count;
    if (byte_layout_) {
        plane_stride_ = kernels::plane_stride_for(width);
        const std::size_t margin = kernels::kByteRowMargin;
        for (auto* row : {&bytes_.left_in, &bytes_.left_out})
            row->assign(margin + kernels::plane_left_row_size(width, radius_), 0);
        for (auto* row : {&bytes_.right_in, &bytes_.right_out})
            row->assign(margin + kernels::plane_right_row_size(width, radius_, count_), 0);
        bytes_.planes.assign(margin + kernels::byte_plane_values(width, count_), 0x80);
        bytes_.first_plane = bytes_.planes.data + margin;
        bytes_.right_parts.assign(kernels::byte_right_parts_values(width, count_), 0);
        return;
    }
    if (lane_layout_) {
        // Reversed right row: right[j] = R(clamp(width - 1 + r - min_d - j)); lane k of padded
        // column u (image column u - r, disparity min_d + k) then reads right[right_offset - u + k].
        lanes_.stride = (count_ + 31) / 32 * 32;
        lanes_.right_offset = width + 2 * radius_ - 1;
        const std::size_t columns = static_cast<std::size_t>(width + 2 * radius_);
        for (auto* row : {&lanes_.left_in, &lanes_.left_out}) row->assign(columns, 0);
        for (auto* row : {&lanes_.right_in, &lanes_.right_out}) row->assign(columns + lanes_.stride, 0);
        lanes_.column.assign(columns * lanes_.stride, 0);
        lanes_.cost.assign(static_cast<std::size_t>(width) * lanes_.stride, 0xFFFF);
        lanes_.records.assign(2 * static_cast<std::size_t>(width), 0);
        return;
    }
    plane_stride_ = kernels::plane_stride_for(width);
    for (auto* row : {&left_in_, &left_out_}) row->assign(kernels::plane_left_row_size(width, radius_), 0);
    for (auto* row : {&right_in_, &right_out_}) row->assign(kernels::plane_right_row_size(width, radius_, count_), 0);
    planes_.assign(kernels::plane_values(width, count_), 0x8000);
    scratch_.assign(kernels::plane_scratch_values(width, radius_, count_), 0);
    runs_.assign(kernels::kPlaneRunRows * kernels::plane_run_stride(width, radius_), 0);
}

template <class T>
void SadRowCost::load_row(int image_row, T* left_row, T* right_row) const {
    const std::uint8_t* l = left_->row(image_row);
    const std::uint8_t* r = right_->row(image_row);
    const int w = width_, pad = radius_;
    // left_row[u] = L(clamp(u - r)), u < width + 2r
    std::fill(left_row, left_row + pad, l[0]);
    for (int x = 0; x < w; ++x) left_row[pad + x] = l[x];
    std::fill(left_row + pad + w, left_row + w + 2 * pad, l[w - 1]);
    // right_row[v] = R(clamp(v - shift)), v < width + 2r + count - 1, shift = r + min_d + count - 1
    const int n = w + 2 * pad + count_ - 1;
    const int shift = pad + min_d_ + count_ - 1;
    const int lead = std::min(shift, n);  // v < shift: R(0)
    std::fill(right_row, right_row + lead, r[0]);
    const int body = std::min(w, n - lead);
    for (int x = 0; x < body; ++x) right_row[lead + x] = r[x];
    std::fill(right_row + lead + body, right_row + n, r[w - 1]);
}

void SadRowCost::load_lane_row(int image_row, std::uint32_t* left_row, std::uint16_t* right_row) const {
    const std::uint8_t* l = left_->row(image_row);
    const std::uint8_t* r = right_->row(image_row);
    const int w = width_, pad = radius_;
    // left_row[u] = L(clamp(u - r)) twice: in the low and the high 16 bits
    auto twice = [](std::uint8_t v) { return static_cast<std::uint32_t>(v) * 0x10001u; };
    std::fill(left_row, left_row + pad, twice(l[0]));
    for (int x = 0; x < w; ++x) left_row[pad + x] = twice(l[x]);
    std::fill(left_row + pad + w, left_row + w + 2 * pad, twice(l[w - 1]));
    // right_row[j] = R(clamp(offset - j)): the row reversed, between its replicated ends.
    const int n = w + 2 * pad + lanes_.stride;
    const int offset = w - 1 + pad - min_d_;
    const int lead = std::clamp(offset - (w - 1), 0, n);
    const int body_end = std::clamp(offset + 1, 0, n);
    int j = 0;
    for (; j < lead; ++j) right_row[j] = r[w - 1];
    // Eight values at a time: right_row[j..j+7] = r[offset-j-7..offset-j] reversed, by one 8-byte
    // load and a byte swap (a byte at a time this loop was 6% of the whole matcher's time).
    for (; j + 8 <= body_end; j += 8) {
        std::uint64_t v;
        std::memcpy(&v, r + (offset - j - 7), 8);
        v = __builtin_bswap64(v);
        for (int i = 0; i < 8; ++i) right_row[j + i] = static_cast<std::uint16_t>(v >> (8 * i) & 0xFF);
    }
    for (; j < body_end; ++j) right_row[j] = r[offset - j];
    for (; j < n; ++j) right_row[j] = r[0];
}

void SadRowCost::lane_step(int row_in, int row_out, bool with_cost, const WinnerRow* winners) {
    load_lane_row(row_in, lanes_.left_in.data(), lanes_.right_in.data());
    const kernels::Kernels& k = kernels_of(kernels_);
    kernels::SadStep s;
    s.left_in = lanes_.left_in.data();
    s.right_in = lanes_.right_in.data();
    if (row_out >= 0) {
        load_lane_row(row_out, lanes_.left_out.data(), lanes_.right_out.data());
        s.left_out = lanes_.left_out.data();
        s.right_out = lanes_.right_out.data();
    }
    s.column = lanes_.column.data();
    s.cost = with_cost ? lanes_.cost.data() : nullptr;
    s.width = width_;
    s.radius = radius_;
    s.stride = lanes_.stride;
    s.right_offset = lanes_.right_offset;
    s.truncation = truncation_;
    if (!winners) {
        k.sad_step(s);
        return;
    }
    kernels::WinnerJob j;
    j.cost = lanes_.cost.data();
    j.width = width_;
    j.stride = lanes_.stride;
    j.min_disparity = min_d_;
    j.disparity_count = count_;
    j.out = *winners;
    j.records = lanes_.records.data();
    if (k.sad_step_winners(s, j)) return;
    k.sad_step(s);
    k.winners(j);
}

void SadRowCost::step(int row_in, int row_out, const WinnerRow* winners) {
    load_row(row_in, left_in_.data, right_in_.data);
    kernels::PlaneStep s;
    s.left_in = left_in_.data;
    s.right_in = right_in_.data;
    if (row_out >= 0) {
        load_row(row_out, left_out_.data, right_out_.data);
        s.left_out = left_out_.data;
        s.right_out = right_out_.data;
    }
    s.planes = planes_.data;
    s.plane_stride = plane_stride_;
    s.width = width_;
    s.radius = radius_;
    s.disparity_count = count_;
    s.truncation = truncation_;
    s.runs = runs_.data;
    s.scratch = scratch_.data;
    s.run_stride = kernels::plane_run_stride(width_, radius_);
    const kernels::Kernels& k = kernels_of(kernels_);
    if (!winners) return k.match_row(s, nullptr);
    kernels::PlaneWinners j;
    j.planes = planes_.data;
    j.plane_stride = plane_stride_;
    j.width = width_;
    j.min_disparity = min_d_;
    j.disparity_count = count_;
    j.out = *winners;
    k.match_row(s, &j);
}

void SadRowCost::byte_step(int row_in, int row_out, const WinnerRow* winners) {
    const std::size_t margin = kernels::kByteRowMargin;
    load_row(row_in, bytes_.left_in.data + margin, bytes_.right_in.data + margin);
    kernels::BytePlaneStep s;
    s.left_in = bytes_.left_in.data + margin;
    s.right_in = bytes_.right_in.data + margin;
    if (row_out >= 0) {
        load_row(row_out, bytes_.left_out.data + margin, bytes_.right_out.data + margin);
        s.left_out = bytes_.left_out.data + margin;
        s.right_out = bytes_.right_out.data + margin;
    }
    s.planes = bytes_.first_plane;
    s.right_parts = bytes_.right_parts.data;
    s.plane_stride = plane_stride_;
    s.width = width_;
    s.radius = radius_;
    s.disparity_count = count_;
    s.truncation = truncation_;
    const kernels::Kernels& k = kernels_of(kernels_);
    if (!winners) return k.match_row_bytes(s, nullptr);
    kernels::BytePlaneWinners j;
    j.planes = s.planes;
    j.plane_stride = plane_stride_;
    j.width = width_;
    j.min_disparity = min_d_;
    j.disparity_count = count_;
    j.out = *winners;
    k.match_row_bytes(s, &j);
}

void SadRowCost::start(const ImageU8& left, const ImageU8& right, int y, const WinnerRow* winners) {
    left_ = &left;
    right_ = &right;
    y_ = y;
    if (byte_layout_) {
        std::fill(bytes_.planes.storage.begin(), bytes_.planes.storage.end(), 0x80);
        for (int j = -radius_; j <= radius_; ++j)
            byte_step(clamp_index(y + j, height_), -1, j == radius_ ? winners : nullptr);
        return;
    }
    if (lane_layout_) {
        std::fill(lanes_.column.begin(), lanes_.column.end(), 0);
        for (int j = -radius_; j <= radius_; ++j)
            lane_step(clamp_index(y + j, height_), -1, j == radius_, j == radius_ ? winners : nullptr);
        return;
    }
    std::fill(planes_.storage.begin(), planes_.storage.end(), 0x8000);
    for (int j = -radius_; j <= radius_; ++j)
        step(clamp_index(y + j, height_), -1, j == radius_ ? winners : nullptr);
}

void SadRowCost::next(const WinnerRow* winners) {
    if (byte_layout_) byte_step(clamp_index(y_ + radius_ + 1, height_), clamp_index(y_ - radius_, height_), winners);
    else if (lane_layout_) lane_step(clamp_index(y_ + radius_ + 1, height_), clamp_index(y_ - radius_, height_), true, winners);
    else step(clamp_index(y_ + radius_ + 1, height_), clamp_index(y_ - radius_, height_), winners);
    ++y_;
}

}  // namespace videt::stereo
