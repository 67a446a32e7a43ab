#pragma once
// The disparity map of the regularisation stages (median, fill, smooth): left-referenced
// disparity in quarter pixels (px · 4, int16), kInvalidDisparity where unknown.
#include <cstdint>

#include "videt/image.hpp"

namespace videt::stereo {

using DisparityQ = Image<std::int16_t>;  // disparity in quarter pixels
inline constexpr std::int16_t kInvalidDisparity = -1;

}  // namespace videt::stereo
