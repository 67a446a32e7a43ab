// `videt calibrate`: stereo calibration from chessboard views (the OpenCV adapter,
// opencv/stereo_calibration.hpp, loaded when the command runs: opencv_adapter.hpp) → CALIB.json,
// a quality report and a coverage picture.
#include <glob.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iterator>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "opencv_adapter.hpp"
#include "image/output_set.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/opencv/stereo_calibration.hpp"
#include "videt/stereo/params.hpp"

namespace videt::cli {
namespace {

struct CalibrateOptions {
    std::string board = "9x6", left, right, output, coverage;
    double square_mm = 0.0;
    int min_views = 6;
    double alpha = 0.0;
    bool json = false;
};

// The files a shell pattern names, in name order; videt::Error naming the option when none.
std::vector<std::string> expand(const std::string& pattern, const std::string& option) {
    glob_t g{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
    std::vector<std::string> files;
    if (rc == 0)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
    ::globfree(&g);
    if (files.empty()) throw Error(option + " '" + pattern + "': no file matches");
    std::sort(files.begin(), files.end());
    return files;
}

calibration::Board parse_board(const std::string& text, double square_mm) {
    calibration::Board b;
    char x = 0, extra = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &b.columns, &x, &b.rows, &extra) != 3 || (x != 'x' && x != 'X'))
        throw Error("--board: expected the inner corners as COLSxROWS, e.g. 9x6 (got '" + text + "')");
    b.square_mm = square_mm;
    return b;
}

std::string base_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// The nearest depths the report gives the disparity of (mm), and the matcher's default range.
constexpr double kReportedDepthsMm[] = {300.0, 500.0, 1000.0};
constexpr int kDefaultMaxDisparity = stereo::StereoParams{}.max_disparity;

// The largest max_disparity the matcher takes on views of this width (StereoParams::validate).
int widest_search(const calibration::StereoCalibration& c) { return std::min(c.image_width - 1, 4000); }

// "300 mm: 142.1 px, --max-disparity 144" for each reported depth, and how near the default reaches.
void print_disparity_range(const calibration::StereoCalibration& c) {
    std::printf("  disparity of the nearest depth (--nearest-mm Z sets --max-disparity):");
    for (std::size_t i = 0; i < std::size(kReportedDepthsMm); ++i) {
        const double z = kReportedDepthsMm[i];
        const long long levels = c.max_disparity_for_depth(z, "depth");
        std::printf("%s %g mm %.1f px (", i ? "," : "", z, c.disparity_at_depth_px(z));
        if (levels <= widest_search(c)) std::printf("--max-disparity %lld)", levels);
        else std::printf("beyond the %d px the matcher searches)", widest_search(c));
    }
    std::printf("\n  the default --max-disparity %d reaches down to %.0f mm\n", kDefaultMaxDisparity,
                c.depth_at_disparity_mm(kDefaultMaxDisparity));
}

nlohmann::json disparity_range_json(const calibration::StereoCalibration& c) {
    nlohmann::json range = nlohmann::json::array();
    for (const double z : kReportedDepthsMm) {
        const long long levels = c.max_disparity_for_depth(z, "depth");
        range.push_back({{"nearest_mm", z},
                         {"disparity_px", c.disparity_at_depth_px(z)},
                         {"max_disparity", levels},
                         {"searchable", levels <= widest_search(c)}});
    }
    return range;
}

void print_report(const opencv::CalibrationRun& run, std::size_t pairs) {
    const calibration::StereoCalibration& c = run.calibration;
    std::printf("videt calibrate: %zu of %zu pairs used (%dx%d board, %g mm squares), %dx%d px\n", c.views.size(), pairs,
                c.board.columns, c.board.rows, c.board.square_mm, c.image_width, c.image_height);
    std::printf("  RMS reprojection error %.3f px (each camera alone: left %.3f, right %.3f); rectified corners differ "
                "by %.3f px in y (mean)\n",
                c.rms_px, run.quality.rms_left_alone_px, run.quality.rms_right_alone_px, c.rectified_row_offset_px);
    std::printf("  rectified focal length %.1f px, baseline %.2f mm (f*B %.0f px*mm)\n", c.focal_px(), c.baseline_mm(),
                c.focal_baseline_px_mm());
    std::vector<calibration::ViewError> worst = c.views;
    std::sort(worst.begin(), worst.end(), [](const auto& a, const auto& b) { return a.error_px > b.error_px; });
    std::printf("  worst views:");
    for (std::size_t i = 0; i < worst.size() && i < 3; ++i)
        std::printf("%s %s|%s %.3f px", i ? "," : "", base_name(worst[i].left).c_str(), base_name(worst[i].right).c_str(),
                    worst[i].error_px);
    std::printf("\n");
    print_disparity_range(c);
    std::printf("  board coverage: %.0f%% of the left image, %.0f%% of the right (8x6 cells)\n",
                100 * run.quality.coverage_left, 100 * run.quality.coverage_right);
    for (const calibration::RejectedView& r : c.rejected)
        std::printf("  rejected: %s|%s: %s\n", base_name(r.left).c_str(), base_name(r.right).c_str(), r.reason.c_str());
}

nlohmann::json summary_json(const opencv::CalibrationRun& run, const CalibrateOptions& o) {
    const calibration::StereoCalibration& c = run.calibration;
    nlohmann::json views = nlohmann::json::array();
    for (const auto& v : c.views) views.push_back({{"left", v.left}, {"right", v.right}, {"error_px", v.error_px}});
    nlohmann::json rejected = nlohmann::json::array();
    for (const auto& r : c.rejected) rejected.push_back({{"left", r.left}, {"right", r.right}, {"reason", r.reason}});
    return {{"output", o.output},
            {"rms_px", c.rms_px},
            {"rms_left_alone_px", run.quality.rms_left_alone_px},
            {"rms_right_alone_px", run.quality.rms_right_alone_px},
            {"views_used", c.views.size()},
            {"views_rejected", c.rejected.size()},
            {"focal_px", c.focal_px()},
            {"baseline_mm", c.baseline_mm()},
            {"focal_baseline_px_mm", c.focal_baseline_px_mm()},
            {"rectified_row_offset_px", c.rectified_row_offset_px},
            {"disparity_range", disparity_range_json(c)},
            {"default_max_disparity_reaches_mm", c.depth_at_disparity_mm(kDefaultMaxDisparity)},
            {"coverage_left", run.quality.coverage_left},
            {"coverage_right", run.quality.coverage_right},
            {"warnings", run.quality.warnings},
            {"views", views},
            {"rejected", rejected}};
}

int run_calibrate(const CalibrateOptions& o) {
    opencv::CalibrationOptions options;
    options.board = parse_board(o.board, o.square_mm);
    options.min_views = o.min_views;
    options.alpha = o.alpha;
    const std::vector<std::string> left = expand(o.left, "--left"), right = expand(o.right, "--right");
    OutputSet files;
    for (const std::string& f : left) files.input(f, "--left");
    for (const std::string& f : right) files.input(f, "--right");
    files.output(o.output, "-o");
    if (!o.coverage.empty()) files.output(o.coverage, "--coverage");

    const opencv::CalibrationRun run = opencv_adapter().calibrate_stereo(left, right, options);
    calibration::write_calibration(files.stage(o.output), run.calibration);
    if (!o.coverage.empty()) write_png(files.stage(o.coverage), run.coverage);
    files.commit();

    if (o.json)
        std::printf("%s\n", summary_json(run, o).dump(2).c_str());
    else
        print_report(run, left.size());
    for (const std::string& w : run.quality.warnings) std::fprintf(stderr, "videt calibrate: warning: %s\n", w.c_str());
    return 0;
}

}  // namespace

