// Renders and encodes frames off the network thread: one job at a time, each spread over all
// cores by the renderer, so viewers are served in the order their frames became due. Encoding
// (one core's work) runs on a thread of its own, alongside the next frame's render, so that with
// several viewers the other core is not left idle while a frame is encoded.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "encode/jpeg.h"
#include "net/protocol.h"
#include "net/scene_catalog.h"

namespace bolyai {

// How frames are sent: every frame at jpeg_quality with chroma at half resolution (4:2:0), but the
// last step of a refinement, which a still view keeps, at final_jpeg_quality with full-resolution
// chroma (4:4:4).
struct FrameEncoding {
    int jpeg_quality = 80;
    int final_jpeg_quality = 100;
    int sample_limit = 1;  // the refinement is final when it reaches this many samples per pixel
    bool is_final(int samples) const { return samples >= sample_limit; }
    // Of a refinement's steps only these are sent: 1, 2, 4, 8, ... samples and the last.
    bool is_sent(int samples) const { return (samples & (samples - 1)) == 0 || is_final(samples); }
};

// Appends the JPEG of an image of `samples` samples per pixel as it is sent; false if TurboJPEG
// fails. The server and bench-accuracy both encode through this, so the sweep measures what a
// viewer receives.
bool encode_frame(JpegEncoder& encoder, const Image8& image, int samples, const FrameEncoding& encoding,
                  std::vector<std::uint8_t>& out);

struct FrameJob {
    int viewer = 0;
    std::uint64_t version = 0;  // of the viewer's view this frame shows
    std::shared_ptr<const LoadedScene> scene;
    Camera camera;
    RenderSettings settings;
    std::vector<Avatar> avatars;
    int first_sample = 0, samples = 1;  // first_sample 0: a fresh image; more: refinement
    std::shared_ptr<std::vector<glm::vec3>> sums;  // the viewer's accumulation, owned by its job
    protocol::FrameHeader header;        // input seq filled in; size, times, samples by the worker;
                                         // the id when the frame is sent
    FrameEncoding encoding;
    bool encode = true;                  // false: only accumulate (a refinement step not sent)
    // Set when the view changed under a refinement step: the step stops and is dropped.
    std::shared_ptr<std::atomic<bool>> abandon;
};

struct FrameResult {
    int viewer = 0;
    std::uint64_t version = 0;
    int samples = 0;  // accumulated in this image
    std::vector<std::uint8_t> message;  // header + JPEG, ready to send but for the frame id; empty if not encoded
    double render_ms = 0, encode_ms = 0;
    bool abandoned = false;  // stopped part-way: nothing accumulated counts
};

class FrameWorker {
public:
    // deliver is called on the worker thread with each finished frame.
    explicit FrameWorker(std::function<void(FrameResult)> deliver);
    ~FrameWorker();

    void submit(FrameJob job);
    // Hands back a sent frame's message, whose buffer a later frame reuses: allocated anew, a
    // buffer this large comes as fresh pages from the kernel, each faulted in on first touch.
    void recycle(std::vector<std::uint8_t> message);

private:
    // A job whose image is rendered (or abandoned), waiting for the encoder.
    struct Rendered {
        FrameJob job;
        bool finished = false;
        Image8 image;
        std::chrono::microseconds render_time{0};
    };
    void render_frames();
    void encode_frames();
    FrameResult encode(Rendered& frame);
    std::vector<std::uint8_t> spare_message();

    std::function<void(FrameResult)> deliver_;
    std::mutex mutex_;  // guards what follows, up to the encoder
    std::condition_variable job_due_, frame_rendered_, image_free_;
    std::deque<FrameJob> jobs_;
    std::deque<Rendered> rendered_;
    // Images reused frame after frame: one being rendered while one is encoded.
    std::vector<Image8> spare_images_;
    std::vector<std::vector<std::uint8_t>> spare_messages_;
    bool stopping_ = false;
    JpegEncoder encoder_;  // the encoding thread's
    std::thread render_thread_, encode_thread_;
};

}  // namespace bolyai
