// read_disparity, the one disparity reader of every command: a PFM as it is; a gray 8/16-bit
// PNG/PNM as value / scale with 0 = unknown (+inf); a PNG/PNM without a scale refused naming the
// parameter and the file; RGB, missing and empty files refused naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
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

}  // namespace
}  // namespace videt
