#pragma once
// Small helpers shared by the subcommands: terminal progress, timing statistics, sizes.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "videt/error.hpp"

namespace videt::cli {

// A progress line on stderr, redrawn in place, shown only when stderr is a terminal.
class Progress {
public:
    explicit Progress(std::string what) : what_(std::move(what)), enabled_(::isatty(2) == 1) {}
    ~Progress() { finish(); }
    void update(int done, int total, const std::string& detail = {}) {
        if (!enabled_) return;
        std::fprintf(stderr, "\r\033[K%s %d/%d %s", what_.c_str(), done, total, detail.c_str());
        std::fflush(stderr);
        shown_ = true;
    }
    void finish() {
        if (enabled_ && shown_) std::fprintf(stderr, "\r\033[K");
        shown_ = false;
    }

private:
    std::string what_;
    bool enabled_;
    bool shown_ = false;
};

inline double median_of(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// "WIDTHxHEIGHT" (an image size, px) → {width, height}, each in [min, 4096]; throws
// videt::Error naming the option otherwise.
inline std::pair<int, int> parse_image_size(const std::string& text, const std::string& option, int min_width = 64,
                                            int min_height = 48) {
    const auto x = text.find('x');
    int w = 0, h = 0;
    try {
        if (x == std::string::npos) throw std::invalid_argument("no x");
        std::size_t used_w = 0, used_h = 0;
        w = std::stoi(text.substr(0, x), &used_w);
        h = std::stoi(text.substr(x + 1), &used_h);
        if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
        throw Error(option + " " + text + ": expected WIDTHxHEIGHT, e.g. 640x480");
    }
    if (w < min_width || h < min_height || w > 4096 || h > 4096)
        throw Error(option + " " + text + ": from " + std::to_string(min_width) + "x" + std::to_string(min_height) +
                    " to 4096x4096");
    return {w, h};
}

}  // namespace videt::cli
