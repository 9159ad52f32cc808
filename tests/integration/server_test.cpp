// `bolyai serve` as a separate process, driven over real sockets: static files, the protocol,
// frames, rooms with avatars, bad input, slow viewers.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <turbojpeg.h>

#include "bench/http_client.h"
#include "support/scripted_viewer.h"
#include "support/test_server.h"

namespace bolyai::testing {
namespace {

using nlohmann::json;

TEST(Server, ServesTheClientAndNothingElse) {
    TestServer server;
    std::string index = http_get(server.port(), "/");
    EXPECT_NE(index.find("200 OK"), std::string::npos) << index;
    EXPECT_NE(index.find("Bolyai test client"), std::string::npos);
    EXPECT_NE(http_get(server.port(), "/assets/app.js").find("text/javascript"), std::string::npos);
    std::string secret = server.secret_name();
    for (const std::string& path : std::vector<std::string>{
             "/../" + secret, "/assets/../../" + secret, "/%2e%2e/" + secret, "/%252e%252e/" + secret,
             "/assets/%2e%2e%2f%2e%2e%2f" + secret, "/..%5c" + secret, "/nothing.html",
             // doubled and mixed: "....//" is no parent, ".%2e" is one, "%25" escapes are refused
             "/....//....//" + secret, "/assets/....//....//" + secret, "/.%2e/" + secret, "/%2e./" + secret,
             "/assets/..%2f..%2f" + secret, "/%252e%252e%252f" + secret, "/assets/%2e%2e%5c%2e%2e%5c" + secret,
             "//" + secret, "/assets/./../../" + secret}) {
        std::string response = http_get(server.port(), path);
        EXPECT_NE(response.find("404"), std::string::npos) << path << ": " << response.substr(0, 60);
        EXPECT_EQ(response.find("secret"), std::string::npos) << path;
    }
}

TEST(Server, HelloWelcomeScenesAndVersionMismatch) {
    TestServer server;
    WsClient client(server.port());
    ASSERT_TRUE(client.connected());
    client.send_text(R"({"type": "join", "room": "early"})");
    EXPECT_EQ(receive_json(client, "error")["code"], "not_ready");
    client.send_text(R"({"type": "hello", "protocol": 1})");
    json welcome = receive_json(client, "welcome");
    EXPECT_EQ(welcome["protocol"], 1);
    json scenes = receive_json(client, "scenes");
    ASSERT_GE(scenes["scenes"].size(), 11u);
    EXPECT_EQ(scenes["scenes"][2]["id"], "3-infinite-tunnel");
    EXPECT_EQ(scenes["scenes"][2]["key"], 3);
    // Every scene of ours says what it is and what to try (the page's start card).
    for (const auto& entry : scenes["scenes"]) {
        EXPECT_FALSE(entry["description"].get<std::string>().empty()) << entry.dump();
        EXPECT_FALSE(entry["hint"].get<std::string>().empty()) << entry.dump();
    }

    WsClient old(server.port());
    old.send_text(R"({"type": "hello", "protocol": 99})");
    EXPECT_EQ(receive_json(old, "error")["code"], "version_mismatch");
    auto closed = old.receive_kind(8, 3000);
    ASSERT_TRUE(closed);
    EXPECT_EQ(closed->close_code(), protocol::kCloseVersionMismatch);
}

TEST(Server, StreamsFramesRefinesAStillViewThenStops) {
    TestServer server({"--refine-samples", "8"});
    WsClient client(server.port());
    greet(client, "still");
    auto first = next_frame(client);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->width, 160);
    EXPECT_EQ(first->height, 120);
    EXPECT_EQ(first->header.samples, 1u);
    // Still: refinements 2, 4, 8 samples, the last one final, then silence.
    EXPECT_EQ(first->subsampling, TJSAMP_420);
    std::vector<std::uint32_t> samples;
    for (int i = 0; i < 3; ++i) {
        auto frame = next_frame(client);
        ASSERT_TRUE(frame) << "refinement " << i;
        EXPECT_TRUE(frame->header.flags & protocol::kFlagRefined);
        // Only the final frame, which stays on the screen, is sent with full-resolution chroma.
        EXPECT_EQ(frame->subsampling, i == 2 ? TJSAMP_444 : TJSAMP_420) << "refinement " << i;
        samples.push_back(frame->header.samples);
    }
    EXPECT_EQ(samples, (std::vector<std::uint32_t>{2, 4, 8}));
    EXPECT_FALSE(next_frame(client, 1500)) << "a converged still view must send nothing";
}

TEST(Server, HoldingWMovesTheBodyAndTheFramesSayWhichInputTheyShow) {
    TestServer server;
    WsClient client(server.port());
    // Scene 2 has 400 units of open floor ahead of its start (yaw 0, looking down -z).
    greet(client, "walk", 160, 120, "2-simple-portal");
    // A new room shows the default scene until the one it asked for has loaded.
    json room = json::object();
    for (int i = 0; i < 30 && room.value("scene", "") != "2-simple-portal"; ++i) room = receive_json(client, "room", 2000);
    ASSERT_EQ(room["scene"], "2-simple-portal");
    ASSERT_TRUE(next_frame(client));
    json before = receive_json(client, "stats", 3000);
    client.send_text(R"({"type": "input", "seq": 5, "events": [{"kind": "key", "key": "w", "down": true}]})");
    std::optional<Frame> moving;
    for (int i = 0; i < 50 && !(moving && moving->header.last_input_seq == 5); ++i) moving = next_frame(client, 1000);
    ASSERT_TRUE(moving);
    EXPECT_EQ(moving->header.last_input_seq, 5u);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    client.send_text(R"({"type": "input", "seq": 6, "events": [{"kind": "key", "key": "w", "down": false}]})");
    json after;
    for (int i = 0; i < 4; ++i) after = receive_json(client, "stats", 3000);
    ASSERT_EQ(after["type"], "stats");
    EXPECT_LT(after["position"][2].get<double>(), before["position"][2].get<double>() - 50) << after.dump();
}

TEST(Server, TwoViewersSeeEachOthersAvatar) {
    TestServer server;
    WsClient a(server.port()), b(server.port());
    // The infinite tunnel goes on behind its start, so B has room to back away.
    greet(a, "pair", 160, 120, "3-infinite-tunnel");
    greet(b, "pair", 160, 120, "3-infinite-tunnel");
    // The two connections race, and the scene loads: wait for the room state that lists both in it.
    json room = json::object();
    for (int i = 0; i < 30 && (room.value("viewers", json::array()).size() != 2 || room.value("scene", "") != "3-infinite-tunnel");
         ++i)
        room = receive_json(b, "room", 2000);
    EXPECT_EQ(room["viewers"].size(), 2u);
    ASSERT_EQ(room["scene"], "3-infinite-tunnel");
    // B backs away 200 units; A turns round to face it (1800 counts of 0.1 degree).
    b.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "key", "key": "s", "down": true}]})");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    b.send_text(R"({"type": "input", "seq": 2, "events": [{"kind": "key", "key": "s", "down": false}]})");
    a.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "mouse", "dx": -1800, "dy": 0}]})");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    // Drain to a frame that shows the settled state.
    std::optional<Frame> with_b;
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < until)
        if (auto frame = next_frame(a, 300)) with_b = frame;
    ASSERT_TRUE(with_b);
    b.send_text(R"({"type": "join", "room": "elsewhere"})");  // B leaves the room
    std::optional<Frame> without_b;
    until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (std::chrono::steady_clock::now() < until)
        if (auto frame = next_frame(a, 300)) without_b = frame;
    ASSERT_TRUE(without_b);
    // The avatar is 200 units ahead, 20 in radius: a disc of some 8 pixels round the centre.
    glm::vec3 centre_with = with_b->mean(76, 56, 84, 64), centre_without = without_b->mean(76, 56, 84, 64);
    glm::vec3 corner_with = with_b->mean(0, 0, 20, 20), corner_without = without_b->mean(0, 0, 20, 20);
    EXPECT_GT(glm::length(centre_with - centre_without), 40) << "no avatar where B stands";
    EXPECT_LT(glm::length(corner_with - corner_without), 10) << "the rest of the picture should not change";
}

