#include "videt/eval/background_fill.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "videt/error.hpp"

namespace videt::eval {

void fill_holes_from_background(ImageF32& disparity) {
    if (disparity.channels() != 1)
        throw Error("background fill: expected a 1-channel disparity map, got " +
                    std::to_string(disparity.channels()) + " channels");
    const int width = disparity.width();
    for (int y = 0; y < disparity.height(); ++y) {
        float* row = disparity.row(y);
        int x = 0;
        while (x < width) {
            if (std::isfinite(row[x])) {
                ++x;
                continue;
            }
            const int run_begin = x;
            while (x < width && !std::isfinite(row[x])) ++x;
            const int run_end = x;  // one past the run
            const bool has_left = run_begin > 0;
            const bool has_right = run_end < width;
            if (!has_left && !has_right) continue;  // the whole row is a hole
            float value;
            if (has_left && has_right) value = std::min(row[run_begin - 1], row[run_end]);
            else value = has_left ? row[run_begin - 1] : row[run_end];
            std::fill(row + run_begin, row + run_end, value);
        }
    }
}

}  // namespace videt::eval
