#include "messages.h"

#include <limits>

namespace bolyai::live {
namespace {

using nlohmann::json;

const std::vector<std::string> kTypes = {"hello", "join", "view", "input", "shading", "reset", "select_scene", "ack",
                                         "settings", "lock", "place", "welcome", "room", "", "HELLO", "ping"};
const std::vector<std::string> kFields = {"type", "protocol", "client", "room", "scene", "width", "height", "dpr",
                                          "seq", "events", "shading", "frame", "kind", "key", "down", "dx", "dy", "mode",
                                          "name", "locked", "fov_deg", "jpeg_quality", "quality", "position", "yaw_deg",
                                          "pitch_deg"};

json random_event(Rng& rng) {
    switch (rng.between(0, 2)) {
        case 0: return {{"kind", "key"}, {"key", rng.pick(std::vector<std::string>{"w", "a", "s", "d"})}, {"down", rng.chance(0.5)}};
        case 1: return {{"kind", "mouse"}, {"dx", rng.uniform(-10000, 10000)}, {"dy", rng.uniform(-10000, 10000)}};
        default: return {{"kind", "mode"}, {"mode", rng.chance(0.5) ? "walk" : "fly"}};
    }
}

}  // namespace

std::string Rng::bytes(std::size_t length) {
    std::string out(length, '\0');
    for (auto& c : out) c = char(engine_());
    return out;
}

json hello_message() { return {{"type", "hello"}, {"protocol", 1}, {"client", "bolyai-live-fuzz"}}; }

json join_message(Rng& rng, const std::string& room, const MessageContext& context) {
    json join = {{"type", "join"}, {"room", room}};
    if (rng.chance(0.3)) join["scene"] = scene_id(rng, context);
    if (rng.chance(0.3)) join["name"] = rng.chance(0.9) ? "viewer " + std::to_string(rng.between(1, 99)) : std::string(200, 'n');
    if (rng.chance(0.1)) join["locked"] = rng.chance(0.5);
    return join;
}

json view_message(Rng& rng, bool large) {
    json view = {{"type", "view"}};
    if (large) {
        view["width"] = rng.between(1, 16384);
        view["height"] = rng.between(1, 16384);
        view["dpr"] = rng.uniform(0.5, 4);
    } else {
        view["width"] = rng.between(1, 480);
        view["height"] = rng.between(1, 360);
        if (rng.chance(0.3)) view["dpr"] = rng.uniform(0.5, 1.5);
    }
    return view;
}

json input_message(Rng& rng, std::uint32_t seq) {
    json events = json::array();
    for (long long i = rng.between(1, rng.chance(0.9) ? 4 : 64); i > 0; --i) events.push_back(random_event(rng));
    return {{"type", "input"}, {"seq", seq}, {"events", events}};
}

json shading_message(Rng& rng) { return {{"type", "shading"}, {"shading", rng.chance(0.5) ? "lambert" : "phong"}}; }

json reset_message() { return {{"type", "reset"}}; }

json select_message(Rng& rng, const MessageContext& context) {
    return {{"type", "select_scene"}, {"scene", scene_id(rng, context)}};
}

json ack_message(std::uint32_t frame) { return {{"type", "ack"}, {"frame", frame}}; }

json settings_message(Rng& rng) {
    json settings = {{"type", "settings"}};
    if (rng.chance(0.6)) settings["fov_deg"] = rng.uniform(30, 150);
    if (rng.chance(0.6)) settings["jpeg_quality"] = rng.between(10, 100);
    if (rng.chance(0.6)) settings["quality"] = rng.chance(0.5) ? "auto" : "fixed";
    return settings;
}

json lock_message(Rng& rng) { return {{"type", "lock"}, {"locked", rng.chance(0.5)}}; }

// Anywhere in or around the thesis scenes' extents, walls and solids included.
json place_message(Rng& rng) {
    return {{"type", "place"},
            {"position", {rng.uniform(-2000, 2000), rng.uniform(-300, 300), rng.uniform(-2000, 2000)}},
            {"yaw_deg", rng.uniform(-360, 360)},
            {"pitch_deg", rng.uniform(-89.9, 89.9)}};
}

std::string scene_id(Rng& rng, const MessageContext& context) {
    if (!context.scenes.empty() && rng.chance(0.9)) return rng.pick(context.scenes);
    return rng.pick(std::vector<std::string>{"no-such-scene", "../scenes/thesis/1-3d-portal", "1-3d-portal.json",
                                             std::string(64, 'x'), std::string(65, 'y'), "", "scenes"});
}

json any_valid_message(Rng& rng, MessageContext& context) {
    switch (rng.between(0, 10)) {
        case 0: return hello_message();
        case 1: return join_message(rng, context.rooms.empty() ? "lobby" : rng.pick(context.rooms), context);
        case 2: return view_message(rng, false);
        case 3: return input_message(rng, context.next_seq++);
        case 4: return shading_message(rng);
        case 5: return reset_message();
        case 6: return select_message(rng, context);
        case 7: return settings_message(rng);
        case 8: return lock_message(rng);
        case 9: return place_message(rng);
        default: return ack_message(context.last_frame);
    }
}

json random_value(Rng& rng, int depth) {
    switch (rng.between(0, depth > 0 ? 13 : 11)) {
        case 0: return nullptr;
        case 1: return rng.chance(0.5);
        case 2: return rng.between(-3, 3);
        case 3: return std::numeric_limits<std::int64_t>::min();
        case 4: return std::numeric_limits<std::uint64_t>::max();
        case 5: return 4294967296.0;
        case 6: return rng.chance(0.5) ? 1e308 : -1e308;
        case 7: return rng.uniform(-1, 1);
        case 8: return "";
        case 9: return std::string(std::size_t(rng.between(1, 3000)), 'w');
        case 10: return rng.pick(kTypes);
        case 11: return std::numeric_limits<double>::denorm_min();
        case 12: {
            json array = json::array();
            for (long long i = rng.between(0, 5); i > 0; --i) array.push_back(random_value(rng, depth - 1));
            return array;
        }
        default: {
            json object = json::object();
            for (long long i = rng.between(0, 4); i > 0; --i) object[rng.pick(kFields)] = random_value(rng, depth - 1);
            return object;
        }
    }
}

std::string mutate(Rng& rng, const json& message) {
    json mutated = message;
    for (long long n = rng.between(1, 3); n > 0 && mutated.is_object(); --n) {
        switch (rng.between(0, 5)) {
            case 0:  // a field dropped
                if (!mutated.empty()) {
                    auto it = mutated.begin();
                    std::advance(it, rng.between(0, (long long)mutated.size() - 1));
                    mutated.erase(it.key());
                }
                break;
            case 1: mutated[rng.pick(kFields)] = random_value(rng, 2); break;  // added or retyped
            case 2: mutated["type"] = rng.pick(kTypes); break;                   // fields of another type
            case 3:
                // events may have been retyped by an earlier round (case 1): only an event object has fields
                if (mutated.contains("events") && mutated["events"].is_array() && !mutated["events"].empty() &&
                    mutated["events"][0].is_object())
                    mutated["events"][0][rng.pick(kFields)] = random_value(rng, 1);
                break;
            case 4: mutated = random_value(rng, 3); break;  // not the object it should be
            default: mutated["type"] = random_value(rng, 1); break;
        }
    }
    std::string text = mutated.dump();
    for (long long n = rng.chance(0.5) ? rng.between(1, 4) : 0; n > 0 && !text.empty(); --n) {
        std::size_t at = std::size_t(rng.between(0, (long long)text.size() - 1));
        switch (rng.between(0, 6)) {
            case 0: text[at] = char(rng.next()); break;
            case 1: text.insert(at, 1, char(rng.next())); break;
            case 2: text.erase(at, std::size_t(rng.between(1, 8))); break;
            case 3: text.resize(at); break;
            case 4: text.insert(at, rng.pick(std::vector<std::string>{"\\u0000", "\\ud800", "\xc0\x80", "\xff", ",\"type\":\"join\"", "}", "\""})); break;
            case 5: text.insert(at, text.substr(at, std::size_t(rng.between(1, 64)))); break;
            default: text.insert(text.size() - 1, ",\"type\":" + json(rng.pick(kTypes)).dump()); break;  // duplicate key
        }
    }
    return text;
}

std::string deep_nesting(Rng& rng) {
    std::size_t depth = std::size_t(rng.between(100, 32000));
    switch (rng.between(0, 2)) {
        case 0: return std::string(depth, '[') + std::string(rng.chance(0.5) ? depth : 0, ']');
        case 1: {
            std::string text;
            for (std::size_t i = 0; i < depth / 6; ++i) text += "{\"a\":";
            text += "1";
            for (std::size_t i = 0; i < depth / 6; ++i) text += "}";
            return text;
        }
        default: {
            std::string text = "{\"type\":\"input\",\"seq\":1,\"events\":[";
            for (std::size_t i = 0; i < depth / 2; ++i) text += "[";
            return text;
        }
    }
}

std::string junk_text(Rng& rng) {
    switch (rng.between(0, 3)) {
        case 0: return rng.bytes(std::size_t(rng.between(0, 2000)));
        case 1: {
            std::string text(std::size_t(rng.between(0, 500)), ' ');
            for (auto& c : text) c = char(rng.between(32, 126));
            return text;
        }
        case 2: return rng.pick(std::vector<std::string>{"", "null", "[]", "{}", "\"hello\"", "1e999", "{\"type\":null}",
                                                         "{\"type\":\"hello\",\"protocol\":1", "\xef\xbb\xbf{\"type\":\"reset\"}",
                                                         "{\"type\":\"hello\",\"protocol\":1}{\"type\":\"hello\",\"protocol\":1}"});
        default: return random_value(rng, 4).dump();
    }
}

}  // namespace bolyai::live