TEST(Server, BadInputGetsErrorsAndDoesNotDisturbOthers) {
    TestServer server;
    WsClient good(server.port());
    greet(good, "shared");
    ASSERT_TRUE(next_frame(good));
    WsClient bad(server.port());
    bad.send_text(R"({"type": "hello", "protocol": 1})");
    bad.send_text(R"({"type": "join", "room": "shared"})");
    const std::pair<std::string, std::string> cases[] = {
        {"{not json", "not_json"},
        {R"({"type": "teleport"})", "bad_message"},
        {R"({"type": "view", "width": 99999999, "height": 1})", "bad_message"},
        {R"({"type": "input", "seq": 1, "events": [{"kind": "key", "key": "w", "down": "yes"}]})", "bad_message"},
        {R"({"type": "select_scene", "scene": "../../etc/passwd"})", "bad_message"},
        // Scenes only by catalog id: never a path, not even to a scene that exists.
        {R"({"type": "select_scene", "scene": "thesis/1-3d-portal"})", "bad_message"},
        {R"({"type": "select_scene", "scene": "1-3d-portal.json"})", "bad_message"},
        {R"({"type": "join", "room": "shared", "scene": "../scenes/thesis/3-infinite-tunnel"})", "bad_message"},
        {R"({"type": "join", "room": "shared", "scene": "/etc/passwd"})", "bad_message"},
        {R"({"type": "select_scene", "scene": "no-such-scene"})", "unknown_scene"},
    };
    for (const auto& [text, code] : cases) {
        bad.send_text(text);
        EXPECT_EQ(receive_json(bad, "error")["code"], code) << text;
    }
    bad.send_binary("\x01\x02\x03");
    EXPECT_EQ(receive_json(bad, "error")["code"], "bad_message");
    // The good viewer is still served, its room still shows its scene.
    good.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "mouse", "dx": 50, "dy": 0}]})");
    EXPECT_TRUE(next_frame(good));
    EXPECT_TRUE(server.alive());
    // An oversized message closes only the sender (1009 from the WebSocket layer).
    bad.send_text(std::string(100 * 1024, ' '));
    auto closed = bad.receive_kind(8, 3000);
    ASSERT_TRUE(closed);
    EXPECT_EQ(closed->close_code(), 1009);
    good.send_text(R"({"type": "input", "seq": 2, "events": [{"kind": "mouse", "dx": -50, "dy": 0}]})");
    EXPECT_TRUE(next_frame(good));
}

