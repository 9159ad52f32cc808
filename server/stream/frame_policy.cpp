#include "stream/frame_policy.h"

namespace bolyai {

std::optional<FrameStep> FramePolicy::next_step(bool fresh, int samples) const {
    if (fresh) return FrameStep{0, 1, true};
    if (is_final(samples)) return std::nullopt;
    return FrameStep{samples, 1, is_sent(samples + 1)};
}

bool encode_frame(JpegEncoder& encoder, const Image8& image, int samples, const FramePolicy& policy,
                  std::vector<std::uint8_t>& out) {
    const bool final = policy.is_final(samples);
    return encoder.encode(image, final ? policy.final_jpeg_quality : policy.jpeg_quality, out, final);
}

}  // namespace bolyai
