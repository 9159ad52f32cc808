#include "net/frame_worker.h"

#include <chrono>

namespace bolyai {

bool encode_frame(JpegEncoder& encoder, const Image8& image, int samples, const FrameEncoding& encoding,
                  std::vector<std::uint8_t>& out) {
    const bool final = encoding.is_final(samples);
    return encoder.encode(image, final ? encoding.final_jpeg_quality : encoding.jpeg_quality, out, final);
}

FrameWorker::FrameWorker(std::function<void(FrameResult)> deliver)
    : deliver_(std::move(deliver)), thread_([this] { run(); }) {}

FrameWorker::~FrameWorker() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void FrameWorker::submit(FrameJob job) {
    {
        std::lock_guard lock(mutex_);
        jobs_.push_back(std::move(job));
    }
    wake_.notify_one();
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

void FrameWorker::run() {
    using clock = std::chrono::steady_clock;
    for (;;) {
        FrameJob job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
            if (stopping_) return;
            job = std::move(jobs_.front());
            jobs_.pop_front();
        }
        auto start = clock::now();
        bool finished = job.scene->renderer.render_into(job.camera, job.settings, job.avatars, job.first_sample,
                                                        job.samples, *job.sums, image_, job.abandon.get());
        if (!finished) {
            // Let go of the viewer's buffer before the viewer hears of this frame: unshared, the
            // server reuses it for the next image rather than touching new pages (server.cpp).
            job.sums.reset();
            FrameResult result;
            result.viewer = job.viewer;
            result.abandoned = true;
            deliver_(std::move(result));
            continue;
        }
        int total = job.first_sample + job.samples;
        job.sums.reset();  // as above
        auto rendered = clock::now();

        FrameResult result;
        result.viewer = job.viewer;
        result.version = job.version;
        result.samples = total;
        protocol::FrameHeader& header = job.header;
        header.width = std::uint16_t(job.settings.width);
        header.height = std::uint16_t(job.settings.height);
        header.samples = std::uint32_t(total);
        header.flags = std::uint16_t((job.first_sample > 0 ? protocol::kFlagRefined : 0) |
                                     (job.encoding.is_final(total) ? protocol::kFlagFinal : 0));
        if (!job.encode) {
            deliver_(std::move(result));
            continue;
        }
        result.message = spare_message();
        result.message.resize(protocol::kFrameHeaderSize);
        if (!encode_frame(encoder_, image_, total, job.encoding, result.message)) {
            result.message.clear();  // delivered empty: the viewer is free for its next frame
            deliver_(std::move(result));
            continue;
        }
        auto encoded = clock::now();
        using us = std::chrono::microseconds;
        header.render_us = std::uint32_t(std::chrono::duration_cast<us>(rendered - start).count());
        header.encode_us = std::uint32_t(std::chrono::duration_cast<us>(encoded - rendered).count());
        auto bytes = protocol::encode_frame_header(header);
        std::copy(bytes.begin(), bytes.end(), result.message.begin());
        result.render_ms = header.render_us / 1000.0;
        result.encode_ms = header.encode_us / 1000.0;
        deliver_(std::move(result));
    }
}

}  // namespace bolyai
