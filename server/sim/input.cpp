#include "sim/input.h"

#include <fstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "util/json_node.h"

namespace bolyai {
namespace {

// The line up to a '#' outside any JSON string: there a comment starts.
std::string_view without_comment(std::string_view line) {
    bool in_string = false, escaped = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (in_string) {
            if (escaped)
                escaped = false;
            else if (c == '\\')
                escaped = true;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '#') {
            return line.substr(0, i);
        }
    }
    return line;
}

InputEvent read_event(const JsonNode& event) {
    if (!event.raw().is_object()) event.object({});  // reports what it is instead
    InputEvent parsed;
    const std::string type = event["type"].one_of({"key", "mouse", "mode", "reset"});
    if (type == "key") {
        event.object({"t", "type", "key", "down"});
        parsed.type = InputEvent::Type::Key;
        parsed.key = event["key"].one_of({"w", "a", "s", "d"})[0];
        parsed.down = event["down"].boolean();
    } else if (type == "mouse") {
        event.object({"t", "type", "dx", "dy"});
        parsed.type = InputEvent::Type::Mouse;
        parsed.dx = event["dx"].number(), parsed.dy = event["dy"].number();
    } else if (type == "mode") {
        event.object({"t", "type", "mode"});
        parsed.type = InputEvent::Type::Mode;
        parsed.mode = event["mode"].one_of({"walk", "fly"}) == "fly" ? MoveMode::Fly : MoveMode::Walk;
    } else {
        event.object({"t", "type"});
        parsed.type = InputEvent::Type::Reset;
    }
    parsed.time = event["t"].non_negative();
    return parsed;
}

}  // namespace

Expected<InputEvent> parse_input_event(std::string_view line, const std::string& where) {
    const std::string_view text = without_comment(line);
    const nlohmann::json event = nlohmann::json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (event.is_discarded()) return Error{where + ": expected one JSON object (a '#' outside strings starts a comment)"};
    try {
        return read_event(JsonNode(event, where));
    } catch (const JsonError& e) {
        return Error{e.message};
    }
}

Expected<std::vector<InputEvent>> read_input_events(const std::filesystem::path& path) {
    std::ifstream file(path);
    if (!file) return Error{path.string() + ": cannot open the input file"};
    std::vector<InputEvent> events;
    std::string line;
    for (int number = 1; std::getline(file, line); ++number) {
        if (without_comment(line).find_first_not_of(" \t\r") == std::string_view::npos) continue;
        const std::string where = path.string() + ":" + std::to_string(number);
        auto event = parse_input_event(line, where);
        if (!event) return Error{event.error()};
        if (!events.empty() && event->time < events.back().time) return Error{where + ": expected events in time order"};
        events.push_back(event.value());
    }
    return events;
}

}  // namespace bolyai
