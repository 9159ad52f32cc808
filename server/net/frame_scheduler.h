// When a viewer gets its next frame, and what it is. A frame is due when the view has changed or
// is still refining (stream/frame_policy.h); it starts when no job of the viewer's own is under
// way, fewer than two of its frames are unacknowledged, and its socket is not backed up, so that
// a slow viewer gets fewer frames, never a growing queue. Jobs go to the frame worker, which
// shares render time fairly among viewers; what comes back is numbered and sent.
#pragma once

#include <functional>

#include "net/frame_worker.h"
#include "net/room_registry.h"
#include "net/viewer_connection.h"

namespace bolyai {

class FrameScheduler {
public:
    // A viewer allowed this many unacknowledged frames: enough to keep the pipe full, few enough
    // that a slow viewer's queue cannot grow.
    static constexpr int kMaxFramesInFlight = 2;
    // A socket holding more unsent bytes than this is not sent another frame yet.
    static constexpr unsigned kMaxBufferedBytes = 1 << 20;

    // finished is called on a worker thread with each frame done (to be handed to deliver on the
    // network thread).
    FrameScheduler(FramePolicy policy, std::function<void(FrameResult)> finished);

    // Starts the viewer's next frame if one is due and may start.
    void schedule(ViewerSocket& socket, const LiveRoom& room);
    // A frame of this viewer is done: sent if it was encoded (at `now`, seconds, for auto
    // quality's measure of the link); the viewer may have its next.
    void deliver(ViewerSocket& socket, FrameResult result, double now);
    // The viewer is gone.
    void forget(int viewer) { worker_.forget(viewer); }

    const FramePolicy& policy() const { return policy_; }

private:
    FrameJob job_for(ViewerConnection& viewer, const LiveRoom& room, FrameStep step, bool fresh);

    FramePolicy policy_;
    FrameWorker worker_;
};

}  // namespace bolyai
