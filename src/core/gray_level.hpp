#pragma once
// A rendered intensity to an 8-bit gray level: std::lround, clamped to 0..255, without the
// library call (it was a quarter of the synthetic renderer's time). For |g| < 2^31 the
// truncation and the remainder g - trunc(g) are exact, and a remainder of exactly ±0.5 rounds
// away from zero, as lround does; larger values and NaN take lround itself.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace videt::detail {

inline std::uint8_t gray_level(float g) {
    if (!(std::fabs(g) < 2147483520.0f)) return static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
    int i = static_cast<int>(g);
    const float rest = g - static_cast<float>(i);
    i += (rest >= 0.5f) - (rest <= -0.5f);
    return static_cast<std::uint8_t>(std::clamp(i, 0, 255));
}

}  // namespace videt::detail
