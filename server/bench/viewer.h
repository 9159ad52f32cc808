// A headless viewer speaking the real protocol the way the page does (web/src/session.ts,
// connection.ts): it opens /ws?room=NAME, says hello, joins, sends its view, acknowledges every
// frame, and after a lost connection opens a new one with the page's delays (250 ms doubling to
// 5 s) and joins its room again. For the server tests, the benchmarks and `bolyai load`.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/ws_client.h"
#include "net/protocol.h"

namespace bolyai {

class Viewer {
public:
    Viewer(int port, std::string room, int width, int height)
        : port_(port), room_(std::move(room)), width_(width), height_(height) {
        connect();
    }

    // Opens a connection and goes through hello, join and view; true once welcomed.
    bool connect() {
        using nlohmann::json;
        client_ = std::make_unique<WsClient>(port_, "/ws?room=" + room_);
        instance_.clear();
        seq_ = 0;  // a new connection is a new viewer
        if (!client_->connected()) return false;
        client_->send_text(R"({"type": "hello", "protocol": 1, "client": "bolyai-headless"})");
        client_->send_text(json{{"type", "join"}, {"room", room_}}.dump());
        client_->send_text(json{{"type", "view"}, {"width", width_}, {"height", height_}}.dump());
        auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (std::chrono::steady_clock::now() < deadline) {
            auto message = client_->receive(500);
            if (!client_->connected()) return false;
            if (!message || message->opcode != 1) continue;
            json parsed = json::parse(message->data, nullptr, false);
            if (parsed.value("type", "") == "welcome") {
                instance_ = parsed.value("instance", "");
                viewer_id_ = parsed.value("viewer", 0);
                return true;
            }
        }
        return false;
    }

    // After a lost connection: new attempts with growing delays until one is welcomed or the
    // time is up.
    bool reconnect(std::chrono::milliseconds within) {
        auto deadline = std::chrono::steady_clock::now() + within;
        auto delay = std::chrono::milliseconds(250);
        while (std::chrono::steady_clock::now() + delay < deadline) {
            std::this_thread::sleep_for(delay);
            if (connect()) return true;
            delay = std::min(delay * 2, std::chrono::milliseconds(5000));
        }
        return false;
    }

    bool connected() const { return client_->connected() && !instance_.empty(); }
    const std::string& instance() const { return instance_; }
    int viewer_id() const { return viewer_id_; }
    const std::string& room() const { return room_; }

    void input(const nlohmann::json& events) {
        client_->send_text(nlohmann::json{{"type", "input"}, {"seq", ++seq_}, {"events", events}}.dump());
    }
    std::uint32_t seq() const { return seq_; }

    // The next frame's header (acknowledged), or nothing after timeout_ms or when the connection
    // ended (then connected() is false).
    std::optional<protocol::FrameHeader> frame(int timeout_ms) {
        auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
        for (;;) {
            int left = int(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
            if (left <= 0) return std::nullopt;
            auto message = client_->receive(left);
            if (!message) return std::nullopt;
            if (message->opcode == 8) {
                instance_.clear();
                return std::nullopt;
            }
            if (message->opcode != 2) continue;
            auto header = protocol::decode_frame_header(message->data);
            if (!header) continue;
            client_->send_text(nlohmann::json{{"type", "ack"}, {"frame", header->frame_id}}.dump());
            bytes_ += message->data.size();
            return header.value();
        }
    }
    std::size_t bytes() const { return bytes_; }

private:
    int port_;
    std::string room_;
    int width_, height_;
    std::unique_ptr<WsClient> client_;
    std::string instance_;
    int viewer_id_ = 0;
    std::uint32_t seq_ = 0;
    std::size_t bytes_ = 0;
};

}  // namespace bolyai
