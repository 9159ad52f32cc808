// What hostile and merely unusual clients did to the server (issue 27), each reproduced over real
// sockets against a real `bolyai serve`: a crash from one message sequence, a well-behaved viewer
// stalled, scene switches that raced, output that piled up on sockets nobody read, connections
// that held their slot forever, and frames served with no regard to what they cost.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/scripted_viewer.h"
#include "support/test_server.h"

namespace bolyai::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

TEST(Reliability, JoiningTheRoomOneIsInKeepsTheServerUp) {
    TestServer server;
    WsClient client(server.port());
    client.send_text(R"({"type": "hello", "protocol": 1})");
    client.send_text(R"({"type": "join", "room": "again"})");
    client.send_text(R"({"type": "join", "room": "again"})");
    client.send_text(R"({"type": "view", "width": 160, "height": 120})");
    // The second join used to leave the room (erasing it, now empty) and then join the erased
    // room: the next frame looked it up and the process aborted.
    auto until = Clock::now() + std::chrono::milliseconds(1500);
    int frames = 0;
    while (Clock::now() < until)
        if (next_frame(client, 300)) ++frames;
    EXPECT_TRUE(server.alive());
    EXPECT_GT(frames, 0);
    client.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "mouse", "dx": 40, "dy": 0}]})");
    EXPECT_TRUE(next_frame(client, 3000)) << "the viewer is still in its room";
    WsClient other(server.port());
    greet(other, "again");
    json room = json::object();
    for (int i = 0; i < 5 && room.value("viewers", json::array()).size() != 2; ++i) room = receive_json(other, "room");
    EXPECT_EQ(room["viewers"].size(), 2u) << room.dump();
}

// A viewer as the page is: it acknowledges every frame it draws and sends input as fast as its
// own budget allows (web/src/session.ts keeps input under the limit, never acks). At 160x120,
// acks and input together come to more than the message limit.
TEST(Reliability, AViewerAcknowledgingEveryFrameIsNeverStalled) {
    TestServer server;
    WsClient client(server.port());
    greet(client, "small");
    ASSERT_TRUE(next_frame(client));
    std::vector<int> frames_per_second(10, 0);
    std::uint32_t seq = 0;
    auto start = Clock::now(), next_input = start;
    bool closed = false;
    while (!closed && seconds_since(start) < 10) {
        if (Clock::now() >= next_input) {
            client.send_text(json{{"type", "input"}, {"seq", ++seq}, {"events", {{{"kind", "mouse"}, {"dx", 2}, {"dy", 0}}}}}.dump());
            next_input += std::chrono::microseconds(1000000 / 190);
        }
        auto message = client.receive(1);
        if (!client.connected() || (message && message->opcode == 8)) closed = true;
        if (!message || message->opcode != 2) continue;
        auto frame = decode_frame(*message);
        ASSERT_TRUE(frame);
        client.send_text(json{{"type", "ack"}, {"frame", frame->header.frame_id}}.dump());
        frames_per_second[std::min(9, int(seconds_since(start)))]++;
    }
    EXPECT_FALSE(closed) << "closed for flooding";
    for (int second = 0; second < 10; ++second)
        EXPECT_GT(frames_per_second[second], 0) << "no frame in second " << second << " of 10";
}

// The last `room` message a client has been sent within the time given.
json last_room_state(WsClient& client, int quiet_ms) {
    json last;
    for (json room = receive_json(client, "room", quiet_ms); room["type"] == "room"; room = receive_json(client, "room", quiet_ms))
        last = room;
    return last;
}

TEST(Reliability, TheLastSceneChosenIsTheOneARoomShows) {
    TestServer server;
    WsClient chooser(server.port()), witness(server.port());
    greet(chooser, "choices");
    ASSERT_EQ(receive_json(chooser, "room")["scene"], "1-3d-portal");
    // A scene not loaded yet, then the one loaded from the start: the slower load finished last
    // and used to win.
    chooser.send_text(R"({"type": "select_scene", "scene": "bigger-inside"})");
    chooser.send_text(R"({"type": "select_scene", "scene": "1-3d-portal"})");
    // Another room waits for the same scene: once it shows it, the load is over.
    greet(witness, "elsewhere");
    witness.send_text(R"({"type": "select_scene", "scene": "bigger-inside"})");
    json shown = json::object();
    for (int i = 0; i < 30 && shown.value("scene", "") != "bigger-inside"; ++i) shown = receive_json(witness, "room", 2000);
    ASSERT_EQ(shown["scene"], "bigger-inside");
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    json last = last_room_state(chooser, 500);
    ASSERT_EQ(last["type"], "room");
    EXPECT_EQ(last["scene"], "1-3d-portal") << last.dump();
}

