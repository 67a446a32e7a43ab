#pragma once
// Plain, obviously-correct reference implementations and test images for the stereo tests.
// The library keeps the fast paths; what is here is what the tests hold them against.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "videt/image.hpp"
#include "videt/stereo/validate.hpp"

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

// The validation checks of one row of winners (validate.hpp), one at a time, each a plain loop:
// the matcher's path (a SIMD level's own_checks_row, then stereo::claim_accepted) must give the
// same reasons as these run in sequence. Disparities in px, -1 for none.

// reason[x] = border where disparity[x] is -1, else texture where texture_ok (if given) is 0,
// else none.
inline void plain_border_and_texture_check(int width, const std::int16_t* disparity, const std::uint8_t* texture_ok,
                                           std::uint8_t* reason) {
    using stereo::Rejection, stereo::to_byte;
    for (int x = 0; x < width; ++x)
        reason[x] = disparity[x] < 0                  ? to_byte(Rejection::border)
                    : texture_ok && texture_ok[x] == 0 ? to_byte(Rejection::texture)
                                                       : to_byte(Rejection::none);
}

// Left-right consistency of the pixels still accepted: the right view's winner at x - d must
// exist and be within tolerance_px of d, else left_right.
inline void plain_left_right_check(int width, const std::int16_t* disparity, const std::int16_t* right_disparity,
                                   int tolerance_px, std::uint8_t* reason) {
    using stereo::Rejection, stereo::to_byte;
    for (int x = 0; x < width; ++x) {
        if (reason[x] != to_byte(Rejection::none)) continue;
        const int d = disparity[x], right_d = right_disparity[x - d];
        if (right_d < 0 || std::abs(right_d - d) > tolerance_px) reason[x] = to_byte(Rejection::left_right);
    }
}

// Uniqueness by a single matching phase (Di Stefano, Marchionni & Mattoccia 2004): the pixels
// still accepted, in x order, each claim right pixel x - d. A claim on a right pixel whose holder
// has a strictly higher cost evicts the holder (uniqueness); otherwise the claimant is rejected.
inline void plain_uniqueness_check(int width, const std::int16_t* disparity, const std::uint16_t* cost,
                                   std::uint8_t* reason) {
    using stereo::Rejection, stereo::to_byte;
    std::vector<int> holder(static_cast<std::size_t>(width), -1);  // of each right pixel
    for (int x = 0; x < width; ++x) {
        if (reason[x] != to_byte(Rejection::none)) continue;
        int& h = holder[static_cast<std::size_t>(x - disparity[x])];
        if (h >= 0 && cost[x] >= cost[h]) {
            reason[x] = to_byte(Rejection::uniqueness);
        } else {
            if (h >= 0) reason[h] = to_byte(Rejection::uniqueness);
            h = x;
        }
    }
}

}  // namespace videt::test
