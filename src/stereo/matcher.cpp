#include "videt/stereo/matcher.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "kernels/kernels.hpp"
#include "videt/error.hpp"
#include "videt/stereo/disparity_q.hpp"
#include "videt/stereo/fill.hpp"
#include "videt/stereo/median.hpp"
#include "videt/stereo/preprocess.hpp"
#include "videt/stereo/sad.hpp"
#include "videt/stereo/smooth.hpp"
#include "videt/stereo/subpixel.hpp"
#include "videt/stereo/validate.hpp"

namespace videt::stereo {

const char* stage_name(Stage stage) {
    switch (stage) {
        case Stage::preprocess: return "preprocess";
        case Stage::match: return "match";
        case Stage::validate: return "validate";
        case Stage::subpixel: return "subpixel";
        case Stage::median: return "median";
        case Stage::fill: return "fill";
        case Stage::smooth: return "smooth";
        case Stage::count: break;
    }
    return "?";
}

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

// Work and scratch of one band of rows, owned by one task.
struct Band {
    int y_begin = 0, y_end = 0;
    BoxSumRows box;
    SadRowCost sad;
    std::vector<std::int16_t> left_d, right_d;
    std::vector<std::uint16_t> cost_before, cost_after;
    std::vector<std::uint16_t> left_cost, claimed_cost;
    std::vector<std::int32_t> claimed_by, accepted, accepted_xr;
    std::vector<std::int16_t> median_scratch;
    double match_ms = 0, validate_ms = 0, subpixel_ms = 0, median_ms = 0, fill_ms = 0, smooth_ms = 0;
    double rows_per_ms = 0;  // matching speed, smoothed over frames (0: not measured yet)
    std::int64_t matched = 0, at_last = 0;  // StereoResult's counts over the band's rows, last call
};

struct StereoMatcher::Impl {
    StereoParams params;
    int width, height;
    ThreadPool& pool;
    const kernels::Kernels& kernels;
    ImageU8 left_norm, right_norm, left_texture;  // texture: the left view's only (validation)
    DisparityQ semi, regular, smoothed;
    std::vector<Band> bands;

    Impl(const StereoParams& p, int w, int h, ThreadPool& tp)
        : params(p), width(w), height(h), pool(tp), kernels(checked_kernels(p, w, h)) {
        left_norm.resize(w, h);
        right_norm.resize(w, h);
        left_texture.resize(w, h);
        semi.resize(w, h);
        regular.resize(w, h);
        smoothed.resize(w, h);
        const int band_count = std::clamp(pool.size(), 1, h);
        bands.resize(static_cast<std::size_t>(band_count));
        for (int b = 0; b < band_count; ++b) {
            Band& band = bands[static_cast<std::size_t>(b)];
            band.y_begin = h * b / band_count;
            band.y_end = h * (b + 1) / band_count;
            band.sad.configure(w, h, p.min_disparity, p.max_disparity, p.window, p.cost_truncation, p.simd);
            band.median_scratch.resize(static_cast<std::size_t>(
                std::max(3 * w + 16, horizontal_median_scratch(w, std::max(p.smooth_window, 1)))));
            band.left_d.resize(static_cast<std::size_t>(w));
            band.cost_before.resize(static_cast<std::size_t>(w));
            band.cost_after.resize(static_cast<std::size_t>(w));
            band.right_d.resize(static_cast<std::size_t>(w) + 1, -1);  // one past: kernels may read it
            band.left_cost.resize(static_cast<std::size_t>(w));
            band.claimed_cost.resize(static_cast<std::size_t>(w));
            band.claimed_by.resize(static_cast<std::size_t>(w));
            band.accepted.resize(static_cast<std::size_t>(w) + 16);
            band.accepted_xr.resize(static_cast<std::size_t>(w) + 16);
        }
    }

    // A stage's time over its bands: the slowest band sets the pace.
    double slowest_band_ms(double Band::*stage_ms) const {
        double ms = 0;
        for (const Band& band : bands) ms = std::max(ms, band.*stage_ms);
        return ms;
    }

    static const kernels::Kernels& checked_kernels(const StereoParams& p, int w, int h) {
        p.validate(w, h);
        return kernels::kernels_for(p.simd);
    }

