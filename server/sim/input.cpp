#include "sim/input.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

namespace bolyai {
namespace {

Expected<double> finite_number(const nlohmann::json& event, const char* key) {
    if (!event.contains(key) || !event[key].is_number())
        return Error{std::string("expected a number in '") + key + "'"};
    double value = event[key].get<double>();
    if (!std::isfinite(value)) return Error{std::string("expected a finite number in '") + key + "'"};
    return value;
}

}  // namespace

Expected<InputEvent> parse_input_event(const std::string& json_text) {
    nlohmann::json event = nlohmann::json::parse(json_text, nullptr, /*allow_exceptions=*/false);
    if (event.is_discarded() || !event.is_object()) return Error{"expected a JSON object"};
    InputEvent parsed;
    auto time = finite_number(event, "t");
    if (!time) return Error{time.error()};
    if (time.value() < 0) return Error{"expected a time 't' of at least 0"};
    parsed.time = time.value();
    if (!event.contains("type") || !event["type"].is_string()) return Error{"expected a string 'type'"};
    std::string type = event["type"];
    if (type == "key") {
        parsed.type = InputEvent::Type::Key;
        if (!event.contains("key") || !event["key"].is_string()) return Error{"expected a string 'key'"};
        std::string key = event["key"];
        if (key != "w" && key != "a" && key != "s" && key != "d") return Error{"expected 'key' to be one of w, a, s, d"};
        parsed.key = key[0];
        if (!event.contains("down") || !event["down"].is_boolean()) return Error{"expected true or false in 'down'"};
        parsed.down = event["down"];
    } else if (type == "mouse") {
        parsed.type = InputEvent::Type::Mouse;
        auto dx = finite_number(event, "dx"), dy = finite_number(event, "dy");
        if (!dx) return Error{dx.error()};
        if (!dy) return Error{dy.error()};
        parsed.dx = dx.value(), parsed.dy = dy.value();
    } else if (type == "mode") {
        parsed.type = InputEvent::Type::Mode;
        std::string mode = event.value("mode", "");
        if (mode != "walk" && mode != "fly") return Error{"expected 'mode' to be walk or fly"};
        parsed.mode = mode == "fly" ? MoveMode::Fly : MoveMode::Walk;
    } else if (type == "reset") {
        parsed.type = InputEvent::Type::Reset;
    } else {
        return Error{"unknown type '" + type + "'; expected key, mouse, mode or reset"};
    }
    return parsed;
}

Expected<std::vector<InputEvent>> read_input_events(const std::filesystem::path& path) {
    std::ifstream file(path);
    if (!file) return Error{path.string() + ": cannot open the input file"};
    std::vector<InputEvent> events;
    std::string line;
    for (int number = 1; std::getline(file, line); ++number) {
        auto start = line.find_first_not_of(" \t\r");
        if (start == std::string::npos || line[start] == '#') continue;
        auto event = parse_input_event(line);
        if (!event) return Error{path.string() + ":" + std::to_string(number) + ": " + event.error()};
        if (!events.empty() && event->time < events.back().time)
            return Error{path.string() + ":" + std::to_string(number) + ": expected events in time order"};
        events.push_back(event.value());
    }
    return events;
}

}  // namespace bolyai
