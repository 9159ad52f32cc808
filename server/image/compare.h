// Image error metrics shared by `bolyai compare`, the tests and the accuracy benchmarks.
#pragma once

#include "image/image.h"
#include "util/expected.h"

namespace bolyai {

struct ImageDifference {
    double psnr_db;            // over all channels, 8-bit peak; +infinity for identical images
    double bad_pixel_fraction; // pixels whose largest channel differs by more than the threshold
};

// Threshold in 8-bit steps (8 means 8/255).
Expected<ImageDifference> compare_images(const Image8& a, const Image8& b, int threshold = 8);

}  // namespace bolyai