    void match_band(Band& band, StereoResult& result) {
        band.match_ms = band.validate_ms = band.subpixel_ms = 0;
        band.matched = band.at_last = 0;
        const StereoParams& p = params;
        WinnerRow winners;
        winners.left_d = band.left_d.data();
        winners.left_cost = band.left_cost.data();
        winners.cost_before = p.subpixel ? band.cost_before.data() : nullptr;
        winners.cost_after = p.subpixel ? band.cost_after.data() : nullptr;
        winners.right_d = p.left_right_check ? band.right_d.data() : nullptr;
        // One clock reading between stages: each ends where the next begins.
        auto elapsed_ms = [last = Clock::now()]() mutable {
            const auto now = Clock::now();
            const double ms = std::chrono::duration<double, std::milli>(now - last).count();
            last = now;
            return ms;
        };
        for (int y = band.y_begin; y < band.y_end; ++y) {
            if (y == band.y_begin) band.sad.start(left_norm, right_norm, y, &winners); else band.sad.next(&winners);
            band.match_ms += elapsed_ms();

            std::uint8_t* reason = result.rejection.row(y);
            // Validation (validate.hpp) in two steps: each pixel's own checks (vectorised), then
            // the uniqueness claims of the pixels they accepted.
            kernels::OwnChecksRow own;
            own.disparity = band.left_d.data();
            own.texture_ok = p.texture_check ? left_texture.row(y) : nullptr;
            own.right_d = p.left_right_check ? band.right_d.data() : nullptr;
            own.tolerance = p.left_right_tolerance_px;
            own.max_disparity = p.max_disparity;
            own.width = width;
            own.reason = reason;
            own.accepted = band.accepted.data();
            own.accepted_xr = band.accepted_xr.data();
            const int accepted = kernels.own_checks_row(own);
            if (p.uniqueness_check)
                claim_accepted(band.accepted.data(), band.accepted_xr.data(), accepted, width, band.left_cost.data(), reason,
                               band.claimed_by.data(), band.claimed_cost.data());
            band.validate_ms += elapsed_ms();

            write_semi_dense_row(band, reason, semi.row(y), result.semi_dense.row(y));
            count_matched(semi.row(y), band);
            band.subpixel_ms += elapsed_ms();
        }
    }

    // The row's matched pixels, and those above max_disparity − 0.5 px (in quarters: a winner at
    // max_disparity − 1 refines to at most 4·max − 2, one at max stays at 4·max).
    void count_matched(const std::int16_t* q, Band& band) const {
        const int last = 4 * params.max_disparity - 2;
        std::int64_t matched = 0, at_last = 0;
        for (int x = 0; x < width; ++x) {
            matched += q[x] != kInvalidDisparity;
            at_last += q[x] > last;
        }
        band.matched += matched;
        band.at_last += at_last;
    }

    // Quarter-pixel disparities of the accepted pixels (integer winner + sub-pixel offset),
    // kInvalidDisparity / +inf elsewhere.
    void write_semi_dense_row(const Band& band, const std::uint8_t* reason, std::int16_t* q, float* out) const {
        kernels::SemiDenseRow job;
        job.disparity = band.left_d.data();
        job.cost_before = band.cost_before.data();
        job.cost_at = band.left_cost.data();
        job.cost_after = band.cost_after.data();
        job.reason = reason;
        job.refine = params.subpixel;
        job.width = width;
        job.quarters = q;
        job.pixels = out;
        kernels.semi_dense_row(job);
    }

