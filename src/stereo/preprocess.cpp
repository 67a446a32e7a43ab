#include "videt/stereo/preprocess.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/kernels.hpp"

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
    prefix_.resize(static_cast<std::size_t>(w + 2 * radius + 1));
    prefix_sq_.resize(static_cast<std::size_t>(w + 2 * radius + 1));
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
    // Window sums along x from prefix sums of the column sums over the replicated row:
    // sum(x) = P(x + r) - P(x - r - 1), with P(i) the sum of columns clamp(-r)..clamp(i).
    // One add per pixel for the prefix, then a difference that vectorises.
    const int w = image_->width();
    const int r = radius_;
    // prefix_[i] = sum of col(clamp(j - r)) for j in [0, i), i in [0, w + 2r]
    std::uint32_t s = 0, s2 = 0;
    prefix_[0] = prefix_sq_[0] = 0;
    std::uint32_t* p = prefix_.data() + 1;
    std::uint32_t* p2 = prefix_sq_.data() + 1;
    for (int i = 0; i < r; ++i, ++p, ++p2) *p = s += col_sum_[0], *p2 = s2 += col_sum_sq_[0];
    for (int c = 0; c < w; ++c, ++p, ++p2) *p = s += col_sum_[c], *p2 = s2 += col_sum_sq_[c];
    for (int i = 0; i < r; ++i, ++p, ++p2) *p = s += col_sum_[w - 1], *p2 = s2 += col_sum_sq_[w - 1];
    const int window = 2 * r + 1;
    for (int x = 0; x < w; ++x) {
        sum_[x] = prefix_[x + window] - prefix_[x];
        sum_sq_[x] = prefix_sq_[x + window] - prefix_sq_[x];
    }
}

void preprocess_rows(const ImageU8& image, int window, double min_variance, int y_begin, int y_end,
                     BoxSumRows& box, ImageU8& normalised, ImageU8& texture_ok, SimdLevel level) {
    if (y_begin >= y_end) return;
    const kernels::Kernels& k = kernels::kernels_for(level);
    const int n = window * window;
    // variance >= t  <=>  n * S2 - S^2 >= t * n^2
    kernels::PreprocessRow job;
    job.width = image.width();
    job.area = n;
    job.min_scaled = min_variance * double(n) * double(n);
    box.start(image, window / 2, y_begin);
    for (int y = y_begin; y < y_end; ++y) {
        if (y > y_begin) box.next();
        job.src = image.row(y);
        job.sum = box.sum();
        job.sum_sq = box.sum_sq();
        job.normalised = normalised.row(y);
        job.texture_ok = texture_ok.row(y);
        k.preprocess_row(job);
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
