#include "videt/calibration/calibration.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <tuple>

#include "calibration/distortion.hpp"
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

constexpr double kPi = 3.14159265358979323846;

// A number as the messages show it: 4 significant digits.
std::string num(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", x);
    return text;
}

double field_of_view_deg(double side_px, double focal_px) { return 2.0 * std::atan(side_px / (2.0 * focal_px)) * 180.0 / kPi; }

Mat3 product(const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    return c;
}

Mat3 transposed(const Mat3& a) {
    Mat3 t{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) t[i * 3 + j] = a[j * 3 + i];
    return t;
}

double determinant(const Mat3& m) {
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

double largest_difference(const double* a, const double* b, std::size_t n) {
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    return worst;
}

using Fail = std::function<void(const std::string& key, const std::string& problem)>;

void check_rotation(const Mat3& r, const std::string& key, const Fail& fail) {
    const double off = largest_difference(product(transposed(r), r).data(), kIdentity3.data(), 9);
    if (!(off <= kRotationTolerance))
        fail(key, "not a rotation: R^T R differs from the identity by " + num(off) + " (at most " + num(kRotationTolerance) + ")");
    const double det = determinant(r);
    if (!(std::abs(det - 1.0) <= kRotationTolerance))
        fail(key, "not a rotation: its determinant is " + num(det) + " (1 within " + num(kRotationTolerance) + ")");
}

using lens::distort;

// The distortion over the image: along kRays rays from the principal point, in steps of 1/512 of
// the distance to the farthest image corner (normalised coordinates), the map must keep its
// orientation (the Jacobian's determinant positive: no fold) and the radial factor stay positive
// (no ray turned over through the centre) until the distorted point leaves the image; where it
// leaves, the distorted radius over the undistorted one must be within kMaxDistortionScale either
// way. A ray still inside at kMaxDistortionScale times the corner's distance fails too (that lens
// squeezes more).
void check_distortion(const CameraModel& cam, int width, int height, const std::string& key, const Fail& fail) {
    const Mat3& k = cam.camera_matrix;
    const double fx = k[0], s = k[1], cx = k[2], fy = k[4], cy = k[5];
    auto to_pixel = [&](double xd, double yd, double& u, double& v) {
        u = fx * xd + s * yd + cx;
        v = fy * yd + cy;
    };
    auto inside = [&](double u, double v) { return u >= -0.5 && v >= -0.5 && u <= width - 0.5 && v <= height - 0.5; };
    double corner = 0.0;  // the farthest image corner from the axis, normalised (as if undistorted)
    for (const double u : {-0.5, width - 0.5})
        for (const double v : {-0.5, height - 0.5}) {
            const double yd = (v - cy) / fy, xd = (u - cx - s * yd) / fx;
            corner = std::max(corner, std::hypot(xd, yd));
        }
    constexpr int kRays = 128, kSteps = 512;
    constexpr double kTurn = 1e-4;  // rad: the ray's neighbour for the Jacobian
    const double step = corner / kSteps, limit = kMaxDistortionScale * corner;
    for (int ray = 0; ray < kRays; ++ray) {
        const double a = 2.0 * kPi * (ray + 0.5) / kRays;
        const double dx = std::cos(a), dy = std::sin(a), tx = std::cos(a + kTurn), ty = std::sin(a + kTurn);
        double px = 0.0, py = 0.0, r_in = 0.0;
        bool left_image = false;
        for (int i = 1; !left_image; ++i) {
            const double r = i * step;
            if (r > limit)
                fail(key, "the lens squeezes the image: a ray " + num(std::atan(limit) * 180.0 / kPi) +
                              "° off axis still falls inside it (more than " + num(kMaxDistortionScale) + " times)");
            double xd, yd, radial, qx, qy, unused;
            distort(cam.distortion, r * dx, r * dy, xd, yd, radial);
            distort(cam.distortion, r * tx, r * ty, qx, qy, unused);
            double u, v;
            to_pixel(xd, yd, u, v);
            if (!(inside(u, v) && radial > 0.0)) {
                // Where the ray leaves the image or turns over (the radial factor through 0), to
                // 1e-12 of the corner's distance: leaving the image is the end of the check.
                double lo = r_in, hi = r;
                for (int it = 0; it < 60 && hi - lo > 1e-12 * corner; ++it) {
                    const double mid = 0.5 * (lo + hi);
                    double mx, my, mr;
                    distort(cam.distortion, mid * dx, mid * dy, mx, my, mr);
                    to_pixel(mx, my, u, v);
                    (inside(u, v) && mr > 0.0 ? lo : hi) = mid;
                }
                double ex, ey, er;
                distort(cam.distortion, hi * dx, hi * dy, ex, ey, er);
                to_pixel(ex, ey, u, v);
                if (!(er > 0.0))
                    fail(key, "not invertible over the image: the distortion turns rays over through the centre at " +
                                  num(std::atan(hi) * 180.0 / kPi) + "° off axis, inside the image");
                const double scale = std::hypot(ex, ey) / hi;
                if (!(scale <= kMaxDistortionScale && scale >= 1.0 / kMaxDistortionScale))
                    fail(key, "the distortion scales the image's border by " + num(scale) + " (at most " +
                                  num(kMaxDistortionScale) + " either way)");
                left_image = true;
                continue;
            }
            // The Jacobian's determinant, from the step along the ray and a turn of it. For a
            // radial lens, positive is the distorted radius growing; the rational model's
            // tangential terms can fold the map sideways while the radius still grows.
            const double jacobian = (xd - px) * (qy - yd) - (yd - py) * (qx - xd);
            if (!(jacobian > 0.0))
                fail(key, "not invertible over the image: the distortion folds back at " + num(std::hypot(u - cx, v - cy)) +
                              " px from the principal point (" + num(std::atan(r) * 180.0 / kPi) + "° off axis)");
            px = xd, py = yd, r_in = r;
        }
    }
}

// The share of a grid over the rectified view whose rays fall inside the raw image (the map
// rectify.hpp builds, sampled).
double rectified_coverage(const CameraModel& cam, const Mat3& rectify, const Mat34& p, int width, int height) {
    // P's 3 x 3 is [f 0 cx; 0 f cy; 0 0 1] (checked before): its inverse in closed form.
    const double f = p[0], cx = p[2], cy = p[6];
    const Mat3 back = transposed(rectify);
    const Mat3& k = cam.camera_matrix;
    constexpr int kGrid = 32;
    int seen = 0;
    for (int j = 0; j < kGrid; ++j)
        for (int i = 0; i < kGrid; ++i) {
            const double u = (i + 0.5) * width / kGrid - 0.5, v = (j + 0.5) * height / kGrid - 0.5;
            const double rx = (u - cx) / f, ry = (v - cy) / f;
            const double x = back[0] * rx + back[1] * ry + back[2], y = back[3] * rx + back[4] * ry + back[5],
                         z = back[6] * rx + back[7] * ry + back[8];
            if (!(z > 0.0)) continue;
            double xd, yd, radial;
            distort(cam.distortion, x / z, y / z, xd, yd, radial);
            const double su = k[0] * xd + k[1] * yd + k[2], sv = k[4] * yd + k[5];
            seen += su >= 0.0 && sv >= 0.0 && su <= width - 1.0 && sv <= height - 1.0;
        }
    return double(seen) / (kGrid * kGrid);
}

void check_camera(const CameraModel& cam, int width, int height, const std::string& name, const Fail& fail) {
    const std::string key = name + ".camera_matrix";
    const Mat3& k = cam.camera_matrix;
    if (!(k[0] > 0.0 && k[4] > 0.0)) fail(key, "focal lengths must be positive");
    if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0)
        fail(key, "not a camera matrix [fx s cx; 0 fy cy; 0 0 1] (its lower rows are [" + num(k[3]) + " " + num(k[4]) + " " +
                      num(k[5]) + "; " + num(k[6]) + " " + num(k[7]) + " " + num(k[8]) + "])");
    const double across = field_of_view_deg(width, k[0]), down = field_of_view_deg(height, k[4]);
    for (const auto& [fov, what, value] : {std::tuple{across, "fx", k[0]}, std::tuple{down, "fy", k[4]}})
        if (!(fov >= kMinFieldOfViewDeg && fov <= kMaxFieldOfViewDeg))
            fail(key, std::string(what) + " " + num(value) + " px gives a field of view of " + num(fov) + "° (" +
                          num(kMinFieldOfViewDeg) + "° to " + num(kMaxFieldOfViewDeg) + "°)");
    const double aspect = k[4] / k[0];
    if (!(aspect >= 0.5 && aspect <= 2.0)) fail(key, "pixels' aspect fy/fx " + num(aspect) + " (1/2 to 2)");
    if (!(std::abs(k[1]) <= 0.1 * k[0])) fail(key, "skew " + num(k[1]) + " px (at most a tenth of fx)");
    if (!(k[2] >= -0.5 && k[2] <= width - 0.5 && k[5] >= -0.5 && k[5] <= height - 0.5))
        fail(key, "principal point (" + num(k[2]) + ", " + num(k[5]) + ") px outside the " + std::to_string(width) + "x" +
                      std::to_string(height) + " image");
    check_distortion(cam, width, height, name + ".distortion", fail);
}

