#pragma once
// Background fill: the simple hole filling of the OpenCV baselines' "+fill" columns
// (docs/stereo.md, videt-baseline).
// Disparities in px; +inf or NaN marks a hole.
#include "videt/image.hpp"

namespace videt::eval {

// Fills every run of holes on a row with the smaller of the disparities of the nearest valid
// pixels left and right of the run (the farther, background surface: occluded pixels belong to
// it); a run that touches the image border takes its one valid neighbour; a row without any
// valid pixel stays as it is. `disparity` must have 1 channel (videt::Error otherwise).
void fill_holes_from_background(ImageF32& disparity);

}  // namespace videt::eval
