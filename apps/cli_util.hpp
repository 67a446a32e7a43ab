#pragma once
// Small helpers shared by the subcommands: terminal progress and timing statistics.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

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

}  // namespace videt::cli