TEST(Server, AFullRoomTurnsNewcomersAway) {
    TestServer server({"--max-viewers-per-room", "1"});
    WsClient first(server.port()), second(server.port());
    greet(first, "small");
    ASSERT_EQ(receive_json(first, "room")["viewers"].size(), 1u);
    greet(second, "small");
    EXPECT_EQ(receive_json(second, "error")["code"], "room_full");
    auto closed = second.receive_kind(8, 3000);
    ASSERT_TRUE(closed);
    EXPECT_EQ(closed->close_code(), protocol::kCloseFull);
    EXPECT_TRUE(next_frame(first)) << "the viewer inside carries on";
}

TEST(Server, FloodingAndRepeatedBadMessagesClose) {
    TestServer server;
    WsClient flood(server.port());
    flood.send_text(R"({"type": "hello", "protocol": 1})");
    auto start = std::chrono::steady_clock::now();
    std::optional<WsMessage> closed;
    while (!closed && std::chrono::steady_clock::now() - start < std::chrono::seconds(6)) {
        for (int i = 0; i < 200; ++i) flood.send_text(R"({"type": "shading", "shading": "phong"})");
        while (auto message = flood.receive(1))
            if (message->opcode == 8) closed = message;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_TRUE(closed);
    EXPECT_EQ(closed->close_code(), protocol::kCloseFlooding);

    WsClient noisy(server.port());
    noisy.send_text(R"({"type": "hello", "protocol": 1})");
    for (int i = 0; i < 25; ++i) noisy.send_text(R"({"type": "nonsense"})");
    auto ended = noisy.receive_kind(8, 3000);
    ASSERT_TRUE(ended);
    EXPECT_EQ(ended->close_code(), protocol::kCloseTooManyBadMessages);
}

TEST(Server, AViewerThatStopsReadingDoesNotStopTheOthers) {
    TestServer server;
    WsClient stalled(server.port());
    greet(stalled, "busy", 320, 240);  // never reads, never acknowledges
    stalled.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "key", "key": "d", "down": true}]})");
    WsClient good(server.port());
    greet(good, "busy");
    good.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "key", "key": "w", "down": true}]})");
    long memory_start = 0;
    int frames = 0;
    auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(3)) {
        if (next_frame(good, 1000)) ++frames;
        if (memory_start == 0 && frames == 5) memory_start = server.resident_kib();
    }
    EXPECT_GT(frames, 20) << "the good viewer should keep getting frames (moving, 160x120)";
    long memory_end = server.resident_kib();
    EXPECT_LT(memory_end - memory_start, 20 * 1024) << "server memory grew by " << (memory_end - memory_start) << " KiB";
}

