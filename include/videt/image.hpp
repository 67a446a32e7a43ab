#pragma once
// Image<T>: a dense, row-major image of `channels` interleaved samples per pixel.
// Row 0 is the top row (image convention); (x, y) = (column, row) in pixels.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace videt {

// Largest image side and pixel count the library accepts; readers refuse larger declared
// sizes before allocating anything. 2^26 pixels (8192 x 8192, or 16384 x 4096) keep the largest
// image within 400 MB as it is read (a 16-bit map and its float disparities), far beyond what
// the matcher (stereo/params.hpp: kMaxStereoPixels) or a relief (kMaxReliefGridPoints) uses.
inline constexpr int kMaxImageSide = 16384;
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;

template <typename T>
class Image {
public:
    Image() = default;
    Image(int width, int height, int channels = 1, T fill = T{})
        : width_(width), height_(height), channels_(channels),
          data_(static_cast<std::size_t>(width) * height * channels, fill) {}

    // Reshape, reusing storage when the size is unchanged (no allocation then).
    void resize(int width, int height, int channels = 1) {
        width_ = width;
        height_ = height;
        channels_ = channels;
        data_.resize(static_cast<std::size_t>(width) * height * channels);
    }
    void fill(T value) { std::fill(data_.begin(), data_.end(), value); }

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    bool empty() const { return data_.empty(); }
    std::size_t size() const { return data_.size(); }
    std::size_t stride() const { return static_cast<std::size_t>(width_) * channels_; }

    T* data() { return data_.data(); }
    const T* data() const { return data_.data(); }
    T* row(int y) { return data_.data() + static_cast<std::size_t>(y) * stride(); }
    const T* row(int y) const { return data_.data() + static_cast<std::size_t>(y) * stride(); }
    T& operator()(int x, int y, int c = 0) { return row(y)[static_cast<std::size_t>(x) * channels_ + c]; }
    const T& operator()(int x, int y, int c = 0) const {
        return row(y)[static_cast<std::size_t>(x) * channels_ + c];
    }
    bool same_size(const Image& o) const { return width_ == o.width_ && height_ == o.height_; }
    bool operator==(const Image& o) const = default;

private:
    int width_ = 0;
    int height_ = 0;
    int channels_ = 0;
    std::vector<T> data_;
};

using ImageU8 = Image<std::uint8_t>;
using ImageU16 = Image<std::uint16_t>;
using ImageF32 = Image<float>;

// Gray level of an RGB image, ITU-R BT.601 luma weights in 8.8 fixed point
// ((77 R + 150 G + 29 B + 128) >> 8). A 1-channel image is returned unchanged.
ImageU8 to_gray(const ImageU8& image);

}  // namespace videt
