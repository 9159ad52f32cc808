#include "image/image.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>

#include <stb_image.h>
#include <stb_image_write.h>
#include <turbojpeg.h>

namespace bolyai {

Expected<Image8> decode_image(std::span<const std::uint8_t> bytes, const ImageLimits& limits) {
    int width = 0, height = 0, channels = 0;
    if (stbi_info_from_memory(bytes.data(), int(bytes.size()), &width, &height, &channels) &&
        (std::max(width, height) > limits.max_side || std::size_t(width) * std::size_t(height) > limits.max_pixels))
        return Error{"the image is " + std::to_string(width) + "x" + std::to_string(height) + " pixels; expected at most " +
                     std::to_string(limits.max_side) + " a side and " + std::to_string(limits.max_pixels) + " in all"};
    std::unique_ptr<stbi_uc, void (*)(void*)> data(
        stbi_load_from_memory(bytes.data(), int(bytes.size()), &width, &height, &channels, 3), stbi_image_free);
    if (!data) return Error{std::string("cannot decode the image (") + stbi_failure_reason() + "); expected PNG or JPEG"};
    Image8 image(width, height, 3);
    std::copy_n(data.get(), image.pixels.size(), image.pixels.begin());
    return image;
}

Expected<Image8> read_image(const std::filesystem::path& path, const ImageLimits& limits) {
    std::ifstream file(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
    if (!file && !file.eof()) return Error{path.string() + ": cannot read the file"};
    auto image = decode_image(bytes, limits);
    if (!image) return Error{path.string() + ": " + image.error()};
    return image;
}

namespace {

Expected<void> write_jpeg(const std::filesystem::path& path, const Image8& image, int quality) {
    std::unique_ptr<void, int (*)(tjhandle)> compressor(tjInitCompress(), tjDestroy);
    unsigned char* jpeg = nullptr;
    unsigned long size = 0;
    int pixel_format = image.channels == 4 ? TJPF_RGBA : TJPF_RGB;
    if (tjCompress2(compressor.get(), image.pixels.data(), image.width, 0, image.height, pixel_format, &jpeg, &size,
                    TJSAMP_420, std::clamp(quality, 1, 100), TJFLAG_FASTDCT) != 0)
        return Error{path.string() + ": JPEG encoding failed: " + tjGetErrorStr2(compressor.get())};
    std::unique_ptr<unsigned char, void (*)(unsigned char*)> owned(jpeg, tjFree);
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(jpeg), std::streamsize(size));
    if (!out) return Error{path.string() + ": cannot write the file"};
    return {};
}

}  // namespace

Expected<void> write_image(const std::filesystem::path& path, const Image8& image, int jpeg_quality) {
    std::string extension = path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
    if (extension == ".jpg" || extension == ".jpeg") return write_jpeg(path, image, jpeg_quality);
    if (extension != ".png") return Error{path.string() + ": unknown image type '" + extension + "'; expected .png, .jpg or .jpeg"};
    if (!stbi_write_png(path.c_str(), image.width, image.height, image.channels, image.pixels.data(), image.width * image.channels))
        return Error{path.string() + ": cannot write the PNG file"};
    return {};
}

}  // namespace bolyai
