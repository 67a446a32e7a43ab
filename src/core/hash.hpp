#pragma once
// Integer hashing for the synthetic scenes' procedural textures and noise (deterministic,
// platform-independent): a 32-bit finaliser (the "lowbias32" constants of C. Wellons' hash
// prospector) and a hash of a grid point and a seed built on it.
#include <cstdint>

namespace videt::detail {

constexpr std::uint32_t mix_bits(std::uint32_t h) {
    h ^= h >> 16;
    h *= 0x7FEB352Du;
    h ^= h >> 15;
    h *= 0x846CA68Bu;
    h ^= h >> 16;
    return h;
}

constexpr std::uint32_t hash_point(std::int32_t x, std::int32_t y, std::uint32_t seed) {
    return mix_bits(seed * 0x9E3779B9u ^ static_cast<std::uint32_t>(x) * 0x85EBCA6Bu ^
                    static_cast<std::uint32_t>(y) * 0xC2B2AE35u);
}

}  // namespace videt::detail
