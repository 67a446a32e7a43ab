#include "videt/opencv/stereo_calibration.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "videt/error.hpp"

namespace videt::opencv {
namespace {

using calibration::StereoCalibration;
using Corners = std::vector<cv::Point2f>;

constexpr int kCoverageColumns = 8, kCoverageRows = 6;

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// The board's inner corners in a gray view, refined to sub-pixel; empty when not found.
Corners find_corners(const cv::Mat& gray, const calibration::Board& board) {
    Corners corners;
    const cv::Size pattern(board.columns, board.rows);
    if (!cv::findChessboardCorners(gray, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
        return {};
    cv::cornerSubPix(gray, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
    return corners;
}

cv::Mat read_view(const std::string& path, cv::Size& size, const std::string& first) {
    cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) throw Error(path + ": cannot read the image");
    if (size.width == 0) size = gray.size();
    if (gray.size() != size)
        throw Error(path + ": " + size_text(gray.size()) + ", not the " + size_text(size) + " of " + first);
    return gray;
}

struct FoundViews {
    std::vector<Corners> left, right;
    cv::Size size;
};

// Finds the board in every pair; the pairs without it go to `rejected`.
FoundViews find_boards(const std::vector<std::string>& lf, const std::vector<std::string>& rf,
                       const calibration::Board& board, StereoCalibration& out) {
    FoundViews found;
    const std::string pattern = std::to_string(board.columns) + "x" + std::to_string(board.rows);
    for (std::size_t i = 0; i < lf.size(); ++i) {
        const cv::Mat left = read_view(lf[i], found.size, lf.front());
        const cv::Mat right = read_view(rf[i], found.size, lf.front());
        Corners cl = find_corners(left, board), cr = find_corners(right, board);
        if (cl.empty() || cr.empty()) {
            const char* which = cl.empty() && cr.empty() ? "either view" : cl.empty() ? "the left view" : "the right view";
            out.rejected.push_back({lf[i], rf[i], "no " + pattern + " board found in " + which});
            continue;
        }
        found.left.push_back(std::move(cl));
        found.right.push_back(std::move(cr));
        out.views.push_back({lf[i], rf[i], 0.0});
    }
    return found;
}

void too_few_views(const StereoCalibration& c, std::size_t pairs, const CalibrationOptions& o) {
    std::string none;
    for (const calibration::RejectedView& r : c.rejected) {
        if (!none.empty()) none += ", ";
        none += r.reason.find("right") != std::string::npos ? r.right : r.left;
        if (r.reason.find("either") != std::string::npos) none += " and " + r.right;
    }
    throw Error("too few views with a " + std::to_string(o.board.columns) + "x" + std::to_string(o.board.rows) +
                " board: " + std::to_string(c.views.size()) + " of " + std::to_string(pairs) + " pairs (at least " +
                std::to_string(o.min_views) + " needed); no board in " + (none.empty() ? "none" : none));
}

template <std::size_t N>
void copy_mat(const cv::Mat& m, std::array<double, N>& out) {
    cv::Mat d;
    m.convertTo(d, CV_64F);
    for (std::size_t i = 0; i < N && i < d.total(); ++i) out[i] = d.ptr<double>()[i];
}

// Mean |y_left − y_right| of corresponding corners once undistorted and rectified.
double rectified_row_offset(const FoundViews& f, const cv::Mat& k1, const cv::Mat& d1, const cv::Mat& k2,
                            const cv::Mat& d2, const cv::Mat& r1, const cv::Mat& p1, const cv::Mat& r2,
                            const cv::Mat& p2) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t v = 0; v < f.left.size(); ++v) {
        Corners l, r;
        cv::undistortPoints(f.left[v], l, k1, d1, r1, p1);
        cv::undistortPoints(f.right[v], r, k2, d2, r2, p2);
        for (std::size_t i = 0; i < l.size(); ++i, ++n) sum += std::abs(l[i].y - r[i].y);
    }
    return n ? sum / double(n) : 0.0;
}

using ObjectPoints = std::vector<std::vector<cv::Point3f>>;

// The board's corners in its own frame (mm), once a view.
ObjectPoints board_points(const calibration::Board& b, std::size_t views) {
    std::vector<cv::Point3f> board;
    for (int i = 0; i < b.rows; ++i)
        for (int j = 0; j < b.columns; ++j)
            board.emplace_back(static_cast<float>(j * b.square_mm), static_cast<float>(i * b.square_mm), 0.0f);
    return ObjectPoints(views, board);
}

// RMS of one camera calibrated alone with the pair's model (its own focal length).
double rms_alone(const ObjectPoints& object, const std::vector<Corners>& views, const cv::Size& size) {
    cv::Mat k = cv::initCameraMatrix2D(object, views, size, 0), d;
    std::vector<cv::Mat> rvecs, tvecs;
    const int flags = cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_USE_INTRINSIC_GUESS |
                      cv::CALIB_RATIONAL_MODEL | cv::CALIB_FIX_K3 | cv::CALIB_FIX_K4 | cv::CALIB_FIX_K5;
    return cv::calibrateCamera(object, views, size, k, d, rvecs, tvecs, flags);
}

// stereoCalibrate with the stereo_calib sample's flags, then stereoRectify; fills `c`.
void calibrate_pair(const FoundViews& f, const CalibrationOptions& o, StereoCalibration& c) {
    const ObjectPoints object = board_points(o.board, f.left.size());
    cv::Mat k1 = cv::initCameraMatrix2D(object, f.left, f.size, 0);
    cv::Mat k2 = cv::initCameraMatrix2D(object, f.right, f.size, 0);
    cv::Mat d1, d2, r, t, e, fm, per_view;
    const int flags = cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_USE_INTRINSIC_GUESS |
                      cv::CALIB_SAME_FOCAL_LENGTH | cv::CALIB_RATIONAL_MODEL | cv::CALIB_FIX_K3 | cv::CALIB_FIX_K4 |
                      cv::CALIB_FIX_K5;
    c.rms_px = cv::stereoCalibrate(object, f.left, f.right, k1, d1, k2, d2, f.size, r, t, e, fm, per_view,
                                   flags, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5));
    cv::Mat r1, r2, p1, p2, q;
    cv::stereoRectify(k1, d1, k2, d2, f.size, r, t, r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, o.alpha, f.size);
    for (std::size_t v = 0; v < c.views.size(); ++v) {
        const double el = per_view.at<double>(static_cast<int>(v), 0), er = per_view.at<double>(static_cast<int>(v), 1);
        c.views[v].error_px = std::sqrt(0.5 * (el * el + er * er));
    }
    c.image_width = f.size.width;
    c.image_height = f.size.height;
    c.board = o.board;
    copy_mat(k1, c.left.camera_matrix);
    copy_mat(d1, c.left.distortion);
    copy_mat(k2, c.right.camera_matrix);
    copy_mat(d2, c.right.distortion);
    copy_mat(r, c.rotation);
    copy_mat(t, c.translation_mm);
    copy_mat(r1, c.rectify_left);
    copy_mat(r2, c.rectify_right);
    copy_mat(p1, c.projection_left);
    copy_mat(p2, c.projection_right);
    copy_mat(q, c.disparity_to_depth);
    c.rectified_row_offset_px = rectified_row_offset(f, k1, d1, k2, d2, r1, p1, r2, p2);
}

double coverage_share(const std::vector<Corners>& views, const cv::Size& size) {
    std::vector<bool> cell(kCoverageColumns * kCoverageRows, false);
    for (const Corners& v : views)
        for (const cv::Point2f& p : v) {
            const int cx = std::clamp(static_cast<int>(p.x * kCoverageColumns / size.width), 0, kCoverageColumns - 1);
            const int cy = std::clamp(static_cast<int>(p.y * kCoverageRows / size.height), 0, kCoverageRows - 1);
            cell[cy * kCoverageColumns + cx] = true;
        }
    return double(std::count(cell.begin(), cell.end(), true)) / double(cell.size());
}

CalibrationQuality judge(const FoundViews& f, const StereoCalibration& c) {
    CalibrationQuality q;
    q.coverage_left = coverage_share(f.left, f.size);
    q.coverage_right = coverage_share(f.right, f.size);
    // A border is reached when some corner lies within its outer 15% of the image.
    const float bx = 0.15f * f.size.width, by = 0.15f * f.size.height;
    bool reached[4] = {false, false, false, false};  // left, right, top, bottom
    for (const Corners& v : f.left)
        for (const cv::Point2f& p : v) {
            reached[0] |= p.x < bx, reached[1] |= p.x > f.size.width - bx;
            reached[2] |= p.y < by, reached[3] |= p.y > f.size.height - by;
        }
    const char* names[4] = {"left", "right", "top", "bottom"};
    for (int i = 0; i < 4; ++i)
        if (!reached[i]) q.sides_missed.push_back(names[i]);
    const auto used = c.views.size();
    if (used < 10)
        q.warnings.push_back("only " + std::to_string(used) + " views used: 15 to 30, the board tilted and in every part of the image, are better");
    if (!q.sides_missed.empty() || std::min(q.coverage_left, q.coverage_right) < 0.5) {
        std::string sides;
        for (const std::string& side : q.sides_missed) sides += (sides.empty() ? "" : ", ") + side;
        q.warnings.push_back("the boards covered " +
                             std::to_string(static_cast<int>(100 * std::min(q.coverage_left, q.coverage_right))) +
                             "% of the image" + (sides.empty() ? "" : ", no corner near its " + sides + " border") +
                             ": the distortion there is guessed; show the board near every edge and corner");
    }
    if (c.rms_px > 1.0)
        q.warnings.push_back("RMS " + std::to_string(c.rms_px).substr(0, 4) +
                             " px is large (below 0.5 px is good): remove the worst views, check the board is flat and the square size right");
    return q;
}

// Both views side by side, white, each used board's outline and corners drawn in its own colour.
ImageU8 coverage_picture(const FoundViews& f, int columns) {
    const int w = f.size.width, h = f.size.height;
    cv::Mat canvas(h, 2 * w, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::line(canvas, {w, 0}, {w, h - 1}, cv::Scalar(0, 0, 0), 1);
    for (std::size_t v = 0; v < f.left.size(); ++v) {
        const cv::Scalar colour((v * 97) % 200, (v * 53 + 80) % 200, (v * 151 + 40) % 200);
        for (int side = 0; side < 2; ++side) {
            const Corners& c = side == 0 ? f.left[v] : f.right[v];
            const cv::Point2f shift(static_cast<float>(side * w), 0.0f);
            const std::size_t n = c.size(), cols = static_cast<std::size_t>(columns);
            const std::vector<cv::Point> outline = {c[0] + shift, c[cols - 1] + shift, c[n - 1] + shift, c[n - cols] + shift};
            cv::polylines(canvas, outline, true, colour, 1, cv::LINE_AA);
            for (const cv::Point2f& p : c) cv::circle(canvas, p + shift, 2, colour, cv::FILLED);
        }
    }
    ImageU8 out(2 * w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < 2 * w; ++x) {
            const cv::Vec3b bgr = canvas.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) out(x, y, k) = bgr[2 - k];
        }
    return out;
}

}  // namespace