// ---- deployment: addresses, origins, limits, instances ----

// Addresses the server listens on at `port`, from /proc/net/tcp and tcp6 ("127.0.0.1", "0.0.0.0", ...).
std::set<std::string> listening_addresses(int port) {
    std::set<std::string> found;
    for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
        std::ifstream file(table);
        std::string line;
        std::getline(file, line);  // the column titles
        while (std::getline(file, line)) {
            std::istringstream fields(line);
            std::string slot, local, remote, state;
            fields >> slot >> local >> remote >> state;
            auto colon = local.find(':');
            if (state != "0A" || std::stoi(local.substr(colon + 1), nullptr, 16) != port) continue;  // 0A: LISTEN
            std::string hex = local.substr(0, colon);
            if (hex.size() == 8) {  // IPv4, in host byte order
                std::uint32_t address = std::stoul(hex, nullptr, 16);
                found.insert(std::to_string(address & 0xff) + "." + std::to_string((address >> 8) & 0xff) + "." +
                             std::to_string((address >> 16) & 0xff) + "." + std::to_string(address >> 24));
            } else {
                found.insert(hex == std::string(32, '0') ? "::" : "ipv6:" + hex);
            }
        }
    }
    return found;
}

TEST(Server, ListensOnLoopbackUnlessToldOtherwise) {
    TestServer quiet;  // no --host
    EXPECT_EQ(listening_addresses(quiet.port()), std::set<std::string>{"127.0.0.1"});
    TestServer told({"--host", "0.0.0.0"});
    EXPECT_EQ(listening_addresses(told.port()), std::set<std::string>{"0.0.0.0"});
}

TEST(Server, WebSocketsOpenOnlyFromAllowedOrigins) {
    TestServer server;
    std::string own = "http://127.0.0.1:" + std::to_string(server.port());
    EXPECT_EQ(upgrade_status(server.port(), ""), "101") << "no Origin: not a browser, so no cross-site page";
    EXPECT_EQ(upgrade_status(server.port(), "Origin: " + own + "\r\n"), "101") << "the page this server served";
    EXPECT_EQ(upgrade_status(server.port(), "Origin: http://localhost:5173\r\n"), "101") << "a local dev server";
    EXPECT_EQ(upgrade_status(server.port(), "Origin: https://evil.example\r\n"), "403");
    EXPECT_EQ(upgrade_status(server.port(), "Origin: http://127.0.0.1.evil.example\r\n"), "403");
    EXPECT_EQ(upgrade_status(server.port(), "Origin: null\r\n"), "403");
    WsClient refused(server.port(), "/ws", "Origin: https://evil.example\r\n");
    EXPECT_FALSE(refused.connected());
    EXPECT_NE(refused.handshake().find("X-Bolyai-Instance"), std::string::npos);

    TestServer listed({"--allowed-origins", "https://bolyai.example,https://other.example:8443"});
    EXPECT_EQ(upgrade_status(listed.port(), "Origin: https://bolyai.example\r\n"), "101");
    EXPECT_EQ(upgrade_status(listed.port(), "Origin: https://OTHER.example:8443\r\n"), "101");
    EXPECT_EQ(upgrade_status(listed.port(), "Origin: http://127.0.0.1:" + std::to_string(listed.port()) + "\r\n"), "403")
        << "a list replaces the default";
    EXPECT_EQ(upgrade_status(listed.port(), "Origin: https://bolyai.example.evil\r\n"), "403");
}