// Server CPU seconds from `selects` select_scene messages of one unloaded scene until the room
// shows it and the server has fallen quiet.
double cpu_seconds_to_load(int selects) {
    TestServer server;
    WsClient client(server.port());
    client.send_text(R"({"type": "hello", "protocol": 1})");
    client.send_text(R"({"type": "join", "room": "burst"})");  // no view: nothing rendered
    EXPECT_EQ(receive_json(client, "room")["scene"], "1-3d-portal");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    double before = server.cpu_seconds();
    for (int i = 0; i < selects; ++i) client.send_text(R"({"type": "select_scene", "scene": "bigger-inside"})");
    json room = json::object();
    for (int i = 0; i < 30 && room.value("scene", "") != "bigger-inside"; ++i) room = receive_json(client, "room", 2000);
    EXPECT_EQ(room["scene"], "bigger-inside");
    // Loads still running after the first one landed burn on; wait until the server idles.
    for (double last = -1, now = server.cpu_seconds(); now - last > 0.02; now = server.cpu_seconds()) {
        last = now;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    return server.cpu_seconds() - before;
}

TEST(Reliability, ABurstOfSelectsLoadsTheSceneOnce) {
    double once = cpu_seconds_to_load(1);
    double burst = cpu_seconds_to_load(12);
    // Twelve loads cost twelve times one; one load, however many times it is asked for, costs one.
    std::printf("server CPU: one select %.2f s, twelve %.2f s\n", once, burst);
    EXPECT_LT(burst, 2 * once + 0.2) << "one select: " << once << " s of CPU, twelve: " << burst << " s";
}

// Resident memory of the server grows by less than `limit_kib` from before `flood` runs to a
// moment after, while the clients it sent from are still connected and still not reading.
void expect_memory_bounded(TestServer& server, long limit_kib, const std::function<void()>& flood) {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    long before = server.resident_kib();
    flood();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    long after = server.resident_kib();
    std::printf("server memory: %ld KiB before, %ld KiB after\n", before, after);
    EXPECT_TRUE(server.alive());
    EXPECT_LT(after - before, limit_kib) << "server memory grew from " << before << " to " << after << " KiB";
}

constexpr int kTinyReceiveBuffer = 4096;

TEST(Reliability, PongsToAClientThatNeverReadsAreBounded) {
    TestServer server;
    WsClient unread(server.port(), "/ws", "", nullptr, kTinyReceiveBuffer);
    unread.send_text(R"({"type": "hello", "protocol": 1})");
    expect_memory_bounded(server, 12 * 1024, [&] {
        const std::string payload(120, 'p');
        for (int i = 0; i < 400000 && unread.connected(); ++i) unread.send_ping(payload);  // 48 MiB of pongs
    });
}

// Each hello used to be answered with a welcome and the catalog, within the message rate: more
// than a kilobyte a message for a client to pile on a socket it never reads.
TEST(Reliability, AConnectionIsWelcomedOnce) {
    TestServer server;
    WsClient client(server.port());
    for (int i = 0; i < 5; ++i) client.send_text(R"({"type": "hello", "protocol": 1})");
    int welcomes = 0, refusals = 0;
    while (auto message = client.receive(1000)) {
        if (message->opcode != 1) continue;
        json parsed = json::parse(message->data);
        welcomes += parsed["type"] == "welcome";
        refusals += parsed["type"] == "error" && parsed["code"] == "bad_message";
    }
    EXPECT_EQ(welcomes, 1);
    EXPECT_EQ(refusals, 4);
}

TEST(Reliability, RoomNewsToMembersThatNeverReadIsBounded) {
    TestServer server({"--max-viewers-per-room", "64"});
    // Thirty-two members from four addresses, never reading; the news of the room grows with them.
    std::vector<std::unique_ptr<WsClient>> members;
    for (int i = 0; i < 32; ++i) {
        std::string source = "127.0.1." + std::to_string(1 + i / 8);
        members.push_back(std::make_unique<WsClient>(server.port(), "/ws", "", source.c_str(), kTinyReceiveBuffer));
        members.back()->send_text(R"({"type": "hello", "protocol": 1})");
        members.back()->send_text(R"({"type": "join", "room": "crowd"})");
    }
    // Six clients from addresses of their own come and go, each as fast as the rate limit lets it.
    std::vector<std::unique_ptr<WsClient>> churners;
    for (int a = 0; a < 6; ++a) {
        std::string source = "127.0.2." + std::to_string(1 + a);
        churners.push_back(std::make_unique<WsClient>(server.port(), "/ws", "", source.c_str(), kTinyReceiveBuffer));
        churners.back()->send_text(R"({"type": "hello", "protocol": 1})");
    }
    expect_memory_bounded(server, 12 * 1024, [&] {
        std::vector<std::thread> threads;
        for (auto& churner : churners)
            threads.emplace_back([&client = *churner] {
                auto start = Clock::now();
                for (int i = 0; seconds_since(start) < 8 && client.connected(); ++i) {
                    client.send_text(i % 2 ? R"({"type": "join", "room": "aside"})" : R"({"type": "join", "room": "crowd"})");
                    std::this_thread::sleep_for(std::chrono::microseconds(1000000 / 180));
                }
            });
        for (auto& thread : threads) thread.join();
    });
}

TEST(Reliability, AConnectionThatNeverJoinsLosesItsSlot) {
    TestServer server({"--max-viewers", "1"});
    WsClient idle(server.port());
    ASSERT_TRUE(idle.connected());
    auto start = Clock::now();
    std::optional<WsMessage> closed;
    // Pings keep an idle connection from timing out; they must not keep it in a slot.
    while (!closed && seconds_since(start) < 16) {
        idle.send_ping();
        auto message = idle.receive(1000);
        if (!idle.connected()) break;
        if (message && message->opcode == 8) closed = message;
    }
    ASSERT_TRUE(closed) << "still open after " << seconds_since(start) << " s";
    EXPECT_EQ(closed->close_code(), protocol::kCloseNotJoined);
    WsClient next(server.port());
    greet(next, "room");
    EXPECT_TRUE(next_frame(next)) << "the slot is free again";
}

// Viewers walking in circles, each acknowledging every frame, counting frames after a warm-up.
struct Walker {
    std::unique_ptr<WsClient> client;
    int frames = 0;
};

void walk(Walker& walker, const std::atomic<bool>& measuring, const std::atomic<bool>& stop) {
    WsClient& client = *walker.client;
    client.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "key", "key": "w", "down": true}]})");
    std::uint32_t seq = 1;
    auto last_turn = Clock::now();
    while (!stop && client.connected()) {
        if (next_frame(client, 50) && measuring) ++walker.frames;
        if (seconds_since(last_turn) > 0.05) {
            client.send_text(json{{"type", "input"}, {"seq", ++seq}, {"events", {{{"kind", "mouse"}, {"dx", 10}, {"dy", 0}}}}}.dump());
            last_turn = Clock::now();
        }
    }
}

