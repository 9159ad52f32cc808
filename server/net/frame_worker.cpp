#include "net/frame_worker.h"

#include <chrono>

namespace bolyai {

bool encode_frame(JpegEncoder& encoder, const Image8& image, int samples, const FrameEncoding& encoding,
                  std::vector<std::uint8_t>& out) {
    const bool final = encoding.is_final(samples);
    return encoder.encode(image, final ? encoding.final_jpeg_quality : encoding.jpeg_quality, out, final);
}

FrameWorker::FrameWorker(std::function<void(FrameResult)> deliver)
    : deliver_(std::move(deliver)), spare_images_(2), render_thread_([this] { render_frames(); }),
      encode_thread_([this] { encode_frames(); }) {}

FrameWorker::~FrameWorker() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    job_due_.notify_all();
    frame_rendered_.notify_all();
    image_free_.notify_all();
    render_thread_.join();
    encode_thread_.join();
}

void FrameWorker::submit(FrameJob job) {
    {
        std::lock_guard lock(mutex_);
        jobs_.push_back(std::move(job));
    }
    job_due_.notify_one();
}

void FrameWorker::recycle(std::vector<std::uint8_t> message) {
    constexpr std::size_t kMaxSpares = 8;  // a few frames in flight per viewer, a few viewers
    std::lock_guard lock(mutex_);
    if (spare_messages_.size() < kMaxSpares) spare_messages_.push_back(std::move(message));
}

std::vector<std::uint8_t> FrameWorker::spare_message() {
    std::lock_guard lock(mutex_);
    if (spare_messages_.empty()) return {};
    std::vector<std::uint8_t> message = std::move(spare_messages_.back());
    spare_messages_.pop_back();
    message.clear();
    return message;
}

void FrameWorker::render_frames() {
    using clock = std::chrono::steady_clock;
    for (;;) {
        Rendered frame;
        {
            std::unique_lock lock(mutex_);
            job_due_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
            image_free_.wait(lock, [&] { return stopping_ || !spare_images_.empty(); });
            if (stopping_) return;
            frame.job = std::move(jobs_.front());
            jobs_.pop_front();
            frame.image = std::move(spare_images_.back());
            spare_images_.pop_back();
        }
        FrameJob& job = frame.job;
        auto start = clock::now();
        // A refinement step that is not sent only accumulates: its image would never be looked at.
        const Renderer& renderer = job.scene->renderer;
        frame.finished = job.encode ? renderer.render_into(job.camera, job.settings, job.avatars, job.first_sample,
                                                           job.samples, *job.sums, frame.image, job.abandon.get())
                                    : renderer.accumulate(job.camera, job.settings, job.avatars, job.first_sample,
                                                          job.samples, *job.sums, job.abandon.get());
        frame.render_time = std::chrono::duration_cast<std::chrono::microseconds>(clock::now() - start);
        // Let go of the viewer's buffer before the viewer hears of this frame: unshared, the
        // server reuses it for the next image rather than touching new pages (server.cpp).
        job.sums.reset();
        {
            std::lock_guard lock(mutex_);
            rendered_.push_back(std::move(frame));
        }
        frame_rendered_.notify_one();
    }
}

void FrameWorker::encode_frames() {
    for (;;) {
        Rendered frame;
        {
            std::unique_lock lock(mutex_);
            frame_rendered_.wait(lock, [&] { return stopping_ || !rendered_.empty(); });
            if (stopping_) return;
            frame = std::move(rendered_.front());
            rendered_.pop_front();
        }
        FrameResult result = encode(frame);
        {
            std::lock_guard lock(mutex_);
            spare_images_.push_back(std::move(frame.image));
        }
        image_free_.notify_one();
        deliver_(std::move(result));
    }
}

FrameResult FrameWorker::encode(Rendered& frame) {
    using clock = std::chrono::steady_clock;
    FrameJob& job = frame.job;
    FrameResult result;
    result.viewer = job.viewer;
    if (!frame.finished) {
        result.abandoned = true;
        return result;
    }
    int total = job.first_sample + job.samples;
    result.version = job.version;
    result.samples = total;
    protocol::FrameHeader& header = job.header;
    header.width = std::uint16_t(job.settings.width);
    header.height = std::uint16_t(job.settings.height);
    header.samples = std::uint32_t(total);
    header.flags = std::uint16_t((job.first_sample > 0 ? protocol::kFlagRefined : 0) |
                                 (job.encoding.is_final(total) ? protocol::kFlagFinal : 0));
    if (!job.encode) return result;
    auto start = clock::now();
    result.message = spare_message();
    result.message.resize(protocol::kFrameHeaderSize);
    if (!encode_frame(encoder_, frame.image, total, job.encoding, result.message)) {
        result.message.clear();  // delivered empty: the viewer is free for its next frame
        return result;
    }
    using us = std::chrono::microseconds;
    header.render_us = std::uint32_t(frame.render_time.count());
    header.encode_us = std::uint32_t(std::chrono::duration_cast<us>(clock::now() - start).count());
    auto bytes = protocol::encode_frame_header(header);
    std::copy(bytes.begin(), bytes.end(), result.message.begin());
    result.render_ms = header.render_us / 1000.0;
    result.encode_ms = header.encode_us / 1000.0;
    return result;
}

}  // namespace bolyai
