// The wire protocol (protocol/README.md): client messages parsed and validated into typed
// values, server messages built, frame headers packed. No sockets here.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include <glm/glm.hpp>

#include "sim/input.h"
#include "util/expected.h"

namespace bolyai::protocol {

constexpr int kVersion = 1;
constexpr std::size_t kFrameHeaderSize = 32;
constexpr std::size_t kMaxMessageBytes = 64 * 1024;
constexpr int kMaxEventsPerInput = 64;
constexpr double kMaxMouseCounts = 10000;
constexpr int kMaxViewDimension = 16384;
constexpr double kMinFovDeg = 30, kMaxFovDeg = 150;
constexpr int kMinJpegQuality = 10, kMaxJpegQuality = 100;

constexpr int kCloseTooLarge = 1009;  // the standard "message too big"
// Close codes beyond the standard ones.
constexpr int kCloseVersionMismatch = 4000;
constexpr int kCloseTooManyBadMessages = 4001;
constexpr int kCloseFlooding = 4002;
constexpr int kCloseFull = 4003;
constexpr int kCloseNotJoined = 4004;  // no room joined within 10 s of opening

struct Hello {
    int protocol;
};
constexpr std::size_t kMaxViewerNameBytes = 64;  // of UTF-8: 16 to 64 characters
struct Join {
    std::string room, scene;  // scene may be empty
    std::string name;         // shown to the room; may be empty
    bool locked = false;      // a room this join creates: only its creator switches scenes
};
// This viewer's body to a pose (the file's coordinates), as a shared link gives it.
struct Place {
    glm::dvec3 position;
    double yaw_deg, pitch_deg;
};
constexpr double kMaxPlaceCoordinate = 1e7;
// The room's creator locks or unlocks it.
struct Lock {
    bool locked;
};
struct View {
    int width, height;
    double dpr;
};
struct Input {
    std::uint32_t seq;
    std::vector<InputEvent> events;  // times are filled in by the receiver
};
struct SetShading {
    bool phong;
};
struct Reset {};
struct SelectScene {
    std::string scene;
};
struct Ack {
    std::uint32_t frame;
};
// How this viewer's frames are made; each message replaces the last (a field left out: its default).
struct StreamSettings {
    std::optional<double> fov_deg;    // vertical; none: the scene's
    std::optional<int> jpeg_quality;  // of frames but the final one; none: the server's
    bool auto_quality = false;        // the server picks scale and quality to fit the link
};

using ClientMessage = std::variant<Hello, Join, View, Input, SetShading, Reset, SelectScene, Ack, StreamSettings, Lock, Place>;

struct ParseError {
    std::string code;     // as in the protocol: not_json, bad_message, too_large
    std::string message;  // for people
};

// Never throws; every rejection says which field and what was expected.
std::variant<ClientMessage, ParseError> parse_client_message(std::string_view text);

// Room names and scene ids: 1-64 characters of A-Z a-z 0-9 _ -, so they can never be paths.
bool is_valid_name(std::string_view name);

nlohmann::json error_message(const std::string& code, const std::string& message);

struct FrameHeader {
    std::uint16_t flags = 0;  // kFlagRefined, kFlagFinal
    std::uint32_t frame_id = 0, last_input_seq = 0;
    std::uint16_t width = 0, height = 0;
    std::uint32_t render_us = 0, encode_us = 0, samples = 0;
};
constexpr std::uint16_t kFlagRefined = 1, kFlagFinal = 2;

std::array<std::uint8_t, kFrameHeaderSize> encode_frame_header(const FrameHeader& header);
// Numbers an encoded frame (header and JPEG) in place: frames are numbered as they are sent.
void set_frame_id(std::vector<std::uint8_t>& frame, std::uint32_t id);
// Rejects short input, a wrong magic and other versions, in the words of protocol/'s test vectors.
Expected<FrameHeader> decode_frame_header(std::string_view bytes);

}  // namespace bolyai::protocol
