#include "support/scripted_viewer.h"

#include <chrono>

#include <turbojpeg.h>

namespace bolyai::testing {

using nlohmann::json;

glm::vec3 Frame::mean(int x0, int y0, int x1, int y1) const {
    glm::vec3 sum(0);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
            for (int c = 0; c < 3; ++c) sum[c] += rgb[(std::size_t(y) * width + x) * 3 + c];
    return sum / float((x1 - x0) * (y1 - y0));
}

std::optional<Frame> decode_frame(const WsMessage& message) {
    auto header = protocol::decode_frame_header(message.data);
    if (!header) return std::nullopt;
    Frame frame;
    frame.header = header.value();
    auto* jpeg = reinterpret_cast<const unsigned char*>(message.data.data()) + protocol::kFrameHeaderSize;
    unsigned long size = message.data.size() - protocol::kFrameHeaderSize;
    tjhandle decoder = tjInitDecompress();
    int colourspace;
    bool ok = tjDecompressHeader3(decoder, jpeg, size, &frame.width, &frame.height, &frame.subsampling, &colourspace) == 0;
    frame.rgb.resize(std::size_t(frame.width) * frame.height * 3);
    ok = ok && tjDecompress2(decoder, jpeg, size, frame.rgb.data(), frame.width, 0, frame.height, TJPF_RGB, 0) == 0;
    tjDestroy(decoder);
    if (!ok) return std::nullopt;
    return frame;
}

std::optional<Frame> next_frame(WsClient& client, int timeout_ms) {
    auto message = client.receive_kind(2, timeout_ms);
    if (!message || message->opcode != 2) return std::nullopt;
    auto frame = decode_frame(*message);
    if (frame) client.send_text(json{{"type", "ack"}, {"frame", frame->header.frame_id}}.dump());
    return frame;
}

json receive_json(WsClient& client, const std::string& type, int timeout_ms) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < deadline) {
        auto message = client.receive(200);
        if (!client.connected()) return {{"type", "closed"}, {"code", 1006}};
        if (!message) continue;
        if (message->opcode == 8) return {{"type", "closed"}, {"code", message->close_code()}};
        if (message->opcode == 2) {
            if (auto frame = decode_frame(*message)) client.send_text(json{{"type", "ack"}, {"frame", frame->header.frame_id}}.dump());
            continue;
        }
        json parsed = json::parse(message->data);
        if (parsed["type"] == type) return parsed;
    }
    return {{"type", "timeout"}};
}

void greet(WsClient& client, const std::string& room, int width, int height, const std::string& scene) {
    client.send_text(R"({"type": "hello", "protocol": 1, "client": "test"})");
    json join{{"type", "join"}, {"room", room}};
    if (!scene.empty()) join["scene"] = scene;
    client.send_text(join.dump());
    client.send_text(json{{"type", "view"}, {"width", width}, {"height", height}}.dump());
}

std::string upgrade_status(int port, const std::string& headers, const std::string& path) {
    WsClient client(port, path, headers);
    const std::string& answer = client.handshake();
    return answer.substr(answer.find(' ') + 1, 3);
}

}  // namespace bolyai::testing