TEST(Reliability, ASmallViewGetsItsShareOfRenderTimeBesideLargeOnes) {
    TestServer server({"--max-width", "1280", "--max-height", "960"});
    constexpr int kLarge = 6;
    std::vector<Walker> walkers(kLarge + 1);
    for (int v = 0; v <= kLarge; ++v) {
        walkers[v].client = std::make_unique<WsClient>(server.port());
        bool small = v == kLarge;
        greet(*walkers[v].client, "view-" + std::to_string(v), small ? 160 : 1280, small ? 120 : 960);
    }
    std::atomic<bool> measuring{false}, stop{false};
    std::vector<std::thread> threads;
    for (auto& walker : walkers) threads.emplace_back([&] { walk(walker, measuring, stop); });
    std::this_thread::sleep_for(std::chrono::seconds(2));
    measuring = true;
    std::this_thread::sleep_for(std::chrono::seconds(8));
    stop = true;
    for (auto& thread : threads) thread.join();
    std::vector<int> large;
    for (int v = 0; v < kLarge; ++v) large.push_back(walkers[v].frames);
    std::sort(large.begin(), large.end());
    int small = walkers[kLarge].frames;
    std::printf("frames in 8 s: small view %d, large views %s\n", small, json(large).dump().c_str());
    // Served in turn, the small view got as many frames as each large one; given an equal share
    // of render time it gets one at least whenever one large frame is done.
    EXPECT_GT(small, 3 * std::max(1, large[kLarge / 2])) << "small view: " << small << " frames, large ones: "
                                                          << json(large).dump();
}

// Found by the live fuzzer (tests/fuzz/README.md). A render thread's light path packet keeps its
// lanes from one packet to the next, also those a packet does not start; where no lane of a step
// crossed a portal, every lane still read the warp of its region, and a lane never started held a
// region the scene does not have: in a scene without regions, past the warp table's one entry.
// Only AddressSanitizer sees that stray read, so this fails only against a server built with it
// (BOLYAI_TEST_SERVER=build-asan/bolyai, as `make asan-server` builds it): it ended the server at
// the first frame through the portal.
TEST(Reliability, FramesThroughAPortalInASceneWithoutRegionsKeepTheServerUp) {
    TestServer server;
    WsClient client(server.port());
    client.send_text(R"({"type": "hello", "protocol": 1})");
    client.send_text(R"({"type": "join", "room": "portal", "scene": "2-simple-portal"})");
    client.send_text(R"({"type": "view", "width": 160, "height": 120})");
    json room = json::object();
    for (int i = 0; i < 30 && room.value("scene", "") != "2-simple-portal"; ++i) room = receive_json(client, "room", 2000);
    ASSERT_EQ(room["scene"], "2-simple-portal");
    // A full turn in steps of 30 degrees (a count turns 0.1 degrees): the portal is in some of them.
    int frames = 0;
    for (std::uint32_t seq = 1; seq <= 12 && server.alive(); ++seq) {
        client.send_text(json{{"type", "input"}, {"seq", seq}, {"events", {{{"kind", "mouse"}, {"dx", 300}, {"dy", 0}}}}}.dump());
        if (next_frame(client, 5000)) ++frames;
    }
    EXPECT_TRUE(server.alive());
    EXPECT_EQ(frames, 12);
}

}  // namespace
}  // namespace bolyai::testing
