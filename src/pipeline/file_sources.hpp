#pragma once
// The file sources of the core library (no OpenCV): image-sequence pairs and still
// side-by-side or line-interlaced images.
#include <memory>
#include <string>

#include "videt/pipeline/source.hpp"

namespace videt::pipeline {

// LEFT and RIGHT: printf patterns with one integer conversion (numbering from 0 or from 1) or
// folders (their PNG/PGM/PPM files in name order). Checks at open that both exist and have the
// same number of frames; every frame is checked for equal sizes as it is read.
std::unique_ptr<StereoSource> open_image_pairs(const std::string& left, const std::string& right,
                                               const SourceOptions& options);

enum class StillLayout { side_by_side, line_interlaced };
// One still image split into its two views, delivered as the same pair every frame.
std::unique_ptr<StereoSource> open_still_stereo_image(const std::string& path, StillLayout layout,
                                                      const SourceOptions& options);

}  // namespace videt::pipeline