CalibrationRun calibrate_stereo(const std::vector<std::string>& left_files, const std::vector<std::string>& right_files,
                                const CalibrationOptions& options) {
    if (left_files.size() != right_files.size())
        throw Error("--left: " + std::to_string(left_files.size()) + " images, --right: " +
                    std::to_string(right_files.size()) + ": every left view needs its right view");
    if (options.min_views < 3) throw Error("--min-views: at least 3");
    if (options.board.columns < 2 || options.board.rows < 2 || options.board.columns == options.board.rows)
        throw Error("--board: inner corners COLSxROWS, at least 2 each and unequal (so the board's turn is known)");
    if (!(options.board.square_mm > 0.0) || !std::isfinite(options.board.square_mm))
        throw Error("--square-mm: must be a positive length in mm");
    if (!(options.alpha >= 0.0 && options.alpha <= 1.0)) throw Error("--alpha: must be in [0, 1]");
    CalibrationRun run;
    StereoCalibration& c = run.calibration;
    const FoundViews found = find_boards(left_files, right_files, options.board, c);
    if (c.views.size() < static_cast<std::size_t>(options.min_views)) too_few_views(c, left_files.size(), options);
    calibrate_pair(found, options, c);
    try {
        c.validate("calibration");
    } catch (const Error& e) {
        // A lens model that folds inside the image is the fit extrapolated where no corner was.
        const std::string what = e.what();
        if (what.find(".distortion: ") == std::string::npos) throw;
        throw Error(what + "; the views leave the distortion there guessed: add views with the board near the image's edges and corners");
    }
    run.quality = judge(found, c);
    const ObjectPoints object = board_points(options.board, found.left.size());
    run.quality.rms_left_alone_px = rms_alone(object, found.left, found.size);
    run.quality.rms_right_alone_px = rms_alone(object, found.right, found.size);
    run.coverage = coverage_picture(found, options.board.columns);
    return run;
}

}  // namespace videt::opencv
