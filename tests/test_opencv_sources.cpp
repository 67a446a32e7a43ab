// The OpenCV adapter's video sources: a side-by-side and a line-interlaced video are split into
// their views frame by frame, and a video that ends stops the run cleanly (videt run).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "require_tool.hpp"
#include "videt/opencv/video_sources.hpp"
#include "videt/pipeline/source.hpp"

namespace fs = std::filesystem;
using namespace videt;

namespace {

// Each view: a bright vertical bar whose position tells the view and the frame.
cv::Mat view(int w, int h, int frame, bool right) {
    cv::Mat m(h, w, CV_8UC1, cv::Scalar(20));
    const int x = 8 + 3 * frame + (right ? 0 : 6);
    m(cv::Rect(x, 0, 6, h)).setTo(cv::Scalar(230));
    return m;
}

fs::path write_video(const fs::path& path, bool interlaced, int frames) {
    const int w = 64, h = 48;
    const cv::Size size = interlaced ? cv::Size(w, 2 * h) : cv::Size(2 * w, h);
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, size, false);
    if (!writer.isOpened()) return {};
    for (int k = 0; k < frames; ++k) {
        const cv::Mat l = view(w, h, k, false), r = view(w, h, k, true);
        cv::Mat whole(size, CV_8UC1);
        for (int y = 0; y < h; ++y)
            if (interlaced) {
                l.row(y).copyTo(whole.row(2 * y));
                r.row(y).copyTo(whole.row(2 * y + 1));
            } else {
                l.row(y).copyTo(whole.row(y).colRange(0, w));
                r.row(y).copyTo(whole.row(y).colRange(w, 2 * w));
            }
        writer.write(whole);
    }
    return path;
}

// Column of the bar's left edge in a gray image's middle row.
int bar_x(const ImageU8& im) {
    for (int x = 0; x < im.width(); ++x)
        if (im(x, im.height() / 2) > 128) return x;
    return -1;
}

}  // namespace

TEST(OpenCvVideo, SideBySideAndInterlacedVideosEnd) {
    opencv::register_opencv_sources();
    const fs::path dir = fs::temp_directory_path() / ("videt_cvvideo_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (bool interlaced : {false, true}) {
        const fs::path file = write_video(dir / (interlaced ? "inter.avi" : "sbs.avi"), interlaced, 6);
        if (file.empty()) VIDET_SKIP_WITHOUT("this OpenCV cannot write MJPG AVI");
        auto source = pipeline::open_source((interlaced ? "interlaced:" : "sbs:") + file.string(), {});
        EXPECT_EQ(source->width(), 64);
        EXPECT_EQ(source->height(), 48);
        EXPECT_NEAR(source->frame_rate_hz(), 25.0, 1e-6);
        pipeline::StereoFrame f;
        for (int k = 0; k < 6; ++k) {
            ASSERT_TRUE(source->next(f)) << k;
            EXPECT_NEAR(bar_x(f.left), 14 + 3 * k, 1) << k;   // the left view's bar is 6 px to the right
            EXPECT_NEAR(bar_x(f.right), 8 + 3 * k, 1) << k;
        }
        EXPECT_FALSE(source->next(f));  // the video ends
    }
    // Through the CLI: a clean stop, a message, exit 0.
    const std::string cmd = std::string(VIDET_CLI) + " run --simulated --max-disparity 15 --seconds 5 --source sbs:" +
                            (dir / "sbs.avi").string() + " >/dev/null 2>" + (dir / "err.txt").string();
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    fs::remove_all(dir);
}
