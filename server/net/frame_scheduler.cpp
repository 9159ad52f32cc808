#include "net/frame_scheduler.h"

#include <algorithm>
#include <cmath>

namespace bolyai {

FrameScheduler::FrameScheduler(FramePolicy policy, std::function<void(FrameResult)> finished)
    : policy_(policy), worker_(std::move(finished)) {}

void FrameScheduler::schedule(ViewerSocket& socket, const LiveRoom& room) {
    ViewerConnection& viewer = *socket.getUserData();
    const ViewStream& stream = viewer.stream;
    if (stream.width == 0 || stream.job_pending || stream.frames_in_flight() >= kMaxFramesInFlight) return;
    if (socket.getBufferedAmount() > kMaxBufferedBytes) return;
    const bool fresh = stream.version != stream.shown_version;
    auto step = policy_.next_step(fresh, stream.samples);
    if (!step) return;  // still and converged: nothing to send
    worker_.submit(job_for(viewer, room, *step, fresh));
}

FrameJob FrameScheduler::job_for(ViewerConnection& viewer, const LiveRoom& live, FrameStep step, bool fresh) {
    ViewStream& stream = viewer.stream;
    const Room& room = live.room;
    const BodyState& body = room.body(viewer.id);
    FrameJob job;
    job.viewer = viewer.id;
    job.version = stream.version;
    job.scene = live.scene;
    job.camera.position = body.eye;
    job.camera.orientation = body.view();
    job.camera.up = body.frame * glm::dvec3(0, 1, 0);
    job.camera.fov_deg = stream.fov_deg.value_or(room.world().scene.fov_deg);
    job.policy = policy_;
    if (stream.jpeg_quality) job.policy.jpeg_quality = *stream.jpeg_quality;
    if (stream.auto_quality) {
        const AdaptiveQuality::Level& level = stream.adaptive.level();
        job.policy.jpeg_quality = level.jpeg_quality;
        job.policy.final_jpeg_quality = stream.adaptive.final_jpeg_quality();
    }
    // A refinement adds to the image it refines, so only a fresh frame takes a new size.
    if (fresh) {
        const double scale = stream.auto_quality ? stream.adaptive.level().scale : 1.0;
        stream.image_width = std::max(16, int(std::lround(stream.width * scale)));
        stream.image_height = std::max(16, int(std::lround(stream.height * scale)));
    }
    job.settings.width = stream.image_width;
    job.settings.height = stream.image_height;
    job.settings.shading = stream.phong ? Shading::Phong : Shading::Lambert;
    job.avatars = room.avatars_seen_by(viewer.id);
    job.step = step;
    // A fresh image is written over the viewer's own buffer (the frame worker lets go of it
    // before delivering), not into new pages faulted in one by one; anew only if still shared.
    if (fresh && (!stream.sums || stream.sums.use_count() > 1)) stream.sums = std::make_shared<std::vector<glm::vec3>>();
    job.sums = stream.sums;
    job.header.last_input_seq = room.last_input_seq(viewer.id);
    stream.abandon_refinement = fresh ? nullptr : std::make_shared<std::atomic<bool>>(false);
    job.abandon = stream.abandon_refinement;
    stream.job_pending = true;
    return job;
}

void FrameScheduler::deliver(ViewerSocket& socket, FrameResult result, double now) {
    ViewStream& stream = socket.getUserData()->stream;
    stream.job_pending = false;
    stream.abandon_refinement = nullptr;
    if (result.abandoned) return;  // the changed view's frame comes next
    stream.shown_version = result.version;
    stream.samples = result.samples;
    if (result.message.empty()) return;
    // Numbered when sent, so that steps not sent leave no gaps to wait for.
    protocol::set_frame_id(result.message, ++stream.last_frame_id);
    if (stream.auto_quality) stream.adaptive.sent(stream.last_frame_id, result.message.size(), now, result.final);
    socket.send(std::string_view(reinterpret_cast<const char*>(result.message.data()), result.message.size()),
                uWS::OpCode::BINARY);
    worker_.recycle(std::move(result.message));  // sent: the socket has its own copy
    stream.frames_this_second++;
    stream.render_ms = result.render_ms;
    stream.encode_ms = result.encode_ms;
}

}  // namespace bolyai
