#include "videt/eval/middlebury.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <utility>

#include "videt/error.hpp"
#include "videt/image_io.hpp"

namespace videt::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

int region_rank(const std::string& name) {
    if (name == "all") return 0;
    if (name == "nonocc") return 1;
    if (name == "disc") return 2;
    return -1;
}

double percent(std::int64_t part, std::int64_t whole) {
    return whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : kNaN;
}

}  // namespace

ImageF32 decode_ground_truth(const ImageU8& encoded, double gt_scale) {
    if (encoded.channels() != 1)
        throw Error("ground truth: expected 1 channel, got " + std::to_string(encoded.channels()));
    if (!(gt_scale > 0) || !std::isfinite(gt_scale))
        throw Error("ground truth: gt_scale must be a positive number, got " + std::to_string(gt_scale));
    ImageF32 disparity(encoded.width(), encoded.height(), 1);
    for (std::size_t i = 0; i < encoded.size(); ++i) {
        const std::uint8_t value = encoded.data()[i];
        disparity.data()[i] = value == 0 ? std::numeric_limits<float>::infinity()
                                         : static_cast<float>(value / gt_scale);
    }
    return disparity;
}

GroundTruth make_ground_truth(ImageF32 disparity, std::string source, const std::vector<MaskImage>& masks) {
    if (disparity.channels() != 1)
        throw Error(source + ": ground truth must have 1 channel, got " + std::to_string(disparity.channels()));
    GroundTruth gt;
    gt.disparity = std::move(disparity);
    gt.source = std::move(source);
    const int width = gt.disparity.width();
    const int height = gt.disparity.height();

    std::array<const MaskImage*, 3> by_rank{};
    for (const MaskImage& mask : masks) {
        const int rank = region_rank(mask.name);
        if (rank < 0)
            throw Error(mask.source + ": unknown mask name '" + mask.name + "' (expected all, nonocc or disc)");
        if (by_rank[rank])
            throw Error(mask.source + ": mask '" + mask.name + "' given twice (also " + by_rank[rank]->source + ")");
        if (mask.image.channels() != 1)
            throw Error(mask.source + ": mask must be 1-channel gray, got " + std::to_string(mask.image.channels()) +
                        " channels");
        if (mask.image.width() != width || mask.image.height() != height)
            throw Error(mask.source + ": mask size " + size_text(mask.image.width(), mask.image.height()) +
                        " does not match ground truth " + gt.source + " (" + size_text(width, height) + ")");
        by_rank[rank] = &mask;
    }

    const std::size_t pixels = gt.disparity.size();
    for (int rank = 0; rank < 3; ++rank) {
        const MaskImage* mask = by_rank[rank];
        if (!mask && rank > 0) continue;
        Region region;
        region.name = rank == 0 ? "all" : rank == 1 ? "nonocc" : "disc";
        region.source = mask ? mask->source : std::string();
        region.selected = ImageU8(width, height, 1);
        for (std::size_t i = 0; i < pixels; ++i) {
            const bool has_gt = std::isfinite(gt.disparity.data()[i]);
            const bool in_mask = !mask || mask->image.data()[i] == 255;
            region.selected.data()[i] = has_gt && in_mask ? 1 : 0;
        }
        gt.regions.push_back(std::move(region));
    }
    return gt;
}

GroundTruth load_ground_truth(const std::string& gt_path, double gt_scale, const std::string& mask_dir) {
    const auto read_gray_8bit = [](const std::string& path, const char* what) {
        const DecodedImage decoded = read_image(path);
        if (decoded.bit_depth != 8 || decoded.samples.channels() != 1)
            throw Error(path + ": " + what + " must be an 8-bit gray image, got " +
                        std::to_string(decoded.bit_depth) + "-bit with " +
                        std::to_string(decoded.samples.channels()) + " channel(s)");
        ImageU8 image(decoded.samples.width(), decoded.samples.height(), 1);
        for (std::size_t i = 0; i < image.size(); ++i)
            image.data()[i] = static_cast<std::uint8_t>(decoded.samples.data()[i]);
        return image;
    };
    if (!(gt_scale > 0) || !std::isfinite(gt_scale))
        throw Error(gt_path + ": gt_scale must be a positive number, got " + std::to_string(gt_scale));
    ImageF32 disparity = decode_ground_truth(read_gray_8bit(gt_path, "ground truth"), gt_scale);

    std::vector<MaskImage> masks;
    if (!mask_dir.empty()) {
        const std::filesystem::path dir(mask_dir);
        std::error_code ec;
        if (!std::filesystem::is_directory(dir, ec)) throw Error(mask_dir + ": mask folder does not exist");
        for (const char* name : {"all", "nonocc", "disc"}) {
            const std::filesystem::path file = dir / (std::string(name) + ".png");
            if (!std::filesystem::exists(file, ec)) continue;
            masks.push_back({name, read_gray_8bit(file.string(), "mask"), file.string()});
        }
    }
    return make_ground_truth(std::move(disparity), gt_path, masks);
}

std::vector<RegionMetrics> evaluate_disparity(const ImageF32& estimate, const GroundTruth& gt,
                                              const std::string& estimate_source) {
    if (estimate.channels() != 1)
        throw Error(estimate_source + ": disparity map must have 1 channel, got " +
                    std::to_string(estimate.channels()));
    if (!estimate.same_size(gt.disparity))
        throw Error(estimate_source + ": size " + size_text(estimate.width(), estimate.height()) +
                    " does not match ground truth " + gt.source + " (" +
                    size_text(gt.disparity.width(), gt.disparity.height()) + ")");

    constexpr std::size_t kThresholds = kBadThresholdsPx.size();
    std::vector<RegionMetrics> results;
    results.reserve(gt.regions.size());
    for (const Region& region : gt.regions) {
        std::int64_t scored = 0, valid = 0;
        std::array<std::int64_t, kThresholds> bad_valid{};
        double sum_abs = 0, sum_squared = 0;
        for (std::size_t i = 0; i < estimate.size(); ++i) {
            if (!region.selected.data()[i]) continue;
            ++scored;
            const float d = estimate.data()[i];
            if (!std::isfinite(d)) continue;
            ++valid;
            const double error = std::abs(static_cast<double>(d) - static_cast<double>(gt.disparity.data()[i]));
            sum_abs += error;
            sum_squared += error * error;
            for (std::size_t t = 0; t < kThresholds; ++t)
                if (error > kBadThresholdsPx[t]) ++bad_valid[t];
        }
        RegionMetrics m;
        m.region = region.name;
        m.scored_pixels = scored;
        m.valid_pixels = valid;
        for (std::size_t t = 0; t < kThresholds; ++t) {
            m.bad_percent[t] = percent(bad_valid[t] + (scored - valid), scored);
            m.bad_valid_percent[t] = percent(bad_valid[t], valid);
        }
        m.density_percent = percent(valid, scored);
        m.mean_abs_error_px = valid > 0 ? sum_abs / static_cast<double>(valid) : kNaN;
        m.rms_error_px = valid > 0 ? std::sqrt(sum_squared / static_cast<double>(valid)) : kNaN;
        results.push_back(std::move(m));
    }
    return results;
}

}  // namespace videt::eval
