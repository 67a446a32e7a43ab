#pragma once
// Middlebury-style scoring of a disparity map against ground truth: |d - d_gt| over the pixels
// that have ground truth, bad-pixel rates over the masks all / nonocc / disc (docs/stereo.md).
// Disparities are in pixels, left-referenced. In an estimate, +inf or NaN (any non-finite value)
// means "no estimate here"; such a pixel counts as bad in the bad-pixel rates.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "videt/image.hpp"

namespace videt::eval {

// Bad-pixel thresholds, px: a scored pixel is bad when |d - d_gt| > threshold or d is invalid.
inline constexpr std::array<double, 4> kBadThresholdsPx{0.5, 1.0, 2.0, 4.0};

// Ground-truth disparity, px, from the Middlebury 8-bit encoding: value / gt_scale, and +inf
// where the value is 0 (no ground truth). `encoded` must have 1 channel; gt_scale > 0.
ImageF32 decode_ground_truth(const ImageU8& encoded, double gt_scale);

// A Middlebury evaluation mask as read from its file: 255 = in the region, anything else = out.
struct MaskImage {
    std::string name;    // "all", "nonocc" or "disc"
    ImageU8 image;       // 1 channel, the ground truth's size
    std::string source;  // the file it came from, for messages
};

// One scoring region: the pixels where `selected` is 1. Always a subset of the pixels that
// have ground truth.
struct Region {
    std::string name;    // "all", "nonocc" or "disc"
    ImageU8 selected;    // 1 = scored, 0 = not
    std::string source;  // mask file it came from; empty when derived from the ground truth
};

// Ground truth ready for scoring.
struct GroundTruth {
    ImageF32 disparity;           // px; +inf where unknown
    std::string source;           // the file it came from, for messages
    std::vector<Region> regions;  // "all" first, then "nonocc" and "disc" where their masks exist
};

// Builds the scoring regions: "all" is the all mask where one is given, otherwise every pixel
// with ground truth; "nonocc" and "disc" are their masks' 255 pixels; each is intersected with
// the pixels that have ground truth. Throws videt::Error naming the mask's source when a mask is
// not 1 channel, is not the ground truth's size, or has a name other than all/nonocc/disc.
GroundTruth make_ground_truth(ImageF32 disparity, std::string source, const std::vector<MaskImage>& masks);

// Reads an 8-bit gray ground-truth file (PNG/PGM), decodes it with gt_scale, and reads the masks
// all.png, nonocc.png and disc.png from mask_dir where they exist (mask_dir empty: no masks).
// Throws videt::Error naming the file on unreadable, non-8-bit-gray or mismatched files.
GroundTruth load_ground_truth(const std::string& gt_path, double gt_scale, const std::string& mask_dir = "");

// The scores of an estimate over one region. Percentages are 0..100. Figures that have no pixel
// to average over (an empty region, or no valid estimate in it) are NaN.
struct RegionMetrics {
    std::string region;
    std::int64_t scored_pixels = 0;  // pixels of the region (all of them have ground truth)
    std::int64_t valid_pixels = 0;   // of those, the ones with a valid (finite) estimate
    std::array<double, kBadThresholdsPx.size()> bad_percent{};        // of scored pixels; invalid = bad
    std::array<double, kBadThresholdsPx.size()> bad_valid_percent{};  // of valid pixels only
    double density_percent = 0;      // 100 * valid_pixels / scored_pixels
    double mean_abs_error_px = 0;    // mean |d - d_gt| over valid pixels
    double rms_error_px = 0;         // sqrt(mean (d - d_gt)^2) over valid pixels
};

// Scores `estimate` (1 channel, the ground truth's size) over every region of `gt`, in the order
// of gt.regions. Throws videt::Error naming estimate_source and the ground truth's source when
// the sizes differ or the estimate has more than one channel.
std::vector<RegionMetrics> evaluate_disparity(const ImageF32& estimate, const GroundTruth& gt,
                                              const std::string& estimate_source = "estimate");

}  // namespace videt::eval
