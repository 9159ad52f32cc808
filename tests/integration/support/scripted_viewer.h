// What the tests do as a viewer over a WebSocket: greet, read frames (decoded and acknowledged,
// as the page does once one is drawn), wait for a message of a given type.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "bench/ws_client.h"
#include "net/protocol.h"

namespace bolyai::testing {

struct Frame {
    protocol::FrameHeader header;
    int width = 0, height = 0;
    int subsampling = -1;  // TurboJPEG's TJSAMP_*
    std::vector<std::uint8_t> rgb;
    // Mean colour of the pixels [x0, x1) x [y0, y1).
    glm::vec3 mean(int x0, int y0, int x1, int y1) const;
};

std::optional<Frame> decode_frame(const WsMessage& message);

// Waits for the next frame and acknowledges it, as the browser does once it is drawn.
std::optional<Frame> next_frame(WsClient& client, int timeout_ms = 5000);

// The next text message of the given type ({"type": "closed", "code": N} if the server closed,
// {"type": "timeout"} if none came); frames on the way are acknowledged.
nlohmann::json receive_json(WsClient& client, const std::string& type, int timeout_ms = 5000);

// Hello, join (a new room starting with `scene`, or the default scene) and view.
void greet(WsClient& client, const std::string& room, int width = 160, int height = 120, const std::string& scene = "");

// The answer to a WebSocket upgrade: "101" when it opened, else the HTTP status it was refused with.
std::string upgrade_status(int port, const std::string& headers, const std::string& path = "/ws");

}  // namespace bolyai::testing