    void compute(const ImageU8& left, const ImageU8& right, StereoResult& result) {
        if (left.channels() != 1 || right.channels() != 1) throw Error("stereo matcher: images must be 8-bit gray");
        if (left.width() != width || left.height() != height || !left.same_size(right))
            throw Error("stereo matcher: built for " + std::to_string(width) + "x" + std::to_string(height) +
                        ", given left " + std::to_string(left.width()) + "x" + std::to_string(left.height()) +
                        " and right " + std::to_string(right.width()) + "x" + std::to_string(right.height()));
        result.disparity.resize(width, height);
        result.semi_dense.resize(width, height);
        result.rejection.resize(width, height);
        const int band_count = static_cast<int>(bands.size());
        auto stage = [&](Stage s) -> double& { return result.stage_ms[static_cast<std::size_t>(s)]; };

        auto t0 = Clock::now();
        pool.parallel_for(band_count, [&](int b) {
            Band& band = bands[static_cast<std::size_t>(b)];
            preprocess_rows(left, params.norm_window, params.texture_min_variance, band.y_begin, band.y_end, band.box,
                            left_norm, params.texture_check ? &left_texture : nullptr, params.simd);
            preprocess_rows(right, params.norm_window, params.texture_min_variance, band.y_begin, band.y_end, band.box,
                            right_norm, nullptr, params.simd);
        });
        stage(Stage::preprocess) = ms_since(t0);

        pool.parallel_for(band_count, [&](int b) { match_band(bands[static_cast<std::size_t>(b)], result); });
        stage(Stage::match) = slowest_band_ms(&Band::match_ms);
        stage(Stage::validate) = slowest_band_ms(&Band::validate_ms);
        stage(Stage::subpixel) = slowest_band_ms(&Band::subpixel_ms);
        result.matched_pixels = result.at_last_disparity_pixels = 0;
        for (const Band& band : bands) {
            result.matched_pixels += band.matched;
            result.at_last_disparity_pixels += band.at_last;
        }

        // Regularisation in two passes over the bands: median and fill of each band's rows, then
        // (after the rows no band could fill are taken from their neighbours) both smoothing
        // passes and the conversion to pixels. The horizontal pass writes `semi`, free by then,
        // so that no band overwrites rows another band's vertical pass still reads.
        pool.parallel_for(band_count, [&](int b) {
            Band& band = bands[static_cast<std::size_t>(b)];
            auto t = Clock::now();
            median_filter_rows(semi, params.median_window, band.y_begin, band.y_end, regular,
                               band.median_scratch.data(), params.simd);
            band.median_ms = ms_since(t);
            t = Clock::now();
            if (params.fill)
                for (int y = band.y_begin; y < band.y_end; ++y) fill_row(regular.row(y), width, params.fill_max_gradient);
            band.fill_ms = ms_since(t);
        });
        t0 = Clock::now();
        if (params.fill) fill_empty_rows(regular);
        const double empty_rows_ms = ms_since(t0);
        const int smooth = params.smooth_window;
        pool.parallel_for(band_count, [&](int b) {
            Band& band = bands[static_cast<std::size_t>(b)];
            const auto t = Clock::now();
            const DisparityQ* dense = &regular;
            if (smooth > 1) {
                vertical_median_rows(regular, smooth, band.y_begin, band.y_end, smoothed, params.simd);
                horizontal_median_rows(smoothed, smooth, band.y_begin, band.y_end, semi, band.median_scratch.data(),
                                       params.simd);
                dense = &semi;
            }
            for (int y = band.y_begin; y < band.y_end; ++y)
                kernels.quarters_to_pixels(dense->row(y), width, result.disparity.row(y));
            band.smooth_ms = ms_since(t);
        });
        stage(Stage::median) = slowest_band_ms(&Band::median_ms);
        stage(Stage::fill) = slowest_band_ms(&Band::fill_ms) + empty_rows_ms;
        stage(Stage::smooth) = slowest_band_ms(&Band::smooth_ms);
        rebalance_bands();
    }

    // Rows per band follow each band's matching speed over the last frames, so that a thread
    // slowed down (another load on its core, or a slower core) gets fewer rows. The pool's
    // caller always takes band 0 first, so a band mostly stays with its thread. Results do not
    // depend on where bands start.
    void rebalance_bands() {
        const int n = static_cast<int>(bands.size());
        if (n < 2) return;
        double total = 0;
        for (Band& band : bands) {
            const double ms = band.match_ms + band.validate_ms + band.subpixel_ms;
            if (ms <= 0) return;
            const double speed = (band.y_end - band.y_begin) / ms;
            band.rows_per_ms = band.rows_per_ms > 0 ? 0.8 * band.rows_per_ms + 0.2 * speed : speed;
            total += band.rows_per_ms;
        }
        const int min_rows = std::max(1, height / (4 * n));
        int y = 0;
        double share_sum = 0;
        for (int b = 0; b < n; ++b) {
            Band& band = bands[static_cast<std::size_t>(b)];
            share_sum += band.rows_per_ms / total;
            const int rest = n - 1 - b;  // bands after this one, each keeps min_rows
            const int end = b == n - 1 ? height
                                       : std::clamp(static_cast<int>(share_sum * height + 0.5), y + min_rows,
                                                    height - rest * min_rows);
            band.y_begin = y;
            band.y_end = end;
            y = end;
        }
    }
};

StereoMatcher::StereoMatcher(const StereoParams& params, int width, int height, ThreadPool& pool)
    : impl_(std::make_unique<Impl>(params, width, height, pool)) {}
StereoMatcher::~StereoMatcher() = default;
StereoMatcher::StereoMatcher(StereoMatcher&&) noexcept = default;
StereoMatcher& StereoMatcher::operator=(StereoMatcher&&) noexcept = default;

void StereoMatcher::compute(const ImageU8& left, const ImageU8& right, StereoResult& result) {
    impl_->compute(left, right, result);
}
const StereoParams& StereoMatcher::params() const { return impl_->params; }
int StereoMatcher::width() const { return impl_->width; }
int StereoMatcher::height() const { return impl_->height; }

}  // namespace videt::stereo
