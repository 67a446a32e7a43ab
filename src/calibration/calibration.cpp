#include "videt/calibration/calibration.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "core/json_file.hpp"
#include "image/atomic_file.hpp"
#include "videt/error.hpp"
#include "videt/stereo/params.hpp"

namespace videt::calibration {
namespace {

using nlohmann::json;

constexpr std::int64_t kMaxCalibrationFileBytes = std::int64_t{4} << 20;
constexpr int kMaxCalibrationSide = 16384;

// Reads JSON values with the key path kept for the message: "CALIB.json: left.distortion[2]: …".
class Reader {
public:
    explicit Reader(std::string file) : file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
        throw Error(file_ + ": " + key + ": " + problem);
    }
    const json& at(const json& object, const std::string& name, const std::string& key) const {
        if (!object.is_object()) fail(key, "expected an object");
        const auto it = object.find(name);
        if (it == object.end()) fail(key.empty() ? name : key + "." + name, "missing");
        return *it;
    }
    double number(const json& v, const std::string& key) const {
        if (!v.is_number()) fail(key, "expected a number");
        const double x = v.get<double>();
        if (!std::isfinite(x)) fail(key, "not a finite number");
        return x;
    }
    template <std::size_t N>
    void numbers(const json& v, const std::string& key, std::array<double, N>& out, std::size_t min_count = N) const {
        if (!v.is_array()) fail(key, "expected an array of " + std::to_string(N) + " numbers");
        // Matrices may be nested ([[a, b, c], …]) or flat.
        std::vector<const json*> flat;
        for (const json& e : v) {
            if (e.is_array())
                for (const json& f : e) flat.push_back(&f);
            else
                flat.push_back(&e);
        }
        if (flat.size() < min_count || flat.size() > N)
            fail(key, "expected " + (min_count == N ? std::to_string(N) : std::to_string(min_count) + " to " + std::to_string(N)) +
                          " numbers (got " + std::to_string(flat.size()) + ")");
        out.fill(0.0);
        for (std::size_t i = 0; i < flat.size(); ++i) out[i] = number(*flat[i], key + "[" + std::to_string(i) + "]");
    }
    int integer(const json& v, const std::string& key, int lo, int hi) const {
        if (!v.is_number_integer()) fail(key, "expected an integer");
        const auto x = v.get<std::int64_t>();
        if (x < lo || x > hi) fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(x) + ")");
        return static_cast<int>(x);
    }

private:
    std::string file_;
};

CameraModel read_camera(const Reader& r, const json& doc, const std::string& side) {
    const json& cam = r.at(doc, side, "");
    CameraModel c;
    r.numbers(r.at(cam, "camera_matrix", side), side + ".camera_matrix", c.camera_matrix);
    r.numbers(r.at(cam, "distortion", side), side + ".distortion", c.distortion, 4);
    return c;
}

json matrix(const double* m, int rows, int cols) {
    json out = json::array();
    for (int i = 0; i < rows; ++i) {
        json row = json::array();
        for (int j = 0; j < cols; ++j) row.push_back(m[i * cols + j]);
        out.push_back(row);
    }
    return out;
}

json camera_json(const CameraModel& c) {
    return {{"camera_matrix", matrix(c.camera_matrix.data(), 3, 3)},
            {"distortion", std::vector<double>(c.distortion.begin(), c.distortion.end())}};
}

bool all_finite(const double* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

}  // namespace

void StereoCalibration::validate(const std::string& what) const {
    auto fail = [&](const std::string& key, const std::string& problem) { throw Error(what + ": " + key + ": " + problem); };
    if (image_width < 2 || image_height < 2 || image_width > kMaxCalibrationSide || image_height > kMaxCalibrationSide)
        fail("image_width", "an image size of " + std::to_string(image_width) + "x" + std::to_string(image_height) + " px");
    if (std::int64_t{image_width} * image_height > stereo::kMaxStereoPixels)  // the maps it would need: 16 bytes a pixel
        fail("image_width", std::to_string(image_width) + "x" + std::to_string(image_height) +
                                " px is more than the stereo matcher takes (" + std::to_string(stereo::kMaxStereoPixels) +
                                " pixels a view)");
    const std::pair<const char*, const CameraModel*> cams[] = {{"left", &left}, {"right", &right}};
    for (const auto& [name, cam] : cams) {
        if (!all_finite(cam->camera_matrix.data(), 9) || !all_finite(cam->distortion.data(), 8))
            fail(name, "not a finite number");
        if (!(cam->camera_matrix[0] > 0.0 && cam->camera_matrix[4] > 0.0))
            fail(std::string(name) + ".camera_matrix", "focal lengths must be positive");
    }
    if (!all_finite(rotation.data(), 9) || !all_finite(translation_mm.data(), 3) || !all_finite(rectify_left.data(), 9) ||
        !all_finite(rectify_right.data(), 9) || !all_finite(projection_left.data(), 12) ||
        !all_finite(projection_right.data(), 12) || !all_finite(disparity_to_depth.data(), 16))
        fail("rectification", "not a finite number");
    if (!(focal_px() > 0.0) || !(projection_left[5] > 0.0)) fail("rectification.P1", "focal length must be positive");
    if (!(projection_right[0] > 0.0)) fail("rectification.P2", "focal length must be positive");
    if (!(baseline_mm() > 0.0)) fail("rectification.P2", "the right camera must be to the right of the left one (P2[0][3] < 0)");
    if (projection_right[7] != 0.0) fail("rectification.P2", "vertical rectification (cameras one above the other) is not supported");
}

