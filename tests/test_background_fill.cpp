// Background fill of holes: hand cases and a brute-force reference on random maps.
#include "videt/eval/background_fill.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "videt/error.hpp"

namespace {

using videt::ImageF32;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

ImageF32 row_image(const std::vector<float>& values) {
    ImageF32 image(static_cast<int>(values.size()), 1, 1);
    for (std::size_t i = 0; i < values.size(); ++i) image.data()[i] = values[i];
    return image;
}

std::vector<float> filled(const std::vector<float>& values) {
    ImageF32 image = row_image(values);
    videt::eval::fill_holes_from_background(image);
    return {image.data(), image.data() + image.size()};
}

TEST(BackgroundFill, HandCases) {
    EXPECT_EQ(filled({5, kInf, kInf, 3}), (std::vector<float>{5, 3, 3, 3}));
    EXPECT_EQ(filled({2, kInf, 7}), (std::vector<float>{2, 2, 7}));
    EXPECT_EQ(filled({kInf, kInf, 4, kNaN, 6, kInf}), (std::vector<float>{4, 4, 4, 4, 6, 6}));
    EXPECT_EQ(filled({1.5f, 2.5f}), (std::vector<float>{1.5f, 2.5f}));
    const auto empty_row = filled({kInf, kNaN, kInf});
    EXPECT_TRUE(std::isinf(empty_row[0]));
    EXPECT_TRUE(std::isnan(empty_row[1]));
    EXPECT_TRUE(std::isinf(empty_row[2]));
    ImageF32 rgb(2, 2, 3);
    EXPECT_THROW(videt::eval::fill_holes_from_background(rgb), videt::Error);
}

TEST(BackgroundFill, MatchesPerPixelReference) {
    const int w = 53, h = 17;
    ImageF32 map(w, h, 1);
    std::uint32_t state = 7;
    for (std::size_t i = 0; i < map.size(); ++i) {
        state = state * 1664525u + 1013904223u;
        const std::uint32_t r = state >> 8;
        map.data()[i] = (r % 100) < 45 ? kInf : static_cast<float>(r % 64) * 0.25f;
    }
    for (int x = 0; x < w; ++x) map(x, 3) = kInf;  // one row without any estimate
    ImageF32 out = map;
    videt::eval::fill_holes_from_background(out);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float d = map(x, y);
            if (std::isfinite(d)) {
                EXPECT_EQ(out(x, y), d);
                continue;
            }
            // Nearest valid pixel on each side, scanning outward from this pixel.
            float left = kInf, right = kInf;
            for (int l = x - 1; l >= 0; --l)
                if (std::isfinite(map(l, y))) {
                    left = map(l, y);
                    break;
                }
            for (int r = x + 1; r < w; ++r)
                if (std::isfinite(map(r, y))) {
                    right = map(r, y);
                    break;
                }
            const float expected = std::min(left, right);  // inf when both sides are missing
            EXPECT_EQ(out(x, y), expected) << x << "," << y;
        }
}

}  // namespace
