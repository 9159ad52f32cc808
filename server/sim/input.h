// Input events: what a client sends (and what `bolyai simulate` replays from JSON lines).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "space/body.h"
#include "util/expected.h"

namespace bolyai {

struct InputEvent {
    enum class Type { Key, Mouse, Mode, Reset } type = Type::Key;
    double time = 0;  // seconds
    char key = 0;     // Key: one of w a s d
    bool down = false;
    double dx = 0, dy = 0;  // Mouse: pointer-lock counts (right, down)
    MoveMode mode = MoveMode::Walk;
};

// One JSON object per line, in time order, e.g.
//   {"t": 0.5, "type": "key", "key": "w", "down": true}   # w a s d
//   {"t": 1.0, "type": "mouse", "dx": 120, "dy": -30}
//   {"t": 2.0, "type": "mode", "mode": "fly"}
//   {"t": 3.0, "type": "reset"}
// A '#' outside a JSON string starts a comment; blank lines are skipped. Fields other than the
// event type's are refused, with file:line and the field, as scene files refuse theirs.
Expected<std::vector<InputEvent>> read_input_events(const std::filesystem::path& path);
// One line of such a file; where (file:line) starts every complaint.
Expected<InputEvent> parse_input_event(std::string_view line, const std::string& where);

}  // namespace bolyai
