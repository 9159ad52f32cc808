// A viewer that does everything the protocol asks, the way the page does: hello, join, view,
// an ack for every frame, and a turn of the mouse at a steady rate so that every frame is new
// (a still view converges and then, rightly, gets nothing more). The server owes it frames for
// as long as it stays connected; how long it waited for one is what it measures.
#pragma once

#include <string>
#include <vector>

#include "connection.h"

namespace bolyai::live {

struct ViewerSpec {
    std::string source = "127.0.0.1";  // address to connect from
    std::string room = "lobby";
    int width = 320, height = 240;
    double turns_per_second = 20;
    std::string scene;  // asked for in the join; empty: the room's
};

class WellBehavedViewer {
public:
    WellBehavedViewer(int port, ViewerSpec spec);

    // Reads what came, acknowledges frames, sends a turn when one is due.
    void step(Clock::time_point now);
    Connection& connection() { return connection_; }
    const ViewerSpec& spec() const { return spec_; }

    void select_scene(const std::string& scene);
    // Neither reads nor sends until `until` (a tab in the background, a stalled network); no
    // frame is owed meanwhile.
    void stall_until(Clock::time_point until);
    bool stalled(Clock::time_point now) const { return now < stalled_until_; }
    // A clean close (1000), as when the page is left.
    void leave();

    bool welcomed() const { return welcomed_; }
    // The server closed or dropped it (not we).
    bool lost() const { return connection_.closed() && !left_; }
    int frames() const { return frames_; }
    // Since a frame was last owed and not yet come (0 while stalled or gone).
    double waiting_seconds(Clock::time_point now) const;
    double longest_wait_seconds() const { return longest_wait_; }
    Clock::time_point started_at() const { return started_at_; }
    const std::string& scene() const { return scene_; }             // as the last `room` message said
    int room_messages() const { return room_messages_; }
    const std::vector<std::string>& catalog() const { return catalog_; }  // scene ids, from `scenes`
    const std::vector<std::string>& errors() const { return errors_; }    // codes of `error` messages
    std::string describe() const;  // for failure reports: frames, waits, how it ended

private:
    ViewerSpec spec_;
    Connection connection_;
    bool welcomed_ = false, left_ = false;
    int frames_ = 0, room_messages_ = 0;
    std::uint32_t seq_ = 0;
    Clock::time_point started_at_ = Clock::now(), owed_since_, next_turn_, stalled_until_{};
    double longest_wait_ = 0;
    std::string scene_;
    std::vector<std::string> catalog_, errors_;
};

}  // namespace bolyai::live
