// The core's JPEG decoding against OpenCV's cv::imread, pixel for pixel and byte for byte:
// OpenCV decodes through libjpeg (Debian's libjpeg62-turbo) with libjpeg's defaults — the
// accurate integer IDCT (JDCT_ISLOW) and fancy upsampling — and the core through TurboJPEG with
// TJFLAG_ACCURATEDCT and without TJFLAG_FASTUPSAMPLE, the same decoder with the same settings.
// Compared: every sample JPEG of data/calibration/opencv-stereo-sample (gray) with
// IMREAD_UNCHANGED, IMREAD_GRAYSCALE and IMREAD_COLOR; colour JPEGs of every chroma subsampling
// (fuzz/seeds/image) and colour JPEGs OpenCV writes itself (baseline, progressive, optimised
// Huffman tables, restart markers) with IMREAD_COLOR. A depth map's PFM (tagged by its side file)
// is read by cv::imread as written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

using namespace videt;
namespace fs = std::filesystem;

namespace {

const std::string kSampleDir = std::string(VIDET_DATA_DIR) + "/calibration/opencv-stereo-sample";
const std::string kSeeds = std::string(VIDET_SOURCE_DIR) + "/fuzz/seeds/image";

std::vector<std::string> sample_jpegs() {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(kSampleDir))
        if (e.path().extension() == ".jpg") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

// The first sample that differs between ours (channels as read) and OpenCV's (BGR for 3
// channels), or -1 where every byte is the same.
long long first_difference(const ImageU8& ours, const cv::Mat& theirs) {
    if (theirs.cols != ours.width() || theirs.rows != ours.height() || theirs.channels() != ours.channels() ||
        theirs.depth() != CV_8U)
        return 0;
    for (int y = 0; y < ours.height(); ++y) {
        const std::uint8_t* row = theirs.ptr<std::uint8_t>(y);
        for (int x = 0; x < ours.width(); ++x)
            for (int c = 0; c < ours.channels(); ++c) {
                const int cv_channel = ours.channels() == 3 ? 2 - c : c;  // BGR
                if (ours(x, y, c) != row[x * ours.channels() + cv_channel])
                    return (static_cast<long long>(y) * ours.width() + x) * ours.channels() + c;
            }
    }
    return -1;
}

ImageU8 gray_to_rgb(const ImageU8& gray) {
    ImageU8 rgb(gray.width(), gray.height(), 3);
    for (int y = 0; y < gray.height(); ++y)
        for (int x = 0; x < gray.width(); ++x)
            for (int c = 0; c < 3; ++c) rgb(x, y, c) = gray(x, y);
    return rgb;
}

TEST(JpegAgainstOpenCv, EverySampleJpegDecodesByteForByteAsCvImread) {
    const std::vector<std::string> files = sample_jpegs();
    ASSERT_EQ(files.size(), 26u);
    for (const std::string& path : files) {
        const ImageU8 ours = read_image8(path);
        ASSERT_EQ(ours.channels(), 1) << path;  // the sample is gray
        EXPECT_EQ(first_difference(ours, cv::imread(path, cv::IMREAD_UNCHANGED)), -1) << path << " IMREAD_UNCHANGED";
        EXPECT_EQ(first_difference(read_gray8(path), cv::imread(path, cv::IMREAD_GRAYSCALE)), -1) << path << " IMREAD_GRAYSCALE";
        EXPECT_EQ(first_difference(gray_to_rgb(ours), cv::imread(path, cv::IMREAD_COLOR)), -1) << path << " IMREAD_COLOR";
    }
}

// Colour: ours in RGB, OpenCV's in BGR, every byte the same. read_gray8 of a colour JPEG is
// to_gray of those RGB pixels, as for a PNG of them — not libjpeg's Y plane, which
// IMREAD_GRAYSCALE gives (it differs where the chroma varies within a block: by up to 20 gray
// levels on the noisy picture below).
void expect_colour_as_opencv(const std::string& path) {
    const ImageU8 ours = read_image8(path);
    ASSERT_EQ(ours.channels(), 3) << path;
    EXPECT_EQ(first_difference(ours, cv::imread(path, cv::IMREAD_COLOR)), -1) << path;
    EXPECT_EQ(read_gray8(path), to_gray(ours)) << path;
}

TEST(JpegAgainstOpenCv, ColourJpegsOfEverySubsamplingDecodeByteForByteAsCvImread) {
    for (const char* name : {"rgb444.jpg", "rgb422.jpg", "rgb420.jpg", "rgb440.jpg", "rgb411.jpg", "rgb420_progressive.jpg"})
        expect_colour_as_opencv(kSeeds + "/" + name);
    EXPECT_EQ(first_difference(read_image8(kSeeds + "/gray.jpg"), cv::imread(kSeeds + "/gray.jpg", cv::IMREAD_UNCHANGED)), -1);
}

// A scan libjpeg only warns about ("Corrupt JPEG data: bad Huffman code"): cv::imread returns a
// picture of it; the core refuses the file.
TEST(JpegAgainstOpenCv, AScanLibjpegWarnsAboutIsRefusedWhereCvImreadDecodesIt) {
    const std::string path = kSeeds + "/gray_bad_huffman.jpg";
    EXPECT_FALSE(cv::imread(path, cv::IMREAD_UNCHANGED).empty());
    try {
        read_image8(path);
        ADD_FAILURE() << "accepted " << path;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": corrupt or truncated JPEG: Corrupt JPEG data"), std::string::npos)
            << e.what();
    }
}

