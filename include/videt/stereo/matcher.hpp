#pragma once
// StereoMatcher: the Videt Stereo Algorithm for one image size. Build it once per size and call
// compute() on every frame: after the first frame nothing is allocated. It splits the rows into
// bands over the thread pool it is given.
#include <array>
#include <cstdint>
#include <memory>

#include "videt/image.hpp"
#include "videt/stereo/params.hpp"
#include "videt/stereo/validate.hpp"  // Rejection, the reason kept per rejected pixel
#include "videt/thread_pool.hpp"

namespace videt::stereo {

// Stages as timed: match = SAD, winner selection and the sub-pixel fit (one fused pass);
// validate = border, texture, left-right and uniqueness checks; subpixel = applying the
// refinement to the accepted pixels.
enum class Stage : int { preprocess, match, validate, subpixel, median, fill, smooth, count };
const char* stage_name(Stage stage);

// The share of matched pixels at the range's last disparity above which `videt stereo` and
// `videt run` warn that the search range ends before the nearest of the scene.
inline constexpr double kSaturatedShare = 0.01;

// The share of `matched` pixels that were at the range's last disparity (0 when none matched).
inline double at_last_disparity_share(std::int64_t at_last, std::int64_t matched) {
    return matched ? static_cast<double>(at_last) / static_cast<double>(matched) : 0.0;
}

struct StereoResult {
    ImageF32 disparity;       // final dense map, px; +inf where still unknown
    ImageF32 semi_dense;      // after validation and sub-pixel, px; +inf where rejected
    ImageU8 rejection;        // Rejection per pixel of semi_dense
    std::array<double, static_cast<int>(Stage::count)> stage_ms{};  // time of each stage, last call
    // Pixels of semi_dense matched (finite), and of them those at the range's last disparity:
    // above max_disparity − 0.5 px, i.e. whose best match was the last level searched, where a
    // scene nearer than the range reaches piles up (more than kSaturatedShare of them: the range
    // is too short).
    std::int64_t matched_pixels = 0, at_last_disparity_pixels = 0;
    double at_last_disparity_share() const {
        return stereo::at_last_disparity_share(at_last_disparity_pixels, matched_pixels);
    }
    // Whether more than kSaturatedShare of them were: the range ends before the nearest of the scene.
    bool saturated() const { return at_last_disparity_share() > kSaturatedShare; }
};

class StereoMatcher {
public:
    // Throws videt::Error if params do not fit the size.
    StereoMatcher(const StereoParams& params, int width, int height, ThreadPool& pool);
    ~StereoMatcher();
    StereoMatcher(StereoMatcher&&) noexcept;
    StereoMatcher& operator=(StereoMatcher&&) noexcept;

    // left and right: 8-bit gray, both of the matcher's size (videt::Error otherwise).
    void compute(const ImageU8& left, const ImageU8& right, StereoResult& result);

    const StereoParams& params() const;
    int width() const;
    int height() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace videt::stereo
