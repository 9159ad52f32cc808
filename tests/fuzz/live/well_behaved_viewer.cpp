#include "well_behaved_viewer.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "net/protocol.h"

namespace bolyai::live {
namespace {

using nlohmann::json;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

WellBehavedViewer::WellBehavedViewer(int port, ViewerSpec spec)
    : spec_(std::move(spec)), connection_(port, spec_.source) {
    connection_.request_upgrade("/ws?room=" + spec_.room);
    connection_.send_text(R"({"type": "hello", "protocol": 1, "client": "bolyai-live-well-behaved"})");
    json join = {{"type", "join"}, {"room", spec_.room}};
    if (!spec_.scene.empty()) join["scene"] = spec_.scene;
    connection_.send_text(join.dump());
    connection_.send_text(json{{"type", "view"}, {"width", spec_.width}, {"height", spec_.height}}.dump());
    owed_since_ = next_turn_ = started_at_;
}

void WellBehavedViewer::step(Clock::time_point now) {
    if (connection_.closed()) return;
    if (stalled(now)) return;
    if (!connection_.reading()) {  // a stall just ended
        connection_.set_reading(true);
        owed_since_ = now;
    }
    for (auto& message : connection_.take_messages()) {
        if (message.opcode == 2) {
            auto header = protocol::decode_frame_header(message.data);
            if (!header) {
                errors_.push_back("frame header: " + header.error());
                continue;
            }
            connection_.send_text(json{{"type", "ack"}, {"frame", header->frame_id}}.dump());
            ++frames_;
            longest_wait_ = std::max(longest_wait_, seconds(now - owed_since_));
            owed_since_ = now;
        } else if (message.opcode == 1) {
            json parsed = json::parse(message.data, nullptr, false);
            std::string type = parsed.is_object() ? parsed.value("type", "") : "";
            if (type == "welcome") welcomed_ = true;
            if (type == "room") {
                scene_ = parsed.value("scene", "");
                ++room_messages_;
            }
            if (type == "error") errors_.push_back(parsed.value("code", "?"));
            if (type == "scenes" && parsed["scenes"].is_array()) {
                catalog_.clear();
                for (const auto& entry : parsed["scenes"])
                    if (entry.is_object()) catalog_.push_back(entry.value("id", ""));
            }
        }
    }
    if (now >= next_turn_) {
        next_turn_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / spec_.turns_per_second));
        connection_.send_text(
            json{{"type", "input"}, {"seq", ++seq_}, {"events", {{{"kind", "mouse"}, {"dx", 3}, {"dy", 0}}}}}.dump());
    }
}

void WellBehavedViewer::select_scene(const std::string& scene) {
    connection_.send_text(json{{"type", "select_scene"}, {"scene", scene}}.dump());
}

void WellBehavedViewer::stall_until(Clock::time_point until) {
    stalled_until_ = until;
    connection_.set_reading(false);
}

void WellBehavedViewer::leave() {
    left_ = true;
    connection_.send_frame(8, std::string("\x03\xe8", 2));  // 1000, normal closure
    connection_.close();
}

double WellBehavedViewer::waiting_seconds(Clock::time_point now) const {
    if (connection_.closed() || stalled(now) || !connection_.reading()) return 0;
    return seconds(now - owed_since_);
}

std::string WellBehavedViewer::describe() const {
    char text[512];
    std::snprintf(text, sizeof text, "viewer from %s in room '%s' at %dx%d: %s, %d frames, longest wait %.1f s%s%s",
                  spec_.source.c_str(), spec_.room.c_str(), spec_.width, spec_.height,
                  !welcomed_ ? "never welcomed" : connection_.closed() ? (left_ ? "left" : "lost its connection") : "connected",
                  frames_, longest_wait_, connection_.close_code() ? (", close code " + std::to_string(connection_.close_code())).c_str() : "",
                  errors_.empty() ? "" : (", errors: " + errors_.back()).c_str());
    return text;
}

}  // namespace bolyai::live