TEST(JpegAgainstOpenCv, ColourJpegsOpenCvWritesDecodeByteForByteAsCvImread) {
    const ScratchDir dir;
    cv::Mat picture(480, 640, CV_8UC3);
    std::mt19937 rng(29);
    for (int y = 0; y < picture.rows; ++y)
        for (int x = 0; x < picture.cols; ++x) {
            cv::Vec3b& p = picture.at<cv::Vec3b>(y, x);
            const int noise = static_cast<int>(rng() % 40);
            p = cv::Vec3b(static_cast<std::uint8_t>((x * 255 / 639 + noise) & 0xFF), static_cast<std::uint8_t>(y * 255 / 479),
                          static_cast<std::uint8_t>(((x / 16 + y / 16) & 1) ? 200 + noise : 20));
        }
    const std::vector<std::pair<std::string, std::vector<int>>> variants = {
        {"baseline_q95.jpg", {}},
        {"q50.jpg", {cv::IMWRITE_JPEG_QUALITY, 50}},
        {"progressive.jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1}},
        {"optimised.jpg", {cv::IMWRITE_JPEG_OPTIMIZE, 1}},
        {"restart.jpg", {cv::IMWRITE_JPEG_RST_INTERVAL, 7}},
    };
    for (const auto& [name, params] : variants) {
        ASSERT_TRUE(cv::imwrite(dir / name, picture, params)) << name;
        expect_colour_as_opencv(dir / name);
    }
}

TEST(JpegAgainstOpenCv, ADepthMapsPfmStaysOneCvImreadReads) {
    const ScratchDir dir;
    ImageF32 depth(5, 3, 1);
    for (std::size_t k = 0; k < depth.size(); ++k) depth.data()[k] = 500.0f + 25.0f * static_cast<float>(k);
    write_depth_pfm(dir / "depth.pfm", depth);
    ASSERT_TRUE(is_tagged_depth_map(dir / "depth.pfm"));
    const cv::Mat theirs = cv::imread(dir / "depth.pfm", cv::IMREAD_UNCHANGED);
    ASSERT_EQ(theirs.type(), CV_32FC1);
    ASSERT_EQ(theirs.cols, 5);
    ASSERT_EQ(theirs.rows, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) EXPECT_EQ(theirs.at<float>(y, x), depth(x, y)) << x << "," << y;
}

}  // namespace
