#include "videt/stereo/preprocess.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/kernels.hpp"

namespace videt::stereo {
namespace {
inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }
}  // namespace

void BoxSumRows::start(const ImageU8& image, int radius, int y, bool squares, SimdLevel level) {
    image_ = &image;
    radius_ = radius;
    y_ = y;
    squares_ = squares;
    kernels_ = &kernels::kernels_for(level);
    const auto w = static_cast<std::size_t>(image.width());
    const auto padded = w + 2 * static_cast<std::size_t>(radius);
    col_sum_.assign(padded, 0);
    col_sum_sq_.assign(squares ? padded : 0, 0);
    sum_.resize(w);
    sum_sq_.resize(squares ? w : 0);
    runs_.resize(static_cast<std::size_t>(kernels::box_run_rows(radius)) * padded);
    for (int j = -radius; j <= radius; ++j) step(clamp_index(y + j, image.height()), -1, j == radius);
}

void BoxSumRows::next() {
    const int h = image_->height();
    step(clamp_index(y_ + radius_ + 1, h), clamp_index(y_ - radius_, h), true);
    ++y_;
}

void BoxSumRows::step(int row_in, int row_out, bool with_sums) {
    kernels::BoxRowStep s;
    s.in = image_->row(row_in);
    s.out = row_out >= 0 ? image_->row(row_out) : nullptr;
    s.col_sum = col_sum_.data();
    s.col_sum_sq = squares_ ? col_sum_sq_.data() : nullptr;
    s.width = image_->width();
    s.radius = radius_;
    s.sum = with_sums ? sum_.data() : nullptr;
    s.sum_sq = with_sums && squares_ ? sum_sq_.data() : nullptr;
    s.runs = runs_.data();
    static_cast<const kernels::Kernels*>(kernels_)->box_row_step(s);
}

void preprocess_rows(const ImageU8& image, int window, double min_variance, int y_begin, int y_end,
                     BoxSumRows& box, ImageU8& normalised, ImageU8* texture_ok, SimdLevel level) {
    if (y_begin >= y_end) return;
    const kernels::Kernels& k = kernels::kernels_for(level);
    const int n = window * window;
    // variance >= t  <=>  n * S2 - S^2 >= t * n^2
    kernels::PreprocessRow job;
    job.width = image.width();
    job.area = n;
    job.min_scaled = min_variance * double(n) * double(n);
    box.start(image, window / 2, y_begin, texture_ok != nullptr, level);
    for (int y = y_begin; y < y_end; ++y) {
        if (y > y_begin) box.next();
        job.src = image.row(y);
        job.sum = box.sum();
        job.sum_sq = texture_ok ? box.sum_sq() : nullptr;
        job.normalised = normalised.row(y);
        job.texture_ok = texture_ok ? texture_ok->row(y) : nullptr;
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
