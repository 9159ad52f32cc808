// What a viewer is sent of its view (SPEC 6): a fresh frame whenever the view changes; while it
// is still, a refinement of one more sample per pixel at a time, sent at 2, 4, 8, ... samples and
// at the limit, the last at a higher quality with full-resolution chroma; then nothing until the
// view changes again. The server streams by this and bench-accuracy measures what it sends.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "encode/jpeg.h"
#include "image/image.h"

namespace bolyai {

// One job's worth of work on a view.
struct FrameStep {
    int first_sample = 0;  // 0: a fresh image; more: a refinement of the samples so far
    int samples = 1;
    bool encode = true;  // false: only accumulate (a step that is not sent)
};

struct FramePolicy {
    int jpeg_quality = 80;  // of every frame but a refinement's last, with chroma at half resolution (4:2:0)
    int final_jpeg_quality = 100;  // of the last, which a still view keeps, with full-resolution chroma (4:4:4)
    // A still view converges to this many samples per pixel: within 40 dB of the reference
    // renderer's in every thesis and showcase view (README, Accuracy).
    int refine_samples = 64;

    bool is_final(int samples) const { return samples >= refine_samples; }
    bool is_sent(int samples) const { return (samples & (samples - 1)) == 0 || is_final(samples); }
    // What to do next for a view whose image holds `samples` samples per pixel (`fresh`: the view
    // has changed since): one sample per job, so that new input never waits behind more than one
    // image's work. Nothing once a still view has converged.
    std::optional<FrameStep> next_step(bool fresh, int samples) const;
};

// Appends the JPEG of an image of `samples` samples per pixel as the policy sends it; false if
// TurboJPEG fails.
bool encode_frame(JpegEncoder& encoder, const Image8& image, int samples, const FramePolicy& policy,
                  std::vector<std::uint8_t>& out);

}  // namespace bolyai
