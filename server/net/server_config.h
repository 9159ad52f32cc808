// What `bolyai serve` is told (the serve command's options, app/serve.cpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "stream/frame_policy.h"

namespace bolyai {

struct ServerConfig {
    std::string host = "127.0.0.1";
    int port = 8080;
    std::filesystem::path scenes = "scenes";
    std::filesystem::path web = "web/dist";
    std::string default_scene = "1-3d-portal";
    int max_width = 1920, max_height = 1080;  // stream size limits (device pixels)
    FramePolicy frames;                       // JPEG qualities and refinement
    int tick_hz = 120;
    int max_viewers_per_room = 16, max_rooms = 64, max_viewers = 128;
    double messages_per_second = 200, message_burst = 400;
    // Named in `welcome` and the X-Bolyai-Instance header, so one can tell which instance behind a
    // proxy serves a room; empty: "<hostname>:<port>".
    std::string instance_id;
    std::vector<std::string> allowed_hosts;    // beyond localhost, addresses and the machine's name (net/admission.h)
    std::vector<std::string> allowed_origins;  // empty: the request's own host, and localhost (net/admission.h)
    std::vector<std::string> trusted_proxies;  // addresses whose X-Real-IP / X-Forwarded-For are believed
    // Enough for a household or a small office behind one NAT address; few enough that one
    // address cannot take all of max_viewers.
    int max_connections_per_address = 8;
};

// What the instance calls itself: the configured id, else "<hostname>:<port>" (characters other
// than A-Z a-z 0-9 . _ - : replaced by '-').
std::string instance_id_of(const ServerConfig& config);

// Timers count whole milliseconds: 120 Hz runs as 125 Hz. Movement does not depend on it (each
// tick moves bodies by the time that really passed).
int tick_interval_ms(const ServerConfig& config);

}  // namespace bolyai
