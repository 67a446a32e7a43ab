// read_disparity, the one disparity reader of every command: a PFM as it is; a gray 8/16-bit
// PNG/PNM as value / scale with 0 = unknown (+inf); a PNG/PNM without a scale refused naming the
// parameter and the file; RGB, missing and empty files refused naming the file; a depth map
// (tagged by its side file, as videt stereo --depth writes it) and a JPEG refused naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>

#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"

namespace videt {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(ReadDisparity, PfmAsItIs) {
    const ScratchDir dir;
    ImageF32 map(3, 2, 1);
    const float values[] = {0.25f, 7.5f, kInf, 63.0f, 1e-3f, 12.125f};
    for (int k = 0; k < 6; ++k) map.data()[k] = values[k];
    write_pfm(dir.file("d.pfm"), map);
    const ImageF32 back = read_disparity(dir.file("d.pfm"), 0.0);  // a PFM needs no scale
    ASSERT_TRUE(back.same_size(map));
    for (int k = 0; k < 6; ++k) EXPECT_EQ(back.data()[k], values[k]) << k;
}

TEST(ReadDisparity, PngIsValueOverScaleAndZeroUnknown) {
    const ScratchDir dir;
    ImageU16 deep(4, 1, 1);
    const std::uint16_t v16[] = {0, 8, 12, 65535};
    for (int k = 0; k < 4; ++k) deep.data()[k] = v16[k];
    write_png(dir.file("deep.png"), deep);
    const ImageF32 d = read_disparity(dir.file("deep.png"), 4.0);
    EXPECT_EQ(d(0, 0), kInf);
    EXPECT_EQ(d(1, 0), 2.0f);
    EXPECT_EQ(d(2, 0), 3.0f);
    EXPECT_EQ(d(3, 0), 65535.0f / 4.0f);
    ImageU8 gt(2, 1, 1);
    gt.data()[0] = 30;
    gt.data()[1] = 0;
    write_pnm(dir.file("gt.pgm"), gt);
    const ImageF32 g = read_disparity(dir.file("gt.pgm"), 3.0);
    EXPECT_EQ(g(0, 0), 10.0f);
    EXPECT_EQ(g(1, 0), kInf);
}

TEST(ReadDisparity, PngWithoutAScaleNamesTheParameterAndTheFile) {
    const ScratchDir dir;
    write_png(dir.file("gt.png"), ImageU8(2, 2, 1, 5));
    for (double scale : {0.0, -1.0, std::nan("")}) {
        try {
            read_disparity(dir.file("gt.png"), scale);
            FAIL() << scale;
        } catch (const ParameterError& e) {
            EXPECT_EQ(e.parameter(), "disparity_scale");
            EXPECT_NE(e.problem().find("gt.png"), std::string::npos) << e.what();
        }
    }
}

TEST(ReadDisparity, BadFilesNameTheFile) {
    const ScratchDir dir;
    write_png(dir.file("rgb.png"), ImageU8(2, 2, 3, 5));
    write_pfm(dir.file("rgb.pfm"), ImageF32(2, 2, 3, 1.0f));
    std::ofstream(dir.file("empty.png")).close();
    for (const char* name : {"rgb.png", "rgb.pfm", "empty.png", "missing.png"}) {
        try {
            read_disparity(dir.file(name), 4.0);
            FAIL() << name;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
}

std::string message_of(const std::function<void()>& fn) {
    try {
        fn();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ImageF32 depth_map() {
    ImageF32 depth(4, 3, 1);
    for (std::size_t k = 0; k < depth.size(); ++k) depth.data()[k] = 800.0f + 10.0f * static_cast<float>(k);
    depth.data()[5] = kInf;
    return depth;
}

TEST(DepthTag, ADepthMapIsRefusedAsADisparityNamingTheFile) {
    const ScratchDir dir;
    const std::string path = dir.file("depth.pfm");
    write_depth_pfm(path, depth_map());
    ASSERT_TRUE(std::ifstream(depth_tag_path(path)).good());
    EXPECT_EQ(depth_tag_path(path), path + ".json");
    EXPECT_TRUE(is_tagged_depth_map(path));
    const std::string what = message_of([&] { read_disparity(path, 0.0); });
    EXPECT_EQ(what, path + ": is a depth map (mm), written by videt stereo --depth (tag " + path +
                        ".json); give the disparity map (videt stereo -o)");
    EXPECT_EQ(message_of([&] { check_not_depth_map(path); }), what);
    // The PFM itself is the plain PFM write_pfm writes (the tag lives beside it), and reads as such.
    write_pfm(dir.file("plain.pfm"), depth_map());
    EXPECT_EQ(read_all(path), read_all(dir.file("plain.pfm")));
    EXPECT_EQ(read_pfm(path), depth_map());
    // The tag says what it is.
    const std::string tag = read_all(depth_tag_path(path));
    for (const char* field : {"\"videt_map\": \"depth\"", "\"unit\": \"mm\"", "\"pfm_fnv1a64\"", "\"pfm_bytes\""})
        EXPECT_NE(tag.find(field), std::string::npos) << field << " in " << tag;
}

TEST(DepthTag, UntaggedPfmsAndOtherProgramsJsonStayDisparities) {
    const ScratchDir dir;
    const std::string path = dir.file("disp.pfm");
    write_pfm(path, depth_map());  // Middlebury's PFMs have no tag
    EXPECT_FALSE(is_tagged_depth_map(path));
    EXPECT_EQ(read_disparity(path, 0.0), depth_map());
    std::ofstream(path + ".json") << "{\"camera\": \"left\"}\n";  // someone else's side file
    EXPECT_FALSE(is_tagged_depth_map(path));
    EXPECT_EQ(read_disparity(path, 0.0), depth_map());
}

TEST(DepthTag, ATagWrittenForOtherDataIsNotGuessedAt) {
    const ScratchDir dir;
    const std::string path = dir.file("map.pfm");
    write_depth_pfm(path, depth_map());
    ImageF32 other = depth_map();
    other.data()[0] = 1.0f;
    write_pfm(path, other);  // same size, other values: the tag is stale
    const std::string what = message_of([&] { read_disparity(path, 0.0); });
    EXPECT_EQ(what.rfind(path + ": its tag " + path + ".json", 0), 0u) << what;
    EXPECT_NE(what.find("not this file's data"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
}

TEST(ReadDisparity, AJpegIsRefusedNamingTheFile) {
    const std::string jpeg = std::string(VIDET_DATA_DIR) + "/calibration/opencv-stereo-sample/left01.jpg";
    const std::string what = message_of([&] { read_disparity(jpeg, 4.0); });
    EXPECT_EQ(what.rfind(jpeg + ": a JPEG is not read as a disparity map", 0), 0u) << what;
}

}  // namespace
}  // namespace videt
