// `bolyai serve`: the built client and the WebSocket endpoint on one port (uWebSockets).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bolyai {

struct ServerConfig {
    std::string host = "127.0.0.1";
    int port = 8080;
    std::filesystem::path scenes = "scenes";
    std::filesystem::path web = "web/dist";
    std::string default_scene = "1-3d-portal";
    int max_width = 1920, max_height = 1080;  // stream size limits (device pixels)
    int jpeg_quality = 80;
    int tick_hz = 120;
    // A still view is refined up to this many samples per pixel, and its last frame sent at this
    // quality with full-resolution chroma: what a view converges to is then within 40 dB of the
    // reference renderer's in every thesis and showcase view (README, Accuracy).
    int refine_samples = 64;
    int final_jpeg_quality = 100;
    int max_viewers_per_room = 16, max_rooms = 64, max_viewers = 128;
    double messages_per_second = 200, message_burst = 400;
    // Named in `welcome` and the X-Bolyai-Instance header, so one can tell which instance behind a
    // proxy serves a room; empty: "<hostname>:<port>".
    std::string instance_id;
    std::vector<std::string> allowed_origins;  // empty: the request's own host, and localhost (net/admission.h)
    std::vector<std::string> trusted_proxies;  // addresses whose X-Real-IP / X-Forwarded-For are believed
    // Enough for a household or a small office behind one NAT address; few enough that one
    // address cannot take all of max_viewers.
    int max_connections_per_address = 8;
};

// What the instance calls itself: the configured id, else "<hostname>:<port>" (characters other
// than A-Z a-z 0-9 . _ - : replaced by '-').
std::string instance_id_of(const ServerConfig& config);

// Runs until SIGINT or SIGTERM; returns the process exit code. Prints the URL once listening.
int run_server(const ServerConfig& config);

}  // namespace bolyai
