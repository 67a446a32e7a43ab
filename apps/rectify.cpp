// `videt rectify`: a raw pair undistorted and rectified with a calibration (calibration/rectify.hpp).
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "commands.hpp"
#include "image/output_set.hpp"
#include "videt/calibration/calibration.hpp"
#include "videt/calibration/rectify.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/params.hpp"

namespace videt::cli {
namespace {

struct RectifyOptions {
    std::string left, right, calibration, out_left, out_right;
    int repeat = 1;
    bool json = false;
};

int run_rectify(const RectifyOptions& o) {
    if (o.repeat < 1) throw Error("--repeat: must be at least 1");
    OutputSet files;
    files.input(o.left, "LEFT");
    files.input(o.right, "RIGHT");
    files.input(o.calibration, "--calibration");
    files.output(o.out_left, "--out-left");
    files.output(o.out_right, "--out-right");
    const ImageInfo info = check_stereo_pair_files(o.left, o.right, stereo::kMaxStereoPixels);
    const calibration::StereoCalibration c = calibration::read_calibration(o.calibration);
    calibration::check_image_size(c, info.width, info.height, o.calibration);
    const auto t0 = std::chrono::steady_clock::now();
    const calibration::StereoRectifier rectifier(c, o.calibration);
    const double maps_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const ImageU8 left = read_image8(o.left), right = read_image8(o.right);
    ImageU8 left_out, right_out;
    rectifier.rectify(left, right, left_out, right_out);  // sizes the outputs: the timed runs allocate nothing
    std::vector<double> runs_ms;
    for (int i = 0; i < o.repeat; ++i) {
        const auto t1 = std::chrono::steady_clock::now();
        rectifier.rectify(left, right, left_out, right_out);
        runs_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    }
    const double remap_ms = median_of(runs_ms);
    write_png(files.stage(o.out_left), left_out);
    write_png(files.stage(o.out_right), right_out);
    files.commit();
    if (o.json) {
        const nlohmann::json j = {{"width", c.image_width},      {"height", c.image_height},
                                  {"maps_ms", maps_ms},          {"remap_ms_median", remap_ms},
                                  {"repeat", o.repeat},
                                  {"valid_left", rectifier.left_table().valid_share()},
                                  {"valid_right", rectifier.right_table().valid_share()}};
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("videt rectify: %dx%d, maps %.1f ms, remap of the pair %.3f ms (median of %d); %.1f%% / %.1f%% of the rectified "
                    "views seen by the left / right camera\n",
                    c.image_width, c.image_height, maps_ms, remap_ms, o.repeat, 100 * rectifier.left_table().valid_share(),
                    100 * rectifier.right_table().valid_share());
    }
    return 0;
}

}  // namespace

void add_rectify_command(CLI::App& app, Action& action) {
    auto o = std::make_shared<RectifyOptions>();
    CLI::App* cmd = app.add_subcommand("rectify", "Undistort and rectify a raw pair with a calibration (videt calibrate)");
    cmd->add_option("LEFT", o->left, "Raw left view (gray or RGB PNG, JPEG, PGM/PPM)")->required();
    cmd->add_option("RIGHT", o->right, "Raw right view, same size")->required();
    cmd->add_option("--calibration", o->calibration, "CALIB.json written by videt calibrate")->required();
    cmd->add_option("--out-left", o->out_left, "Rectified left view, PNG")->required();
    cmd->add_option("--out-right", o->out_right, "Rectified right view, PNG")->required();
    cmd->add_option("--repeat", o->repeat, "Remap the pair N times (timing, one thread)")->capture_default_str();
    cmd->add_flag("--json", o->json, "Print sizes and timings as JSON");
    cmd->callback([o, &action] { action = [o] { return run_rectify(*o); }; });
}

}  // namespace videt::cli
