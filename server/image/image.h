// Images in memory and on disk: 8-bit sRGB pixels as files hold them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "util/expected.h"

namespace bolyai {

// Row-major, top row first, channels interleaved (3 = RGB, 4 = RGBA).
struct Image8 {
    int width = 0;
    int height = 0;
    int channels = 3;
    std::vector<std::uint8_t> pixels;

    Image8() = default;
    Image8(int w, int h, int c) : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c) {}
    std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * channels]; }
    const std::uint8_t* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * channels]; }
};

// What an image may measure before it is decoded: a file's header can claim sizes whose pixels
// would not fit in memory.
struct ImageLimits {
    int max_side = 1 << 16;
    std::size_t max_pixels = std::size_t(1) << 28;
};
// PNG or JPEG, by content. Always returns 3 channels.
Expected<Image8> read_image(const std::filesystem::path& path, const ImageLimits& limits = {});
// A PNG or JPEG file's bytes, decoded (what a viewer sees of a frame). Always returns 3 channels.
Expected<Image8> decode_image(std::span<const std::uint8_t> bytes, const ImageLimits& limits = {});
// Format by extension: .png, .jpg/.jpeg (quality 1..100).
Expected<void> write_image(const std::filesystem::path& path, const Image8& image, int jpeg_quality = 90);

}  // namespace bolyai
