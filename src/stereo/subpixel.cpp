#include "videt/stereo/subpixel.hpp"

#include <algorithm>

namespace videt::stereo {

int subpixel_offset_quarters(int cost_before, int cost_at_d, int cost_after) {
    const int den = 2 * (std::max(cost_before, cost_after) - cost_at_d);
    if (den <= 0) return 0;  // flat: no information
    const int num = 4 * (cost_before - cost_after);  // offset in quarters = num / den
    // Round to nearest, halves away from zero, in integers.
    const int q = num >= 0 ? (2 * num + den) / (2 * den) : -((-2 * num + den) / (2 * den));
    return std::clamp(q, -2, 2);
}

}  // namespace videt::stereo