void add_calibrate_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<CalibrateOptions>();
    CLI::App* cmd = app.add_subcommand(
        "calibrate", "Stereo calibration from chessboard views: CALIB.json for --calibration (docs/cameras.md)");
    cmd->add_option("--board", o->board, "Inner corners of the chessboard, COLSxROWS (squares minus one)")->capture_default_str();
    cmd->add_option("--square-mm", o->square_mm, "Side of one square as printed, mm (sets the unit of the baseline)")->required();
    cmd->add_option("--left", o->left, "Left views: a shell pattern, quoted ('DIR/left*.jpg'), in name order")->required();
    cmd->add_option("--right", o->right, "Right views: a pattern naming as many files, paired in name order")->required();
    cmd->add_option("-o,--output", o->output, "The calibration, JSON")->required();
    cmd->add_option("--coverage", o->coverage, "Picture of where the boards were in each view, PNG");
    cmd->add_option("--min-views", o->min_views, "Pairs with the board in both views needed")->capture_default_str();
    cmd->add_option("--alpha", o->alpha, "Rectification scaling: 0 only pixels both views saw, 1 every raw pixel")
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "Print a JSON summary (rms_px, views_used, focal_px, baseline_mm, ...) on stdout");
    cmd->callback([o, &action] { action = [o] { return run_calibrate(*o); }; });
}

}  // namespace videt::cli
