#include "net/protocol.h"

#include <cmath>
#include <cctype>
#include <cstring>

namespace bolyai::protocol {
namespace {

using nlohmann::json;

// Validation failures inside the parser; parse_client_message turns them into ParseError.
struct Invalid {
    std::string message;
};

class Fields {
public:
    Fields(const json& object, std::string type) : object_(object), type_(std::move(type)) {}

    void only(std::initializer_list<const char*> allowed) const {
        for (const auto& item : object_.items()) {
            bool known = false;
            for (const char* key : allowed) known = known || item.key() == key;
            if (!known) fail("unknown field '" + item.key() + "'");
        }
    }
    [[noreturn]] void fail(const std::string& what) const { throw Invalid{type_ + ": " + what}; }

    long long integer(const char* key, long long min, long long max) const {
        const json* value = find(key);
        if (!value || !value->is_number_integer()) fail(std::string("expected an integer '") + key + "'");
        bool in_range = value->is_number_unsigned() ? value->get<std::uint64_t>() <= std::uint64_t(max)
                                                    : value->get<long long>() >= min && value->get<long long>() <= max;
        long long x = in_range ? value->get<long long>() : 0;
        if (!in_range || x < min)
            fail(std::string("expected '") + key + "' from " + std::to_string(min) + " to " + std::to_string(max));
        return x;
    }
    double number(const char* key, double min, double max) const {
        const json* value = find(key);
        if (!value || !value->is_number()) fail(std::string("expected a number '") + key + "'");
        double x = value->get<double>();
        if (!std::isfinite(x) || x < min || x > max)
            fail(std::string("expected '") + key + "' from " + std::to_string(min) + " to " + std::to_string(max));
        return x;
    }
    std::string string(const char* key) const {
        const json* value = find(key);
        if (!value || !value->is_string()) fail(std::string("expected a string '") + key + "'");
        return value->get<std::string>();
    }
    std::string name(const char* key) const {
        std::string value = string(key);
        if (!is_valid_name(value)) fail(std::string("expected '") + key + "' of 1-64 letters, digits, '_' or '-'");
        return value;
    }
    // What people call themselves: 1 to kMaxViewerNameBytes of UTF-8, no control characters.
    std::string viewer_name(const char* key) const {
        std::string value = string(key);
        bool printable = !value.empty() && value.size() <= kMaxViewerNameBytes;
        for (unsigned char c : value) printable = printable && c >= 0x20 && c != 0x7f;
        if (!printable)
            fail(std::string("expected '") + key + "' of 1 to " + std::to_string(kMaxViewerNameBytes) +
                 " bytes of UTF-8 without control characters");
        return value;
    }
    bool boolean(const char* key) const {
        const json* value = find(key);
        if (!value || !value->is_boolean()) fail(std::string("expected true or false in '") + key + "'");
        return value->get<bool>();
    }
    bool has(const char* key) const { return object_.contains(key); }
    const json& at(const char* key) const { return object_.at(key); }

private:
    const json* find(const char* key) const {
        auto it = object_.find(key);
        return it == object_.end() ? nullptr : &*it;
    }
    const json& object_;
    std::string type_;
};

InputEvent parse_event(const json& event, std::size_t index) {
    std::string where = "input event " + std::to_string(index);
    if (!event.is_object()) throw Invalid{where + ": expected an object"};
    Fields f(event, where);
    std::string kind = f.string("kind");
    InputEvent parsed;
    if (kind == "key") {
        f.only({"kind", "key", "down"});
        std::string key = f.string("key");
        if (key != "w" && key != "a" && key != "s" && key != "d") f.fail("expected 'key' to be one of w, a, s, d");
        parsed.type = InputEvent::Type::Key;
        parsed.key = key[0];
        parsed.down = f.boolean("down");
    } else if (kind == "mouse") {
        f.only({"kind", "dx", "dy"});
        parsed.type = InputEvent::Type::Mouse;
        parsed.dx = f.number("dx", -kMaxMouseCounts, kMaxMouseCounts);
        parsed.dy = f.number("dy", -kMaxMouseCounts, kMaxMouseCounts);
    } else if (kind == "mode") {
        f.only({"kind", "mode"});
        std::string mode = f.string("mode");
        if (mode != "walk" && mode != "fly") f.fail("expected 'mode' to be walk or fly");
        parsed.type = InputEvent::Type::Mode;
        parsed.mode = mode == "fly" ? MoveMode::Fly : MoveMode::Walk;
    } else {
        f.fail("unknown kind '" + kind + "'; expected key, mouse or mode");
    }
    return parsed;
}

ClientMessage parse_object(const json& message) {
    if (!message.contains("type") || !message["type"].is_string()) throw Invalid{"expected a string field 'type'"};
    std::string type = message["type"];
    Fields f(message, type);
    if (type == "hello") {
        f.only({"type", "protocol", "client"});
        if (f.has("client")) f.string("client");
        return Hello{int(f.integer("protocol", 0, 1 << 30))};
    }
    if (type == "join") {
        f.only({"type", "room", "scene", "name", "locked"});
        Join join{f.name("room"), f.has("scene") ? f.name("scene") : std::string(), "", false};
        if (f.has("name")) join.name = f.viewer_name("name");
        if (f.has("locked")) join.locked = f.boolean("locked");
        return join;
    }
    if (type == "place") {
        f.only({"type", "position", "yaw_deg", "pitch_deg"});
        if (!f.has("position") || !f.at("position").is_array() || f.at("position").size() != 3)
            f.fail("expected 'position', an array of 3 numbers");
        Place place{{}, f.number("yaw_deg", -360, 360), f.number("pitch_deg", -89.9, 89.9)};
        for (int i = 0; i < 3; ++i) {
            const json& x = f.at("position")[i];
            if (!x.is_number() || !std::isfinite(x.get<double>()) || std::abs(x.get<double>()) > kMaxPlaceCoordinate)
                f.fail("expected 'position' of numbers within +-" + std::to_string(int(kMaxPlaceCoordinate)));
            place.position[i] = x.get<double>();
        }
        return place;
    }
    if (type == "lock") {
        f.only({"type", "locked"});
        return Lock{f.boolean("locked")};
    }
    if (type == "view") {
        f.only({"type", "width", "height", "dpr"});
        return View{int(f.integer("width", 1, kMaxViewDimension)), int(f.integer("height", 1, kMaxViewDimension)),
                    f.has("dpr") ? f.number("dpr", 0.5, 4) : 1.0};
    }
    if (type == "input") {
        f.only({"type", "seq", "events"});
        Input input{std::uint32_t(f.integer("seq", 0, 0xffffffffLL)), {}};
        if (!f.has("events") || !f.at("events").is_array()) f.fail("expected an array 'events'");
        const json& events = f.at("events");
        if (events.empty() || events.size() > std::size_t(kMaxEventsPerInput))
            f.fail("expected 1 to " + std::to_string(kMaxEventsPerInput) + " events");
        for (std::size_t i = 0; i < events.size(); ++i) input.events.push_back(parse_event(events[i], i));
        return input;
    }
    if (type == "shading") {
        f.only({"type", "shading"});
        std::string shading = f.string("shading");
        if (shading != "lambert" && shading != "phong") f.fail("expected 'shading' to be lambert or phong");
        return SetShading{shading == "phong"};
    }
    if (type == "reset") {
        f.only({"type"});
        return Reset{};
    }
    if (type == "select_scene") {
        f.only({"type", "scene"});
        return SelectScene{f.name("scene")};
    }
    if (type == "ack") {
        f.only({"type", "frame"});
        return Ack{std::uint32_t(f.integer("frame", 0, 0xffffffffLL))};
    }
    if (type == "settings") {
        f.only({"type", "fov_deg", "jpeg_quality", "quality"});
        StreamSettings settings;
        if (f.has("fov_deg")) settings.fov_deg = f.number("fov_deg", kMinFovDeg, kMaxFovDeg);
        if (f.has("jpeg_quality")) settings.jpeg_quality = int(f.integer("jpeg_quality", kMinJpegQuality, kMaxJpegQuality));
        if (f.has("quality")) {
            std::string quality = f.string("quality");
            if (quality != "fixed" && quality != "auto") f.fail("expected 'quality' to be fixed or auto");
            settings.auto_quality = quality == "auto";
        }
        return settings;
    }
    throw Invalid{"unknown type '" + type.substr(0, 40) + "'"};
}

void put16(std::uint8_t* at, std::uint16_t v) {
    at[0] = std::uint8_t(v), at[1] = std::uint8_t(v >> 8);
}
void put32(std::uint8_t* at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) at[i] = std::uint8_t(v >> (8 * i));
}
std::uint16_t get16(const std::uint8_t* at) { return std::uint16_t(at[0] | (at[1] << 8)); }
std::uint32_t get32(const std::uint8_t* at) {
    return std::uint32_t(at[0]) | (std::uint32_t(at[1]) << 8) | (std::uint32_t(at[2]) << 16) | (std::uint32_t(at[3]) << 24);
}
constexpr std::uint8_t kMagic[4] = {'B', 'L', 'Y', 'F'};

}  // namespace

