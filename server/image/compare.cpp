#include "image/compare.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace bolyai {

Expected<ImageDifference> compare_images(const Image8& a, const Image8& b, int threshold) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        return Error{"the images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) + " and " +
                     std::to_string(b.width) + "x" + std::to_string(b.height)};
    double squared = 0;
    std::size_t bad = 0, pixels = std::size_t(a.width) * a.height;
    for (std::size_t p = 0; p < pixels; ++p) {
        int largest = 0;
        for (int c = 0; c < a.channels; ++c) {
            int d = std::abs(int(a.pixels[p * a.channels + c]) - int(b.pixels[p * b.channels + c]));
            squared += double(d) * d;
            largest = std::max(largest, d);
        }
        bad += largest > threshold;
    }
    double mse = squared / double(pixels * a.channels);
    double psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
    return ImageDifference{psnr, double(bad) / double(pixels)};
}

}  // namespace bolyai
