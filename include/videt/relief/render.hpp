#pragma once
// Pictures of a relief without a display: a small software renderer (perspective camera,
// z-buffer, Lambert shading, optional texture) that draws the model from the rotated viewpoint
// of the paper's Fig. 6, and the 8-bit disparity preview of Fig. 4.
#include "videt/image.hpp"
#include "videt/relief/relief_model.hpp"

namespace videt::relief {

struct RenderOptions {
    int width_px = 800;
    int height_px = 600;
    // The camera looks at the model's centre, turned yaw_deg about the model's vertical (y)
    // axis (positive: from the right) and raised pitch_deg (positive: from above); 0, 0 is the
    // cameras' own front view.
    double yaw_deg = 40.0;
    double pitch_deg = 20.0;
    double fov_deg = 30.0;
    int supersample = 2;  // render at this multiple of the size and average down (anti-aliasing)
    std::uint8_t background = 255;  // gray level of the background

    void validate() const;  // throws videt::ParameterError naming the field (RenderOptions::size, …)
};

// RGB picture of the model. `texture` (may be empty) as for the exporters: the left image,
// with the disparity map's aspect ratio. Throws videt::Error for an empty model or bad options.
ImageU8 render_relief(const ReliefModel& model, const ImageU8& texture = {}, const RenderOptions& options = {});

// Disparity preview as in Fig. 4: 8-bit gray, levels 1..255 linear over the valid disparity
// range (brighter = nearer), 0 = invalid (+inf, NaN or negative).
ImageU8 disparity_preview(const ImageF32& disparity_px);

}  // namespace videt::relief