bool is_valid_name(std::string_view name) {
    if (name.empty() || name.size() > 64) return false;
    for (char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
    return true;
}

std::variant<ClientMessage, ParseError> parse_client_message(std::string_view text) {
    if (text.size() > kMaxMessageBytes) return ParseError{"too_large", "message larger than 64 KiB"};
    json message = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (message.is_discarded()) return ParseError{"not_json", "the message is not valid JSON"};
    if (!message.is_object()) return ParseError{"bad_message", "expected a JSON object"};
    try {
        return parse_object(message);
    } catch (const Invalid& invalid) {
        return ParseError{"bad_message", invalid.message};
    } catch (const json::exception& e) {
        return ParseError{"bad_message", e.what()};
    }
}

nlohmann::json error_message(const std::string& code, const std::string& message) {
    return {{"type", "error"}, {"code", code}, {"message", message}};
}

std::array<std::uint8_t, kFrameHeaderSize> encode_frame_header(const FrameHeader& h) {
    std::array<std::uint8_t, kFrameHeaderSize> bytes{};
    std::memcpy(bytes.data(), kMagic, 4);
    put16(&bytes[4], kVersion);
    put16(&bytes[6], h.flags);
    put32(&bytes[8], h.frame_id);
    put32(&bytes[12], h.last_input_seq);
    put16(&bytes[16], h.width);
    put16(&bytes[18], h.height);
    put32(&bytes[20], h.render_us);
    put32(&bytes[24], h.encode_us);
    put32(&bytes[28], h.samples);
    return bytes;
}

void set_frame_id(std::vector<std::uint8_t>& frame, std::uint32_t id) { put32(&frame[8], id); }

Expected<FrameHeader> decode_frame_header(std::string_view bytes) {
    if (bytes.size() < kFrameHeaderSize) return Error{"too short"};
    auto* b = reinterpret_cast<const std::uint8_t*>(bytes.data());
    if (std::memcmp(b, kMagic, 4) != 0) return Error{"bad magic"};
    if (get16(b + 4) != kVersion) return Error{"unsupported version"};
    FrameHeader h;
    h.flags = get16(b + 6);
    h.frame_id = get32(b + 8);
    h.last_input_seq = get32(b + 12);
    h.width = get16(b + 16);
    h.height = get16(b + 18);
    h.render_us = get32(b + 20);
    h.encode_us = get32(b + 24);
    h.samples = get32(b + 28);
    return h;
}

}  // namespace bolyai::protocol
