// The image metrics behind `bolyai compare`, against hand-computed values, and the command's exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "image/compare.h"

namespace bolyai {
namespace {

TEST(Compare, PsnrAndBadPixelsOfKnownDifferences) {
    Image8 a(4, 2, 3), b(4, 2, 3);
    EXPECT_TRUE(std::isinf(compare_images(a, b)->psnr_db));
    // One channel of one pixel off by 16 (bad), one by 8 (not bad: the threshold is "more than").
    b.at(0, 0)[1] = 16;
    b.at(3, 1)[2] = 8;
    auto d = compare_images(a, b);
    ASSERT_TRUE(d.ok());
    double mse = (16.0 * 16 + 8 * 8) / 24;
    EXPECT_NEAR(d->psnr_db, 10 * std::log10(255.0 * 255 / mse), 1e-9);
    EXPECT_DOUBLE_EQ(d->bad_pixel_fraction, 1.0 / 8);
    EXPECT_FALSE(compare_images(a, Image8(2, 2, 3)).ok());
}

TEST(Compare, CommandExitsOutsideItsThresholds) {
    Image8 a(8, 8, 3), b(8, 8, 3);
    b.at(1, 1)[0] = 200;
    auto dir = std::filesystem::temp_directory_path();
    ASSERT_TRUE(write_image(dir / "bolyai-compare-a.png", a).ok());
    ASSERT_TRUE(write_image(dir / "bolyai-compare-b.png", b).ok());
    std::string command = std::string(BOLYAI_BINARY) + " compare " + (dir / "bolyai-compare-a.png").string() + " " +
                          (dir / "bolyai-compare-b.png").string() + " > /dev/null 2>&1";
    EXPECT_EQ(std::system((command + " --max-bad 0.05").c_str()), 0);
    EXPECT_NE(std::system((command + " --max-bad 0.01").c_str()), 0);
    EXPECT_NE(std::system((command + " --min-psnr 40").c_str()), 0);
}

}  // namespace
}  // namespace bolyai
