#include "videt/image_io.hpp"

#include <gtest/gtest.h>

#include "videt/error.hpp"

TEST(ImageIo, ReadsBundledMiddleburyPair) {
    const auto left = videt::read_image8(std::string(VIDET_DATA_DIR) + "/stereo/teddy/left.png");
    EXPECT_EQ(left.width(), 450);
    EXPECT_EQ(left.height(), 375);
    EXPECT_EQ(left.channels(), 3);
    const auto gray = videt::to_gray(left);
    EXPECT_EQ(gray.channels(), 1);
}