StereoCalibration read_calibration(const std::string& path) {
    const json doc = detail::read_json_file(path, kMaxCalibrationFileBytes, "calibration file", false);
    const Reader r(path);
    if (!doc.is_object()) r.fail("(top)", "expected a JSON object");
    if (const auto f = doc.find("format"); f == doc.end() || *f != "videt-stereo-calibration")
        r.fail("format", "not a videt stereo calibration (expected \"videt-stereo-calibration\")");
    StereoCalibration c;
    c.image_width = r.integer(r.at(doc, "image_width", ""), "image_width", 2, kMaxCalibrationSide);
    c.image_height = r.integer(r.at(doc, "image_height", ""), "image_height", 2, kMaxCalibrationSide);
    c.left = read_camera(r, doc, "left");
    c.right = read_camera(r, doc, "right");
    r.numbers(r.at(doc, "R", ""), "R", c.rotation);
    r.numbers(r.at(doc, "T", ""), "T", c.translation_mm);
    const json& rect = r.at(doc, "rectification", "");
    r.numbers(r.at(rect, "R1", "rectification"), "rectification.R1", c.rectify_left);
    r.numbers(r.at(rect, "R2", "rectification"), "rectification.R2", c.rectify_right);
    r.numbers(r.at(rect, "P1", "rectification"), "rectification.P1", c.projection_left);
    r.numbers(r.at(rect, "P2", "rectification"), "rectification.P2", c.projection_right);
    r.numbers(r.at(rect, "Q", "rectification"), "rectification.Q", c.disparity_to_depth);
    if (const auto rms = doc.find("rms_px"); rms != doc.end()) c.rms_px = r.number(*rms, "rms_px");
    if (const auto rows = doc.find("rectified_row_offset_px"); rows != doc.end())
        c.rectified_row_offset_px = r.number(*rows, "rectified_row_offset_px");
    if (const auto b = doc.find("board"); b != doc.end()) {
        c.board.columns = r.integer(r.at(*b, "columns", "board"), "board.columns", 2, 1000);
        c.board.rows = r.integer(r.at(*b, "rows", "board"), "board.rows", 2, 1000);
        c.board.square_mm = r.number(r.at(*b, "square_mm", "board"), "board.square_mm");
    }
    c.validate(path);
    return c;
}

std::string calibration_json(const StereoCalibration& c) {
    json views = json::array(), rejected = json::array();
    for (const ViewError& v : c.views) views.push_back({{"left", v.left}, {"right", v.right}, {"error_px", v.error_px}});
    for (const RejectedView& v : c.rejected) rejected.push_back({{"left", v.left}, {"right", v.right}, {"reason", v.reason}});
    const json doc = {
        {"format", "videt-stereo-calibration"},
        {"version", 1},
        {"image_width", c.image_width},
        {"image_height", c.image_height},
        {"board", {{"columns", c.board.columns}, {"rows", c.board.rows}, {"square_mm", c.board.square_mm}}},
        {"left", camera_json(c.left)},
        {"right", camera_json(c.right)},
        {"R", matrix(c.rotation.data(), 3, 3)},
        {"T", std::vector<double>(c.translation_mm.begin(), c.translation_mm.end())},
        {"rectification",
         {{"R1", matrix(c.rectify_left.data(), 3, 3)},
          {"R2", matrix(c.rectify_right.data(), 3, 3)},
          {"P1", matrix(c.projection_left.data(), 3, 4)},
          {"P2", matrix(c.projection_right.data(), 3, 4)},
          {"Q", matrix(c.disparity_to_depth.data(), 4, 4)}}},
        {"focal_px", c.focal_px()},
        {"baseline_mm", c.baseline_mm()},
        {"rms_px", c.rms_px},
        {"rectified_row_offset_px", c.rectified_row_offset_px},
        {"views_used", c.views.size()},
        {"views", views},
        {"rejected", rejected},
    };
    return doc.dump(2) + "\n";
}

void write_calibration(const std::string& path, const StereoCalibration& c) {
    c.validate(path);
    AtomicFile out(path);
    out.write(calibration_json(c));
    out.commit();
}

void check_image_size(const StereoCalibration& c, int width, int height, const std::string& what) {
    if (c.image_width != width || c.image_height != height)
        throw Error(what + ": a calibration for " + std::to_string(c.image_width) + "x" + std::to_string(c.image_height) +
                    " images, not " + std::to_string(width) + "x" + std::to_string(height));
}

void depth_from_disparity(const ImageF32& disparity_px, const StereoCalibration& c, ImageF32& depth_mm) {
    depth_mm.resize(disparity_px.width(), disparity_px.height());
    const double fb = c.focal_baseline_px_mm(), offset = c.disparity_offset_px();
    for (std::size_t i = 0; i < disparity_px.size(); ++i) {
        const double d = static_cast<double>(disparity_px.data()[i]) - offset;
        depth_mm.data()[i] = std::isfinite(d) && d > 0.0 ? static_cast<float>(fb / d) : INFINITY;
    }
}

}  // namespace videt::calibration
