#pragma once
// Plain, obviously-correct reference implementations and test images for the stereo tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "videt/image.hpp"

namespace videt::test {

inline int clamp_index(int i, int n) { return std::clamp(i, 0, n - 1); }

inline ImageU8 random_image(int w, int h, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(0, 255);
    ImageU8 img(w, h);
    for (std::size_t i = 0; i < img.size(); ++i) img.data()[i] = static_cast<std::uint8_t>(dist(rng));
    return img;
}

// Sum of I and I^2 over the (2r+1)^2 window at (x, y), borders replicated.
inline void brute_box_sum(const ImageU8& img, int r, int x, int y, std::uint64_t& s, std::uint64_t& s2) {
    s = s2 = 0;
    for (int j = -r; j <= r; ++j)
        for (int i = -r; i <= r; ++i) {
            const std::uint64_t v = img(clamp_index(x + i, img.width()), clamp_index(y + j, img.height()));
            s += v;
            s2 += v * v;
        }
}

// SAD between windows of two images at left (x, y) and right (x - d, y), borders replicated,
// each |L - R| truncated at `truncation` (255: none).
inline int brute_sad(const ImageU8& l, const ImageU8& r, int radius, int x, int y, int d, int truncation = 255) {
    int sum = 0;
    for (int j = -radius; j <= radius; ++j)
        for (int i = -radius; i <= radius; ++i) {
            const int yy = clamp_index(y + j, l.height());
            sum += std::min(truncation, std::abs(int(l(clamp_index(x + i, l.width()), yy)) -
                                                 int(r(clamp_index(x + i - d, r.width()), yy))));
        }
    return sum;
}

// A smooth random texture (sum of a few sinusoids), sampled at real-valued x: shifting a
// pair by a fractional disparity is exact.
struct SmoothTexture {
    explicit SmoothTexture(std::uint32_t seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> f(0.05, 0.45), ph(0, 6.283), a(10, 30);
        for (auto& w : waves) w = {f(rng), f(rng), ph(rng), a(rng)};
    }
    double operator()(double x, double y) const {
        double v = 128;
        for (const auto& w : waves) v += w[3] * std::sin(w[0] * x + w[1] * y + w[2]);
        return std::clamp(v, 0.0, 255.0);
    }
    std::array<std::array<double, 4>, 6> waves{};
};

}  // namespace videt::test
