// Client messages for the live fuzzer: valid ones of every type (as the schema allows them),
// mutations of them (JSON-aware and byte-level), and junk. Everything is drawn from a generator
// the caller seeds, so that one seed gives the same messages every time.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bolyai::live {

class Rng {
public:
    explicit Rng(std::uint64_t seed) : engine_(seed) {}
    std::uint64_t next() { return engine_(); }
    // In [lo, hi], both included.
    long long between(long long lo, long long hi) { return lo + (long long)(engine_() % std::uint64_t(hi - lo + 1)); }
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
    bool chance(double p) { return uniform(0, 1) < p; }
    template <typename T>
    const T& pick(const std::vector<T>& items) { return items[std::size_t(between(0, (long long)items.size() - 1))]; }
    std::string bytes(std::size_t length);

private:
    std::mt19937_64 engine_;
};

// What the generators need to know about the server and the sender.
struct MessageContext {
    std::vector<std::string> scenes;  // catalog ids
    std::vector<std::string> rooms;   // names to join
    std::uint32_t next_seq = 1;       // input seq the sender is at
    std::uint32_t last_frame = 0;     // the newest frame id it received
};

nlohmann::json hello_message();
nlohmann::json join_message(Rng& rng, const std::string& room, const MessageContext& context);
// large: up to far beyond the server's limits (clamped there); else a view a phone might ask.
nlohmann::json view_message(Rng& rng, bool large);
nlohmann::json input_message(Rng& rng, std::uint32_t seq);
nlohmann::json shading_message(Rng& rng);
nlohmann::json reset_message();
nlohmann::json select_message(Rng& rng, const MessageContext& context);
nlohmann::json ack_message(std::uint32_t frame);
nlohmann::json settings_message(Rng& rng);
nlohmann::json lock_message(Rng& rng);
nlohmann::json place_message(Rng& rng);

// A scene id: mostly from the catalog, sometimes one that is not (unknown, a path, too long).
std::string scene_id(Rng& rng, const MessageContext& context);
// Any one of the valid messages above.
nlohmann::json any_valid_message(Rng& rng, MessageContext& context);
// A few mutations of a message: fields dropped, added, retyped, the type swapped, then maybe
// bytes flipped, cut or inserted in its text.
std::string mutate(Rng& rng, const nlohmann::json& message);
// A JSON value of any kind, up to depth levels deep.
nlohmann::json random_value(Rng& rng, int depth);
// Deeply nested arrays and objects, within the 64 KiB limit (a recursive parser's stack).
std::string deep_nesting(Rng& rng);
// Random bytes, random text, or JSON-looking junk.
std::string junk_text(Rng& rng);

}  // namespace bolyai::live
