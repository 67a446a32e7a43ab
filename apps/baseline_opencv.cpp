// videt-baseline: OpenCV's block matchers on the Middlebury scene folders, scored with the same
// evaluation library as `videt eval` (docs/stereo.md). These are the baselines the VSA must beat:
// StereoBM 9x9 and 15x15, StereoSGBM 3x3, each without and with "+fill" (holes filled from the
// background side of the scanline). One OpenCV thread; time = median per pair over --repeat runs.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "eval_report.hpp"
#include "videt/error.hpp"
#include "videt/eval/background_fill.hpp"
#include "videt/eval/benchmark.hpp"
#include "videt/eval/scene.hpp"

namespace {

using videt::ImageF32;
using videt::ImageU8;

enum class Matcher { block, semi_global };

struct BaselineMethod {
    std::string id;    // command-line name
    std::string name;  // printed name
    Matcher matcher;
    int block_size;    // px, odd
    bool fill;
};

const std::vector<BaselineMethod> kMethods{
    {"bm9", "StereoBM 9x9", Matcher::block, 9, false},
    {"bm9+fill", "StereoBM 9x9 + fill", Matcher::block, 9, true},
    {"bm15", "StereoBM 15x15", Matcher::block, 15, false},
    {"bm15+fill", "StereoBM 15x15 + fill", Matcher::block, 15, true},
    {"sgbm3", "StereoSGBM 3x3", Matcher::semi_global, 3, false},
    {"sgbm3+fill", "StereoSGBM 3x3 + fill", Matcher::semi_global, 3, true},
};

// OpenCV needs a multiple of 16 disparity levels; levels 0..max_disparity must all be searched.
int disparity_levels(int max_disparity) { return (max_disparity + 1 + 15) / 16 * 16; }

// SGBM smoothness penalties for one gray channel: P1 = 8 * 3^2, P2 = 32 * 3^2 (OpenCV's sample).
constexpr int kSgbmP1 = 8 * 9;
constexpr int kSgbmP2 = 32 * 9;

cv::Ptr<cv::StereoMatcher> make_matcher(const BaselineMethod& m, int levels) {
    if (m.matcher == Matcher::block) return cv::StereoBM::create(levels, m.block_size);
    return cv::StereoSGBM::create(0, levels, m.block_size, kSgbmP1, kSgbmP2, 0, 0, 0, 0, 0, cv::StereoSGBM::MODE_SGBM);
}

cv::Mat as_mat(const ImageU8& image) {
    return cv::Mat(image.height(), image.width(), CV_8UC1, const_cast<std::uint8_t*>(image.data()), image.stride());
}

// OpenCV's fixed-point disparity (CV_16S, 1/16 px) as float px; below the minimum disparity
// (OpenCV's "invalid", (min_disparity - 1) * 16) becomes +inf.
ImageF32 to_float_disparity(const cv::Mat& fixed, int min_disparity) {
    ImageF32 out(fixed.cols, fixed.rows, 1);
    const int invalid_below = min_disparity * 16;
    for (int y = 0; y < fixed.rows; ++y) {
        const std::int16_t* src = fixed.ptr<std::int16_t>(y);
        float* dst = out.row(y);
        for (int x = 0; x < fixed.cols; ++x)
            dst[x] = src[x] < invalid_below ? std::numeric_limits<float>::infinity() : src[x] / 16.0f;
    }
    return out;
}

videt::eval::DisparityMethod opencv_method(const BaselineMethod& m, int repeat) {
    return [m, repeat](const videt::eval::Scene& scene, const ImageU8& left, const ImageU8& right) {
        const int levels = disparity_levels(scene.max_disparity);
        if (levels + m.block_size > left.width())
            throw videt::Error(scene.folder.string() + ": " + std::to_string(levels) +
                               " disparity levels do not fit the image width " + std::to_string(left.width()));
        cv::Ptr<cv::StereoMatcher> matcher = make_matcher(m, levels);
        const cv::Mat left_mat = as_mat(left), right_mat = as_mat(right);
        cv::Mat fixed;
        videt::eval::MethodOutput out;
        std::vector<double> times_ms;
        for (int i = 0; i < repeat; ++i) {
            const auto start = std::chrono::steady_clock::now();
            matcher->compute(left_mat, right_mat, fixed);
            ImageF32 raw = to_float_disparity(fixed, 0);
            ImageF32 disparity = raw;
            if (m.fill) videt::eval::fill_holes_from_background(disparity);
            times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
            out.disparity = std::move(disparity);
            if (m.fill) out.semi_dense = std::move(raw);
        }
        out.time_ms = videt::cli::median_of(times_ms);
        return out;
    };
}

nlohmann::json method_settings(const BaselineMethod& m, int repeat) {
    nlohmann::json s{{"opencv", CV_VERSION},
                     {"matcher", m.matcher == Matcher::block ? "cv::StereoBM" : "cv::StereoSGBM"},
                     {"block_size", m.block_size},
                     {"min_disparity", 0},
                     {"num_disparities", "scene.json max_disparity + 1, rounded up to a multiple of 16"},
                     {"fill", m.fill ? "holes filled from the background side of the scanline" : "none"},
                     {"threads", cv::getNumThreads()},
                     {"repeat", repeat},
                     {"time", "median compute + conversion (+ fill) per pair, ms"}};
    if (m.matcher == Matcher::block) {
        s["other_parameters"] = "OpenCV defaults (prefilter xsobel 9/cap 31, texture 10, uniqueness 15, no speckle filter)";
    } else {
        s["P1"] = kSgbmP1;
        s["P2"] = kSgbmP2;
        s["mode"] = "MODE_SGBM";
        s["other_parameters"] = "OpenCV defaults (disp12MaxDiff 0, preFilterCap 0, uniqueness 0, no speckle filter)";
    }
    return s;
}

struct Options {
    std::string scenes;
    std::vector<std::string> methods;
    int repeat = 3;
    bool json = false;
};

int run(const Options& o) {
    if (o.repeat < 1) throw videt::Error("--repeat: must be at least 1");
    std::vector<BaselineMethod> chosen;
    for (const std::string& id : o.methods) {
        const auto it = std::find_if(kMethods.begin(), kMethods.end(), [&](const BaselineMethod& m) { return m.id == id; });
        if (it == kMethods.end())
            throw videt::Error("--methods: unknown method '" + id +
                               "' (bm9, bm9+fill, bm15, bm15+fill, sgbm3, sgbm3+fill)");
        chosen.push_back(*it);
    }
    if (chosen.empty()) chosen = kMethods;
    const auto scenes = videt::eval::list_scenes(o.scenes);
    cv::setNumThreads(1);

    std::vector<videt::eval::BenchmarkResult> results;
    videt::cli::Progress progress("baseline:");
    for (const BaselineMethod& m : chosen) {
        results.push_back(videt::eval::run_benchmark(
            scenes, opencv_method(m, o.repeat), [&](std::size_t index, std::size_t count, const videt::eval::Scene& s) {
                progress.update(static_cast<int>(index + 1), static_cast<int>(count), m.name + " " + s.name);
            }));
    }
    progress.finish();

    if (o.json) {
        nlohmann::json methods = nlohmann::json::array();
        for (std::size_t i = 0; i < chosen.size(); ++i)
            methods.push_back(videt::cli::benchmark_json(chosen[i].id, method_settings(chosen[i], o.repeat), results[i]));
        std::cout << nlohmann::json{{"methods", methods}}.dump(2) << "\n";
        return 0;
    }
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        std::printf("==== %s (OpenCV %s, 1 thread, time = median of %d run(s))\n\n", chosen[i].name.c_str(),
                    CV_VERSION, o.repeat);
        for (const auto& scene : results[i].scenes) std::printf("%s\n", videt::cli::scene_table(scene).c_str());
        std::printf("%s\n", videt::cli::mean_table(results[i]).c_str());
    }
    // Summary: bad > 1 px over all GT pixels (holes = bad), density and time, scene by method.
    std::string header = fmt::format("{:<10}", "scene");
    for (const auto& m : chosen) header += fmt::format(" | {:^21}", m.id);
    std::printf("summary: bad>1 px %% over all GT pixels (holes = bad) / density %% / ms per pair\n%s\n",
                header.c_str());
    const auto cell = [](const videt::eval::RegionMetrics& all, double time_ms) {
        return fmt::format(" | {:6.2f} {:6.2f} {:7.2f}", all.bad_percent[1], all.density_percent, time_ms);
    };
    for (std::size_t s = 0; s < scenes.size(); ++s) {
        std::string line = fmt::format("{:<10}", scenes[s].folder.filename().string());
        for (const auto& r : results) line += cell(r.scenes[s].dense.at(0), r.scenes[s].time_ms);
        std::printf("%s\n", line.c_str());
    }
    std::string mean_line = fmt::format("{:<10}", "mean");
    for (const auto& r : results) mean_line += cell(r.mean_dense.at(0).mean, r.mean_time_ms);
    std::printf("%s\n", mean_line.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"videt-baseline: OpenCV StereoBM / StereoSGBM on Middlebury scene folders, Middlebury scores"};
    Options o;
    app.add_option("--scenes", o.scenes, "Folder of scene folders (scene.json, left/right/gt.png)")->required();
    app.add_option("--methods", o.methods, "Methods to run (default all): bm9 bm9+fill bm15 bm15+fill sgbm3 sgbm3+fill")
        ->delimiter(',');
    app.add_option("--repeat", o.repeat, "Match each pair N times; the time is the median")->capture_default_str();
    app.add_flag("--json", o.json, "Print one JSON object on stdout");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "videt-baseline: error: %s (see --help)\n", e.what());
        return 2;
    }
    try {
        return run(o);
    } catch (const videt::Error& e) {
        std::fprintf(stderr, "videt-baseline: error: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "videt-baseline: internal error: %s\n", e.what());
        return 3;
    }
}