// P1 or P2: [f 0 cx t; 0 f cy 0; 0 0 1 0] with t = 0 for P1.
void check_projection(const Mat34& p, int width, int height, const std::string& key, const Fail& fail) {
    const double f = p[0];
    if (!(f > 0.0) || !(p[5] > 0.0)) fail(key, "focal length must be positive");
    const double tolerance = 1e-9 * f;
    if (std::abs(p[5] - f) > tolerance || std::abs(p[1]) > tolerance || std::abs(p[4]) > tolerance ||
        std::abs(p[8]) > 1e-9 || std::abs(p[9]) > 1e-9 || std::abs(p[10] - 1.0) > 1e-9 || std::abs(p[11]) > 1e-9)
        fail(key, "not a rectified camera [f 0 cx Tx*f; 0 f cy 0; 0 0 1 0]");
    const double fov = field_of_view_deg(width, f);
    if (!(fov >= kMinFieldOfViewDeg && fov <= kMaxFieldOfViewDeg))
        fail(key, "focal length " + num(f) + " px gives a field of view of " + num(fov) + "° (" + num(kMinFieldOfViewDeg) +
                      "° to " + num(kMaxFieldOfViewDeg) + "°)");
    // A rectified principal point may leave the image (a wide --alpha, turned cameras), but by
    // no more than half its size.
    if (!(p[2] >= -0.5 * width && p[2] <= 1.5 * width && p[6] >= -0.5 * height && p[6] <= 1.5 * height))
        fail(key, "principal point (" + num(p[2]) + ", " + num(p[6]) + ") px more than half the image outside it");
}

}  // namespace

