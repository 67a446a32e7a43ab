#include "videt/stereo/params.hpp"

#include <cmath>
#include <string>

#include "videt/error.hpp"

namespace videt::stereo {
namespace {
void require(bool ok, const char* field, const std::string& problem) {
    if (!ok) throw ParameterError(std::string("StereoParams::") + field, problem);
}
bool odd_in(int v, int lo, int hi) { return v % 2 == 1 && v >= lo && v <= hi; }
}  // namespace

void StereoParams::validate(int width, int height) const {
    if (!(width > 0 && height > 0))
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) + " is empty");
    if (std::int64_t{width} * height > kMaxStereoPixels)
        throw Error("image size " + std::to_string(width) + "x" + std::to_string(height) + " is more than the matcher takes (" +
                    std::to_string(kMaxStereoPixels) + " pixels a view)");
    require(min_disparity >= 0, "min_disparity", std::to_string(min_disparity) + " must be >= 0");
    require(max_disparity >= min_disparity, "max_disparity",
            std::to_string(max_disparity) + " must be >= the minimum disparity (" + std::to_string(min_disparity) + ")");
    require(max_disparity < width, "max_disparity",
            std::to_string(max_disparity) + " must be less than the image width (" + std::to_string(width) + ")");
    require(max_disparity <= 4000, "max_disparity", std::to_string(max_disparity) + " exceeds 4000");
    require(odd_in(window, 3, 15), "window", std::to_string(window) + " must be odd, from 3 to 15");
    require(cost_truncation >= 1 && cost_truncation <= 255, "cost_truncation",
            std::to_string(cost_truncation) + " must be from 1 to 255");
    require(odd_in(norm_window, 3, 31), "norm_window", std::to_string(norm_window) + " must be odd, from 3 to 31");
    require(left_right_tolerance_px >= 0, "left_right_tolerance_px", "must be >= 0");
    require(std::isfinite(texture_min_variance) && texture_min_variance >= 0, "texture_min_variance", "must be >= 0");
    require(median_window == 0 || median_window == 1 || odd_in(median_window, 3, 15), "median_window",
            std::to_string(median_window) + " must be 0, 1 or odd from 3 to 15");
    require(smooth_window == 0 || smooth_window == 1 || odd_in(smooth_window, 3, 15), "smooth_window",
            std::to_string(smooth_window) + " must be 0, 1 or odd from 3 to 15");
    require(simd_supported(simd), "simd", std::string(simd_name(simd)) + " is not supported by this CPU");
    require(std::isfinite(fill_max_gradient) && fill_max_gradient >= 0, "fill_max_gradient", "must be >= 0");
}

}  // namespace videt::stereo
