// JPEG encoding of frames with TurboJPEG. One encoder per thread: a tjhandle is not shareable.
#pragma once

#include <cstdint>
#include <vector>

#include "image/image.h"

namespace bolyai {

class JpegEncoder {
public:
    JpegEncoder();
    ~JpegEncoder();
    JpegEncoder(const JpegEncoder&) = delete;
    JpegEncoder& operator=(const JpegEncoder&) = delete;

    // Appends the JPEG of the image (RGB; chroma at half resolution, 4:2:0, unless full_chroma)
    // to out; returns false if TurboJPEG fails.
    bool encode(const Image8& image, int quality, std::vector<std::uint8_t>& out, bool full_chroma = false);

private:
    void* handle_;
    unsigned char* buffer_ = nullptr;  // reused between frames: TurboJPEG grows it as needed
    unsigned long capacity_ = 0;
};

}  // namespace bolyai
