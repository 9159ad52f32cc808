// Everything the server keeps of one viewer, in its socket's own data (uWebSockets' per-socket
// user data), so that it lives and dies with the connection: who it is, where it is, what it
// sees, how its frames flow, how it behaves.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <App.h>
#include <glm/glm.hpp>

#include "net/message_rate.h"
#include "stream/adaptive_quality.h"

namespace bolyai {

// The viewer's stream of frames. A view's version counts its changes; a frame shows one version.
struct ViewStream {
    int width = 0, height = 0;  // 0 until the viewer sends its view
    // Of the image being refined: in auto quality, the view's size times the scale of its fresh frame.
    int image_width = 0, image_height = 0;
    bool phong = true;
    std::optional<double> fov_deg;    // the viewer's own (`settings`); none: the scene's
    std::optional<int> jpeg_quality;  // none: the server's
    bool auto_quality = false;
    AdaptiveQuality adaptive;
    std::uint64_t version = 1, shown_version = 0;  // shown: of the last image rendered
    int samples = 0;                                // accumulated in that image
    bool job_pending = false;
    std::shared_ptr<std::atomic<bool>> abandon_refinement;  // of the pending job, if a refinement step
    std::shared_ptr<std::vector<glm::vec3>> sums = std::make_shared<std::vector<glm::vec3>>();
    std::uint32_t last_frame_id = 0, last_acked_id = 0;
    // In the last second, for `stats`.
    int frames_this_second = 0;
    double render_ms = 0, encode_ms = 0;

    // The view changed: the next frame is fresh, and a refinement under way is wasted work it
    // would wait behind.
    void changed() {
        ++version;
        if (abandon_refinement) abandon_refinement->store(true);
    }
    int frames_in_flight() const { return int(last_frame_id - last_acked_id); }
    // Whether an ack of this frame lets another frame go.
    bool released_by(std::uint32_t acked) const { return acked > last_acked_id && acked <= last_frame_id; }
};

struct ViewerConnection {
    using Clock = std::chrono::steady_clock;

    int id = 0;              // 0 until open
    std::string address;     // the client's, for the per-address limit
    std::string url_room;    // from /ws?room=NAME: the only room this connection may join
    Clock::time_point opened = Clock::now();
    bool greeted = false;
    std::string room;  // empty until joined
    std::string name;  // as the viewer asked to be shown (`join`); may be empty
    ViewStream stream;
    MessageRate rate;
    int bad_messages = 0;
};

using ViewerSocket = uWS::WebSocket<false, true, ViewerConnection>;

}  // namespace bolyai
