#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "videt/stereo/fill.hpp"

namespace videt::stereo {
namespace {
// round(a / b) for b > 0, halves away from zero
inline int div_round(int a, int b) { return a >= 0 ? (2 * a + b) / (2 * b) : -((-2 * a + b) / (2 * b)); }
}  // namespace

void fill_row(std::int16_t* d, int width, double max_gradient) {
    int x = 0;
    while (x < width) {
        // Known values are >= 0 and unknown ones -1: skip four known at a time by their sign bits.
        for (std::uint64_t four; x + 4 <= width; x += 4) {
            std::memcpy(&four, d + x, sizeof four);
            if (four & 0x8000800080008000ull) break;
        }
        if (x >= width) break;
        if (d[x] != kInvalidDisparity) {
            ++x;
            continue;
        }
        const int begin = x;
        while (x < width && d[x] == kInvalidDisparity) ++x;
        const int end = x;  // run is [begin, end)
        const bool has_left = begin > 0;
        const bool has_right = end < width;
        if (!has_left && !has_right) return;  // nothing known on this row
        if (!has_left || !has_right) {
            std::fill(d + begin, d + end, has_left ? d[begin - 1] : d[end]);
            continue;
        }
        const int dl = d[begin - 1];
        const int dr = d[end];
        const int steps = end - begin + 1;
        // gradient in px/px: |dr - dl| / 4 / steps (values are quarter pixels)
        if (std::abs(dr - dl) <= 4.0 * max_gradient * steps) {
            for (int i = begin; i < end; ++i)
                d[i] = static_cast<std::int16_t>(dl + div_round((dr - dl) * (i - begin + 1), steps));
        } else {
            std::fill(d + begin, d + end, static_cast<std::int16_t>(std::min(dl, dr)));
        }
    }
}

void fill_empty_rows(DisparityQ& disparity) {
    const int w = disparity.width();
    const int h = disparity.height();
    auto known = [&](int y) { return disparity(0, y) != kInvalidDisparity; };  // fill_row fills all or none
    for (int y = 0; y < h; ++y) {
        if (known(y)) continue;
        int up = y - 1, down = y + 1;
        while (up >= 0 && !known(up)) --up;
        while (down < h && !known(down)) ++down;
        const bool has_up = up >= 0, has_down = down < h;
        if (!has_up && !has_down) return;  // the whole map is unknown
        if (has_up && has_down && y - up == down - y) {  // as near: the smaller disparity, pixel by pixel
            for (int x = 0; x < w; ++x) disparity(x, y) = std::min(disparity(x, up), disparity(x, down));
            continue;
        }
        const int source = !has_down || (has_up && y - up < down - y) ? up : down;
        std::copy(disparity.row(source), disparity.row(source) + w, disparity.row(y));
    }
}

}  // namespace videt::stereo
