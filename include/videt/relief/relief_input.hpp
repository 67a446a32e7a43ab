#pragma once
// A relief to explore, from what a user has on disk: a disparity map (read_disparity: PFM, or
// 8/16-bit PNG/PNM with disparity = value / disparity_scale), optionally cropped to a region and
// built with `params`, or a relief model saved as PLY by this project's writer (read_ply_relief).
#include <array>
#include <memory>
#include <string>

#include "videt/relief/relief_model.hpp"

namespace videt::relief {

struct ReliefInputOptions {
    double disparity_scale = 0.0;      // PNG/PNM input: disparity = value / scale; needed for them
    bool crop = false;                 // use only the region below (disparity input)
    std::array<int, 4> crop_px{};      // x, y, width, height in pixels
    ReliefParams params;               // the relief defaults: 160 mm wide, 30 mm high
};

// Tells a PLY model from a disparity map by the file's signature. Throws videt::Error naming
// the file, or videt::ParameterError naming the ReliefInputOptions field, on bad input.
std::shared_ptr<const ReliefModel> load_relief_input(const std::string& path, const ReliefInputOptions& options);

// "X,Y,W,H" in pixels; throws videt::ParameterError naming `parameter` otherwise.
std::array<int, 4> parse_crop(const std::string& text, const std::string& parameter = "ReliefInputOptions::crop_px");

}  // namespace videt::relief
