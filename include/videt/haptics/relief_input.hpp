#pragma once
// What `videt explore` can explore: a relief built from a disparity map — PFM (px, +inf =
// invalid) or 8/16-bit PNG/PNM ground truth with disparity = value / gt_scale (0 = invalid),
// optionally cropped to a region — or a relief model saved as PLY by this project's writer
// (`videt relief -o X.ply`, `videt explore --export-relief X.ply`), read back onto its grid.
#include <array>
#include <memory>
#include <string>

#include "videt/relief/relief_model.hpp"

namespace videt::haptics {

struct ReliefInputOptions {
    double gt_scale = 0.0;             // PNG/PNM input: disparity = value / gt_scale; needed for them
    bool crop = false;                 // use only the region below (disparity input)
    std::array<int, 4> crop_px{};      // x, y, width, height in pixels
    relief::ReliefParams params;       // the relief defaults: 160 mm wide, 30 mm high
};

// Throws videt::Error with one line naming the file or the option on bad input.
std::shared_ptr<const relief::ReliefModel> load_relief_input(const std::string& path, const ReliefInputOptions& options);

// "X,Y,W,H" in pixels; throws videt::Error naming `option` otherwise.
std::array<int, 4> parse_crop(const std::string& text, const std::string& option = "--crop-px");

}  // namespace videt::haptics
