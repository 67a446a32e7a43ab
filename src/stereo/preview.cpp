#include "videt/stereo/preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "videt/error.hpp"
#include "videt/stereo/validate.hpp"

namespace videt::stereo {
namespace {

// 0..1 -> 1..255 level, brighter = nearer
int level(float d, float lo, float hi) {
    const float t = hi > lo ? (d - lo) / (hi - lo) : 1.0f;
    return 1 + static_cast<int>(std::lround(254.0f * std::clamp(t, 0.0f, 1.0f)));
}

// A compact approximation of the Turbo colour map (Mikhailov 2019), as a polynomial in t.
std::array<std::uint8_t, 3> turbo(float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    const float r = 0.13572138f + t * (4.61539260f + t * (-42.66032258f + t * (132.13108234f + t * (-152.94239396f + t * 59.28637943f))));
    const float g = 0.09140261f + t * (2.19418839f + t * (4.84296658f + t * (-14.18503333f + t * (4.27729857f + t * 2.82956604f))));
    const float b = 0.10667330f + t * (12.64194608f + t * (-60.58204836f + t * (110.36276771f + t * (-89.90310912f + t * 27.34824973f))));
    auto byte = [](float v) { return static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f))); };
    return {byte(r), byte(g), byte(b)};
}

}  // namespace

ImageU8 disparity_preview(const ImageF32& disparity, float lo, float hi) {
    ImageU8 out(disparity.width(), disparity.height(), 1, 0);
    for (std::size_t i = 0; i < disparity.size(); ++i) {
        const float d = disparity.data()[i];
        if (std::isfinite(d)) out.data()[i] = static_cast<std::uint8_t>(level(d, lo, hi));
    }
    return out;
}

ImageU8 disparity_preview_color(const ImageF32& disparity, float lo, float hi) {
    ImageU8 out(disparity.width(), disparity.height(), 3, 0);
    for (std::size_t i = 0; i < disparity.size(); ++i) {
        const float d = disparity.data()[i];
        if (!std::isfinite(d)) continue;
        const auto c = turbo(hi > lo ? (d - lo) / (hi - lo) : 1.0f);
        std::copy(c.begin(), c.end(), out.data() + 3 * i);
    }
    return out;
}

ImageU8 rejection_preview(const ImageF32& semi, const ImageU8& rejection, float lo, float hi) {
    if (semi.width() != rejection.width() || semi.height() != rejection.height()) throw Error("rejection_preview: map and reasons differ in size");
    static constexpr std::array<std::array<std::uint8_t, 3>, 5> colours{{
        {0, 0, 0}, {40, 80, 255}, {255, 220, 0}, {230, 20, 20}, {230, 0, 230}}};
    ImageU8 out(semi.width(), semi.height(), 3, 0);
    for (std::size_t i = 0; i < semi.size(); ++i) {
        const int reason = rejection.data()[i];
        std::uint8_t* px = out.data() + 3 * i;
        if (reason == static_cast<int>(Rejection::none) && std::isfinite(semi.data()[i])) {
            const auto g = static_cast<std::uint8_t>(level(semi.data()[i], lo, hi));
            px[0] = px[1] = px[2] = g;
        } else if (reason < static_cast<int>(colours.size())) {
            std::copy(colours[reason].begin(), colours[reason].end(), px);
        }
    }
    return out;
}

ImageU8 error_preview(const ImageF32& disparity, const ImageF32& gt) {
    if (!disparity.same_size(gt)) throw Error("error_preview: disparity and ground truth differ in size");
    ImageU8 out(gt.width(), gt.height(), 3, 0);
    for (std::size_t i = 0; i < gt.size(); ++i) {
        const float g = gt.data()[i];
        if (!std::isfinite(g) || g <= 0) continue;
        const float d = disparity.data()[i];
        const float e = std::isfinite(d) ? std::fabs(d - g) : std::numeric_limits<float>::infinity();
        std::uint8_t* px = out.data() + 3 * i;
        if (e <= 1.0f) { px[0] = px[1] = px[2] = 110; }
        else if (e <= 2.0f) { px[0] = 255; px[1] = 150; px[2] = 0; }
        else { px[0] = 230; px[1] = 20; px[2] = 20; }
    }
    return out;
}

}  // namespace videt::stereo
