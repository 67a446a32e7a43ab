#pragma once
// Shared by the relief tests: the bundled ground-truth disparity as a float map, a scratch
// directory per test, and running an external program with its output captured.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "scratch_dir.hpp"
#include "videt/image_io.hpp"

namespace relief_test {

inline std::string scene_dir(const std::string& scene) { return std::string(VIDET_DATA_DIR) + "/stereo/" + scene; }

// gt.png / gt_scale, 0 (unknown) → +inf.
inline videt::ImageF32 load_gt_disparity(const std::string& scene) {
    std::ifstream meta(scene_dir(scene) + "/scene.json");
    const double scale = nlohmann::json::parse(meta).at("gt_scale").get<double>();
    const videt::ImageU8 gt = videt::read_gray8(scene_dir(scene) + "/gt.png");
    videt::ImageF32 d(gt.width(), gt.height(), 1);
    for (std::size_t k = 0; k < gt.size(); ++k)
        d.data()[k] = gt.data()[k] == 0 ? std::numeric_limits<float>::infinity() : static_cast<float>(gt.data()[k] / scale);
    return d;
}

inline videt::ImageU8 load_left(const std::string& scene) { return videt::read_image8(scene_dir(scene) + "/left.png"); }

using ScratchDir = ::ScratchDir;  // a scratch folder per test (scratch_dir.hpp)

struct CommandResult {
    int exit_code = -1;
    std::string out, err;
};

inline std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs `command` through the shell with stdout and stderr captured to files in `dir`.
inline CommandResult run_command(const std::string& command, const ScratchDir& dir) {
    const std::string out = dir / "cmd.out", err = dir / "cmd.err";
    const std::string line = command + " >'" + out + "' 2>'" + err + "'";
    const int status = std::system(line.c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

inline bool have_program(const std::string& name) {
    return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

}  // namespace relief_test
