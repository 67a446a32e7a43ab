// Video files and cameras through cv::VideoCapture, as StereoSources.
#include "videt/opencv/video_sources.hpp"

#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "videt/error.hpp"
#include "videt/pipeline/source.hpp"
#include "videt/stereo/params.hpp"

namespace videt::opencv {
namespace {

using pipeline::SourceOptions;
using pipeline::StereoFrame;
using pipeline::StereoSource;

enum class Layout { side_by_side, line_interlaced, pair };

// A cv::Mat (gray or BGR) into an 8-bit gray image, reusing its storage.
void to_gray(const cv::Mat& in, cv::Mat& gray_scratch, ImageU8& out) {
    const cv::Mat* g = &in;
    if (in.channels() == 3) {
        cv::cvtColor(in, gray_scratch, cv::COLOR_BGR2GRAY);
        g = &gray_scratch;
    } else if (in.channels() == 4) {
        cv::cvtColor(in, gray_scratch, cv::COLOR_BGRA2GRAY);
        g = &gray_scratch;
    }
    if (g->depth() != CV_8U) throw Error("video frame is not 8-bit");
    out.resize(g->cols, g->rows);
    for (int y = 0; y < g->rows; ++y) std::copy_n(g->ptr<std::uint8_t>(y), g->cols, out.row(y));
}

class CaptureSource final : public StereoSource {
public:
    CaptureSource(std::string name, Layout layout, bool live, double rate, bool loop)
        : name_(std::move(name)), layout_(layout), live_(live), rate_(rate), loop_(loop) {}

    cv::VideoCapture& first() { return first_; }
    // The rate the file or camera declares, when it declares a sensible one.
    void use_device_rate() {
        const double fps = first_.get(cv::CAP_PROP_FPS);
        if (fps > 0.0 && fps <= 1000.0) rate_ = fps;
    }
    cv::VideoCapture& second() { return second_; }

    // Reads the first frame to learn the size (and fail at open when nothing comes).
    void start() {
        StereoFrame probe;
        if (!read(probe)) throw Error(name_ + ": delivers no frame");
        width_ = probe.left.width();
        height_ = probe.left.height();
        if (std::int64_t{width_} * height_ > stereo::kMaxStereoPixels)
            throw Error(name_ + ": its views (" + std::to_string(width_) + "x" + std::to_string(height_) +
                        ") are more than the stereo matcher takes (" + std::to_string(stereo::kMaxStereoPixels) +
                        " pixels a view)");
        pending_ = std::move(probe);
        have_pending_ = true;
    }

    std::string description() const override {
        return name_ + " (" + std::to_string(width_) + "x" + std::to_string(height_) + " per view)";
    }
    int width() const override { return width_; }
    int height() const override { return height_; }
    double frame_rate_hz() const override { return rate_; }
    bool live() const override { return live_; }
    bool next(StereoFrame& frame) override {
        if (have_pending_) {
            std::swap(frame.left, pending_.left);
            std::swap(frame.right, pending_.right);
            have_pending_ = false;
        } else if (!read(frame)) {
            if (live_) throw Error(name_ + ": the camera stopped delivering frames");
            return false;
        }
        if (frame.left.width() != width_ || frame.left.height() != height_)
            throw Error(name_ + ": frame " + std::to_string(count_) + " changes size");
        stamp_next_frame(frame, count_, rate_);
        return true;
    }

private:
    bool read(StereoFrame& frame) {
        if (layout_ == Layout::pair) {
            if (!first_.grab() || !second_.grab()) return false;  // grab both first: closest in time
            if (!first_.retrieve(mat_) || mat_.empty()) return false;
            to_gray(mat_, gray_, frame.left);
            if (!second_.retrieve(mat_) || mat_.empty()) return false;
            to_gray(mat_, gray_, frame.right);
            if (!frame.left.same_size(frame.right)) throw Error(name_ + ": the two cameras give different sizes");
            return true;
        }
        if (!first_.read(mat_) || mat_.empty()) {
            if (!loop_ || live_ || count_ == 0) return false;
            first_.set(cv::CAP_PROP_POS_FRAMES, 0);
            if (!first_.read(mat_) || mat_.empty()) return false;
        }
        to_gray(mat_, gray_, whole_);
        if (layout_ == Layout::side_by_side)
            pipeline::split_side_by_side(whole_, frame.left, frame.right, name_);
        else
            pipeline::split_line_interlaced(whole_, frame.left, frame.right, name_);
        return true;
    }

    std::string name_;
    Layout layout_;
    bool live_;
    double rate_;
    bool loop_;
    cv::VideoCapture first_, second_;
    cv::Mat mat_, gray_;
    ImageU8 whole_;
    StereoFrame pending_;
    bool have_pending_ = false;
    int width_ = 0, height_ = 0;
    long long count_ = 0;
};

// Our errors say what went wrong in one line; OpenCV's own warnings would only repeat it. The
// libraries below it print on stderr past that logger, each set before its first use (a value the
// user set wins): FFmpeg logs through its own av_log unless OpenCV's FFmpeg backend is given a
// level when it starts, AV_LOG_QUIET (-8); OpenCV's own MJPEG reader, tried after FFmpeg fails,
// prints its AVI parse errors ("Unexpected element") and reads nothing FFmpeg cannot, so it is
// left out. Once, before the first capture opens.
void quiet_opencv() {
    static std::once_flag once;
    std::call_once(once, [] {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
        ::setenv("OPENCV_VIDEOIO_PRIORITY_CV_MJPEG", "0", /*overwrite=*/0);
    });
}

}  // namespace

std::unique_ptr<StereoSource> open_video_source(const pipeline::SourceSpec& spec, const SourceOptions& o) {
    quiet_opencv();
    if (spec.kind == "sbs" || spec.kind == "interlaced") {
        auto source = std::make_unique<CaptureSource>(
            spec.text, spec.kind == "sbs" ? Layout::side_by_side : Layout::line_interlaced, false, o.frame_rate_hz, o.loop);
        // FFmpeg by name: OpenCV's default (CAP_ANY) also probes gphoto2 cameras through libusb
        // for a file name, which takes time and leaks at exit.
        const std::string& file = spec.files[0];
        if (!source->first().open(file, cv::CAP_FFMPEG))
            throw Error(file + ": cannot open the video (missing, or not a video OpenCV reads)");
        source->use_device_rate();
        source->start();
        return source;
    }
    if (spec.kind == "camera") {
        const bool pair = spec.cameras.size() == 2;
        auto source = std::make_unique<CaptureSource>(spec.text, pair ? Layout::pair : Layout::side_by_side, true,
                                                      o.frame_rate_hz, false);
        // Video4Linux by name, not CAP_ANY's probe through gphoto2 and libusb (see above).
        for (std::size_t k = 0; k < spec.cameras.size(); ++k) {
            cv::VideoCapture& capture = k == 0 ? source->first() : source->second();
            if (!capture.open(spec.cameras[k], cv::CAP_V4L2))
                throw ParameterError("source", spec.text + ": camera " + std::to_string(spec.cameras[k]) +
                                                   " is not there (cannot open it)");
        }
        source->use_device_rate();
        source->start();
        return source;
    }
    return nullptr;
}

void register_opencv_sources() { pipeline::register_source_opener(&open_video_source); }

}  // namespace videt::opencv
