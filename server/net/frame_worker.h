// Renders and encodes frames off the network thread: one job at a time, each spread over all
// cores by the renderer, the next one chosen so that every viewer waiting gets an equal share of
// render time (stream/fair_queue.h). Encoding (one core's work) runs on a thread of its own,
// alongside the next frame's render, so that with several viewers the other core is not left idle
// while a frame is encoded.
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

#include "net/protocol.h"
#include "stream/fair_queue.h"
#include "stream/frame_policy.h"
#include "stream/scene_catalog.h"

namespace bolyai {

struct FrameJob {
    int viewer = 0;
    std::uint64_t version = 0;  // of the viewer's view this frame shows
    std::shared_ptr<const LoadedScene> scene;
    Camera camera;
    RenderSettings settings;
    std::vector<Avatar> avatars;
    FrameStep step;
    FramePolicy policy;
    std::shared_ptr<std::vector<glm::vec3>> sums;  // the viewer's accumulation, owned by its job
    protocol::FrameHeader header;  // input seq filled in; size, times, samples by the worker; the id when sent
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
    bool final = false;      // refinement has converged: the still view's last frame
};

class FrameWorker {
public:
    // deliver is called on the worker's encoding thread with each finished frame.
    explicit FrameWorker(std::function<void(FrameResult)> deliver);
    ~FrameWorker();

    void submit(FrameJob job);
    // A viewer gone: its waiting job is dropped and its share of render time forgotten.
    void forget(int viewer);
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
    void render(Rendered& frame);
    void encode_frames();
    FrameResult encode(Rendered& frame);
    std::vector<std::uint8_t> spare_message();

    std::function<void(FrameResult)> deliver_;
    std::mutex mutex_;  // guards what follows, up to the encoder
    std::condition_variable job_due_, frame_rendered_, image_free_;
    FairQueue<FrameJob> jobs_;
    std::deque<Rendered> rendered_;
    // Images reused frame after frame: one being rendered while one is encoded.
    std::vector<Image8> spare_images_;
    std::vector<std::vector<std::uint8_t>> spare_messages_;
    bool stopping_ = false;
    JpegEncoder encoder_;  // the encoding thread's
    std::thread render_thread_, encode_thread_;
};

}  // namespace bolyai