TEST(Server, LimitsConnectionsPerAddressBelievingOnlyTrustedProxies) {
    TestServer direct({"--max-connections-per-address", "2"});
    {
        WsClient first(direct.port(), "/ws", "X-Real-IP: 10.0.0.1\r\n"), second(direct.port(), "/ws", "X-Real-IP: 10.0.0.2\r\n");
        ASSERT_TRUE(first.connected() && second.connected());
        WsClient third(direct.port(), "/ws", "X-Real-IP: 10.0.0.3\r\nX-Forwarded-For: 10.0.0.4\r\n");
        EXPECT_FALSE(third.connected()) << "headers from an untrusted peer name nobody";
        EXPECT_NE(third.handshake().find("429"), std::string::npos) << third.handshake();
    }
    // Closed connections give their places back.
    bool reopened = false;
    for (int attempt = 0; attempt < 40 && !reopened; ++attempt) {
        WsClient again(direct.port());
        reopened = again.connected();
        if (!reopened) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_TRUE(reopened);

    TestServer proxied({"--max-connections-per-address", "1", "--trusted-proxies", "127.0.0.1"});
    WsClient a(proxied.port(), "/ws", "X-Real-IP: 10.0.0.1\r\n");
    WsClient b(proxied.port(), "/ws", "X-Forwarded-For: 6.6.6.6, 10.0.0.2\r\n");  // the proxy's own entry is the last
    EXPECT_TRUE(a.connected());
    EXPECT_TRUE(b.connected());
    WsClient a_again(proxied.port(), "/ws", "X-Real-IP: 10.0.0.1\r\n");
    EXPECT_FALSE(a_again.connected());
    WsClient forged(proxied.port(), "/ws", "X-Forwarded-For: 10.0.0.9, 10.0.0.2\r\n");
    EXPECT_FALSE(forged.connected()) << "only the last X-Forwarded-For entry counts";
}

TEST(Server, SaysWhichInstanceItIsAndAnswersHealthChecks) {
    TestServer server({"--instance-id", "test-instance-1"});
    std::string health = http_get(server.port(), "/healthz");
    EXPECT_NE(health.find("200 OK"), std::string::npos) << health;
    EXPECT_NE(health.find("X-Bolyai-Instance: test-instance-1"), std::string::npos) << health;
    json body = json::parse(health.substr(health.find("\r\n\r\n") + 4));
    EXPECT_EQ(body["status"], "ok");
    EXPECT_EQ(body["instance"], "test-instance-1");
    EXPECT_NE(http_get(server.port(), "/").find("X-Bolyai-Instance: test-instance-1"), std::string::npos);
    WsClient client(server.port());
    client.send_text(R"({"type": "hello", "protocol": 1})");
    json welcome = receive_json(client, "welcome");
    EXPECT_EQ(welcome["instance"], "test-instance-1");
    // The same fields as the protocol's welcome vector, which the client's decoder is tested on.
    std::ifstream vectors(std::string(BOLYAI_SOURCE_DIR) + "/protocol/vectors/server_messages.json");
    json all = json::parse(vectors), expected;
    for (const auto& vector : all["valid"])
        if (vector["message"]["type"] == "welcome") expected = vector["message"];
    ASSERT_TRUE(expected.is_object());
    std::set<std::string> sent, wanted;
    for (const auto& [key, value] : welcome.items()) sent.insert(key);
    for (const auto& [key, value] : expected.items()) wanted.insert(key);
    EXPECT_EQ(sent, wanted);
}

TEST(Server, EnvironmentConfiguresAndFlagsWin) {
    setenv("BOLYAI_INSTANCE_ID", "from-env", 1);
    setenv("BOLYAI_ALLOWED_ORIGINS", "https://env.example", 1);
    TestServer by_env;
    TestServer by_flag({"--instance-id", "from-flag"});
    unsetenv("BOLYAI_INSTANCE_ID");
    unsetenv("BOLYAI_ALLOWED_ORIGINS");
    EXPECT_NE(http_get(by_env.port(), "/healthz").find("\"instance\":\"from-env\""), std::string::npos);
    EXPECT_NE(http_get(by_flag.port(), "/healthz").find("\"instance\":\"from-flag\""), std::string::npos);
    EXPECT_EQ(upgrade_status(by_env.port(), "Origin: https://env.example\r\n"), "101");
    EXPECT_EQ(upgrade_status(by_env.port(), "Origin: https://evil.example\r\n"), "403");
}

TEST(Server, AConnectionOpenedForARoomJoinsOnlyThatRoom) {
    TestServer server;
    WsClient client(server.port(), "/ws?room=north");
    ASSERT_TRUE(client.connected());
    client.send_text(R"({"type": "hello", "protocol": 1})");
    client.send_text(R"({"type": "join", "room": "south"})");
    json error = receive_json(client, "error");
    EXPECT_EQ(error["code"], "bad_message");
    EXPECT_NE(error["message"].get<std::string>().find("north"), std::string::npos) << error.dump();
    client.send_text(R"({"type": "join", "room": "north"})");
    EXPECT_EQ(receive_json(client, "room")["room"], "north");
    EXPECT_EQ(upgrade_status(server.port(), "", "/ws?room=..%2Fetc"), "400");
    EXPECT_EQ(upgrade_status(server.port(), "", "/ws?room=ok-room_1"), "101");
}

}  // namespace
}  // namespace bolyai::testing
