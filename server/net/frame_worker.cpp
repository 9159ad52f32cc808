#include "net/frame_worker.h"

namespace bolyai {

using Clock = std::chrono::steady_clock;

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
        int viewer = job.viewer;
        jobs_.push(viewer, std::move(job));
    }
    job_due_.notify_one();
}

void FrameWorker::forget(int viewer) {
    std::lock_guard lock(mutex_);
    jobs_.forget(viewer);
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
    for (;;) {
        Rendered frame;
        {
            std::unique_lock lock(mutex_);
            job_due_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
            image_free_.wait(lock, [&] { return stopping_ || !spare_images_.empty(); });
            if (stopping_) return;
            if (jobs_.empty()) continue;  // forgotten while waiting for an image
            frame.job = jobs_.pop().second;
            frame.image = std::move(spare_images_.back());
            spare_images_.pop_back();
        }
        render(frame);
        {
            std::lock_guard lock(mutex_);
            jobs_.charge(frame.job.viewer, std::chrono::duration<double>(frame.render_time).count());
            rendered_.push_back(std::move(frame));
        }
        frame_rendered_.notify_one();
    }
}

void FrameWorker::render(Rendered& frame) {
    FrameJob& job = frame.job;
    auto start = Clock::now();
    const Renderer& renderer = job.scene->renderer;
    const FrameStep& step = job.step;
    // A refinement step that is not sent only accumulates: its image would never be looked at.
    frame.finished = step.encode ? renderer.render_into(job.camera, job.settings, job.avatars, step.first_sample,
                                                        step.samples, *job.sums, frame.image, job.abandon.get())
                                 : renderer.accumulate(job.camera, job.settings, job.avatars, step.first_sample,
                                                       step.samples, *job.sums, job.abandon.get());
    frame.render_time = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start);
    // Let go of the viewer's buffer before the viewer hears of this frame: unshared, the
    // scheduler reuses it for the next image rather than touching new pages.
    job.sums.reset();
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
    FrameJob& job = frame.job;
    FrameResult result;
    result.viewer = job.viewer;
    if (!frame.finished) {
        result.abandoned = true;
        return result;
    }
    int total = job.step.first_sample + job.step.samples;
    result.version = job.version;
    result.samples = total;
    result.final = job.policy.is_final(total);
    if (!job.step.encode) return result;
    protocol::FrameHeader& header = job.header;
    header.width = std::uint16_t(job.settings.width);
    header.height = std::uint16_t(job.settings.height);
    header.samples = std::uint32_t(total);
    header.flags = std::uint16_t((job.step.first_sample > 0 ? protocol::kFlagRefined : 0) |
                                 (job.policy.is_final(total) ? protocol::kFlagFinal : 0));
    auto start = Clock::now();
    result.message = spare_message();
    result.message.resize(protocol::kFrameHeaderSize);
    if (!encode_frame(encoder_, frame.image, total, job.policy, result.message)) {
        result.message.clear();  // delivered empty: the viewer is free for its next frame
        return result;
    }
    using us = std::chrono::microseconds;
    header.render_us = std::uint32_t(frame.render_time.count());
    header.encode_us = std::uint32_t(std::chrono::duration_cast<us>(Clock::now() - start).count());
    auto bytes = protocol::encode_frame_header(header);
    std::copy(bytes.begin(), bytes.end(), result.message.begin());
    result.render_ms = header.render_us / 1000.0;
    result.encode_ms = header.encode_us / 1000.0;
    return result;
}

}  // namespace bolyai
