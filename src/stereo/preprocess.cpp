#include "videt/stereo/preprocess.hpp"

#include <algorithm>
#include <cmath>

namespace videt::stereo {
namespace {
inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
}  // namespace

void BoxSumRows::start(const ImageU8& image, int radius, int y) {
    image_ = &image;
    radius_ = radius;
    y_ = y;
    const int w = image.width();
    const int h = image.height();
    col_sum_.assign(static_cast<std::size_t>(w), 0);
    col_sum_sq_.assign(static_cast<std::size_t>(w), 0);
    sum_.resize(static_cast<std::size_t>(w));
    sum_sq_.resize(static_cast<std::size_t>(w));
    for (int j = -radius; j <= radius; ++j) {
        const std::uint8_t* row = image.row(clamp_index(y + j, h));
        for (int x = 0; x < w; ++x) {
            col_sum_[x] += row[x];
            col_sum_sq_[x] += std::uint32_t{row[x]} * row[x];
        }
    }
    horizontal_pass();
}

void BoxSumRows::next() {
    const int w = image_->width();
    const int h = image_->height();
    const std::uint8_t* leaving = image_->row(clamp_index(y_ - radius_, h));
    const std::uint8_t* entering = image_->row(clamp_index(y_ + radius_ + 1, h));
    for (int x = 0; x < w; ++x) {
        col_sum_[x] += std::uint32_t{entering[x]} - leaving[x];
        col_sum_sq_[x] += std::uint32_t{entering[x]} * entering[x] - std::uint32_t{leaving[x]} * leaving[x];
    }
    ++y_;
    horizontal_pass();
}

void BoxSumRows::horizontal_pass() {
    const int w = image_->width();
    const int r = radius_;
    std::uint32_t s = 0, s2 = 0;
    for (int i = -r; i <= r; ++i) {
        s += col_sum_[clamp_index(i, w)];
        s2 += col_sum_sq_[clamp_index(i, w)];
    }
    sum_[0] = s;
    sum_sq_[0] = s2;
    for (int x = 1; x < w; ++x) {
        const int in = clamp_index(x + r, w);
        const int out = clamp_index(x - r - 1, w);
        s += col_sum_[in] - col_sum_[out];
        s2 += col_sum_sq_[in] - col_sum_sq_[out];
        sum_[x] = s;
        sum_sq_[x] = s2;
    }
}

void preprocess_rows(const ImageU8& image, int window, double min_variance, int y_begin, int y_end,
                     BoxSumRows& box, ImageU8& normalised, ImageU8& texture_ok) {
    if (y_begin >= y_end) return;
    const int w = image.width();
    const int r = window / 2;
    const std::int64_t n = std::int64_t{window} * window;
    // variance >= t  <=>  n * S2 - S^2 >= t * n^2 (all integers once t * n^2 is rounded up).
    const std::int64_t min_scaled = static_cast<std::int64_t>(std::ceil(min_variance * double(n) * double(n)));
    box.start(image, r, y_begin);
    for (int y = y_begin; y < y_end; ++y) {
        if (y > y_begin) box.next();
        const std::uint32_t* s = box.sum();
        const std::uint32_t* s2 = box.sum_sq();
        const std::uint8_t* src = image.row(y);
        std::uint8_t* dst = normalised.row(y);
        std::uint8_t* tex = texture_ok.row(y);
        for (int x = 0; x < w; ++x) {
            const int mean = static_cast<int>((s[x] + n / 2) / n);  // round half up
            dst[x] = static_cast<std::uint8_t>(std::clamp(src[x] - mean + kNormalisedZero, 0, 255));
            const std::int64_t var_scaled = n * std::int64_t{s2[x]} - std::int64_t{s[x]} * s[x];
            tex[x] = var_scaled >= min_scaled ? 1 : 0;
        }
    }
}

void box_mean_variance(const ImageU8& image, int window, ImageF32& mean, ImageF32& variance) {
    mean.resize(image.width(), image.height());
    variance.resize(image.width(), image.height());
    const double n = double(window) * window;
    BoxSumRows box;
    for (int y = 0; y < image.height(); ++y) {
        if (y == 0) box.start(image, window / 2, 0); else box.next();
        for (int x = 0; x < image.width(); ++x) {
            const double m = box.sum()[x] / n;
            mean(x, y) = static_cast<float>(m);
            variance(x, y) = static_cast<float>(box.sum_sq()[x] / n - m * m);
        }
    }
}

}  // namespace videt::stereo