double StereoCalibration::depth_at_disparity_mm(double d_px) const {
    const double d = d_px - disparity_offset_px();
    return d > 0.0 ? focal_baseline_px_mm() / d : INFINITY;
}

long long StereoCalibration::max_disparity_for_depth(double nearest_mm, const std::string& option) const {
    if (!(nearest_mm > 0.0) || !std::isfinite(nearest_mm))
        throw Error(option + ": must be a positive depth in mm (got " + num(nearest_mm) + ")");
    const double levels = std::ceil(disparity_at_depth_px(nearest_mm)) + 1.0;
    return levels > 1e9 ? 1000000000LL : static_cast<long long>(std::max(levels, 1.0));
}

void StereoCalibration::validate(const std::string& what) const {
    const Fail fail = [&](const std::string& key, const std::string& problem) { throw Error(what + ": " + key + ": " + problem); };
    if (image_width < 2 || image_height < 2 || image_width > kMaxCalibrationSide || image_height > kMaxCalibrationSide)
        fail("image_width", "an image size of " + std::to_string(image_width) + "x" + std::to_string(image_height) + " px");
    if (std::int64_t{image_width} * image_height > stereo::kMaxStereoPixels)  // the maps it would need: 16 bytes a pixel
        fail("image_width", std::to_string(image_width) + "x" + std::to_string(image_height) +
                                " px is more than the stereo matcher takes (" + std::to_string(stereo::kMaxStereoPixels) +
                                " pixels a view)");
    const int w = image_width, h = image_height;
    const std::pair<const char*, const CameraModel*> cams[] = {{"left", &left}, {"right", &right}};
    for (const auto& [name, cam] : cams) {
        if (!all_finite(cam->camera_matrix.data(), 9) || !all_finite(cam->distortion.data(), 8))
            fail(name, "not a finite number");
        check_camera(*cam, w, h, name, fail);
    }
    if (!all_finite(rotation.data(), 9) || !all_finite(translation_mm.data(), 3) || !all_finite(rectify_left.data(), 9) ||
        !all_finite(rectify_right.data(), 9) || !all_finite(projection_left.data(), 12) ||
        !all_finite(projection_right.data(), 12) || !all_finite(disparity_to_depth.data(), 16))
        fail("rectification", "not a finite number");
    check_rotation(rotation, "R", fail);
    const double t = std::hypot(translation_mm[0], translation_mm[1], translation_mm[2]);
    if (!(t >= kMinBaselineMm && t <= kMaxBaselineMm))
        fail("T", "|T| " + num(t) + " mm is not a baseline: " + num(kMinBaselineMm) + " mm to " + num(kMaxBaselineMm / 1000) +
                      " m (lengths are in mm: was --square-mm given in mm?)");
    check_rotation(rectify_left, "rectification.R1", fail);
    check_rotation(rectify_right, "rectification.R2", fail);
    const double pose = largest_difference(product(rectify_right, rotation).data(), rectify_left.data(), 9);
    if (!(pose <= kPoseTolerance))
        fail("rectification.R2", "R2 R differs from R1 by " + num(pose) + " (at most " + num(kPoseTolerance) +
                                     "): the rectification is not of this R");
    check_projection(projection_left, w, h, "rectification.P1", fail);
    check_projection(projection_right, w, h, "rectification.P2", fail);
    if (std::abs(projection_left[3]) > 1e-9 * focal_px()) fail("rectification.P1", "P1[0][3] must be 0 (the left camera at the origin)");
    if (projection_right[7] != 0.0) fail("rectification.P2", "vertical rectification (cameras one above the other) is not supported");
    if (std::abs(projection_right[0] - focal_px()) > 1e-9 * focal_px() ||
        std::abs(projection_right[6] - projection_left[6]) > 1e-6 * focal_px())
        fail("rectification.P2", "its focal length or cy differs from P1's: the rectified rows do not correspond");
    if (!(baseline_mm() > 0.0)) fail("rectification.P2", "the right camera must be to the right of the left one (P2[0][3] < 0)");
    if (!(std::abs(baseline_mm() - t) <= 1e-3 * t))
        fail("rectification.P2", "its baseline " + num(baseline_mm()) + " mm is not |T| = " + num(t) + " mm");
    Mat3 rt{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) rt[i] += rectify_right[i * 3 + j] * translation_mm[j];
    const double off_axis = std::hypot(rt[1], rt[2]) / t;
    if (!(rt[0] < 0.0 && off_axis <= kPoseTolerance))
        fail("rectification.R2", "R2 T (" + num(rt[0]) + ", " + num(rt[1]) + ", " + num(rt[2]) +
                                     ") mm is not along the rectified -x axis: the rectification is not of this T");
    // Q as OpenCV's stereoRectify makes it from P1 and P2 (Tx = P2[0][3] / f = -B).
    const double f = focal_px(), tx = -baseline_mm();
    const Mat4 q = {1, 0, 0, -projection_left[2], 0, 1, 0, -projection_left[6], 0, 0, 0, f,
                    0, 0, -1.0 / tx, (projection_left[2] - projection_right[2]) / tx};
    for (int i = 0; i < 16; ++i) {
        const double scale = i >= 12 ? 1.0 / baseline_mm() : std::max(1.0, f);
        if (!(std::abs(disparity_to_depth[i] - q[i]) <= 1e-6 * std::max(scale, std::abs(q[i]))))
            fail("rectification.Q", "Q[" + std::to_string(i / 4) + "][" + std::to_string(i % 4) + "] is " +
                                        num(disparity_to_depth[i]) + ", not " + num(q[i]) + " as P1 and P2 give");
    }
    const std::tuple<const char*, const CameraModel*, const Mat3*, const Mat34*> views[] = {
        {"rectification.R1", &left, &rectify_left, &projection_left}, {"rectification.R2", &right, &rectify_right, &projection_right}};
    for (const auto& [key, cam, rectify, projection] : views) {
        const double share = rectified_coverage(*cam, *rectify, *projection, w, h);
        if (!(share >= kMinRectifiedCoverage))
            fail(key, "the rectified view sees the raw image in " + num(100.0 * share) + "% of its area (at least " +
                          num(100.0 * kMinRectifiedCoverage) + "%)");
    }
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
