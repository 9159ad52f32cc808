#include "encode/jpeg.h"

#include <algorithm>

#include <turbojpeg.h>

namespace bolyai {

JpegEncoder::JpegEncoder() : handle_(tjInitCompress()) {}

JpegEncoder::~JpegEncoder() {
    if (buffer_) tjFree(buffer_);
    if (handle_) tjDestroy(handle_);
}

bool JpegEncoder::encode(const Image8& image, int quality, std::vector<std::uint8_t>& out, bool full_chroma) {
    if (!handle_) return false;
    unsigned long size = capacity_;
    int format = image.channels == 4 ? TJPF_RGBA : TJPF_RGB;
    // TJFLAG_NOREALLOC is not set: TurboJPEG may replace buffer_ with a larger one.
    if (tjCompress2(handle_, image.pixels.data(), image.width, 0, image.height, format, &buffer_, &size,
                    full_chroma ? TJSAMP_444 : TJSAMP_420,
                    std::clamp(quality, 1, 100), TJFLAG_FASTDCT) != 0)
        return false;
    capacity_ = std::max(capacity_, size);
    out.insert(out.end(), buffer_, buffer_ + size);
    return true;
}

}  // namespace bolyai
