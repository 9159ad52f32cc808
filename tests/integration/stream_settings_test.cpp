// A viewer's own field of view and JPEG quality (`settings`), refused when out of range, and auto
// quality following a link that the test's own viewer throttles by reading slowly.
#include <gtest/gtest.h>

#include <chrono>

#include <nlohmann/json.hpp>

#include "support/scripted_viewer.h"
#include "support/test_server.h"

namespace bolyai::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// The frame that answers the last message: the one after everything in flight has come.
std::optional<Frame> settled_frame(WsClient& client) {
    std::optional<Frame> last;
    while (auto frame = next_frame(client, 1500)) last = frame;
    return last;
}

TEST(StreamSettings, FieldOfViewAndJpegQualityAreEachViewersOwn) {
    TestServer server;
    WsClient client(server.port());
    greet(client, "settings", 320, 240);
    auto scene_fov = settled_frame(client);
    ASSERT_TRUE(scene_fov);
    client.send_text(R"({"type": "settings", "fov_deg": 40})");
    auto narrow = settled_frame(client);
    ASSERT_TRUE(narrow);
    // A narrower view magnifies: the picture changes, most of all away from its centre.
    EXPECT_GT(glm::length(narrow->mean(0, 0, 40, 40) - scene_fov->mean(0, 0, 40, 40)), 10);

    // Quality 10 against 100, for the same still view: the first (fresh) frame of each.
    auto fresh_bytes = [&](int quality) {
        client.send_text(json{{"type", "settings"}, {"jpeg_quality", quality}}.dump());
        for (;;) {
            auto message = client.receive_kind(2, 3000);
            if (!message) return std::size_t(0);
            auto frame = decode_frame(*message);
            if (!frame) return std::size_t(0);
            client.send_text(json{{"type", "ack"}, {"frame", frame->header.frame_id}}.dump());
            if (frame->header.samples == 1) {
                settled_frame(client);
                return message->data.size();
            }
        }
    };
    std::size_t low = fresh_bytes(10), high = fresh_bytes(100);
    ASSERT_GT(low, 0u);
    EXPECT_LT(low * 3, high) << "quality 10: " << low << " bytes, quality 100: " << high;
    json stats = receive_json(client, "stats", 3000);
    EXPECT_EQ(stats["jpeg_quality"], 100);
    EXPECT_EQ(stats["render_scale"], 1.0);
}

TEST(StreamSettings, OutOfRangeValuesAreErrorsAndChangeNothing) {
    TestServer server;
    WsClient client(server.port());
    greet(client, "bad-settings");
    ASSERT_TRUE(next_frame(client));
    for (const char* bad : {R"({"type": "settings", "fov_deg": 10})", R"({"type": "settings", "fov_deg": 1000})",
                            R"({"type": "settings", "fov_deg": null})", R"({"type": "settings", "jpeg_quality": 101})",
                            R"({"type": "settings", "jpeg_quality": 0})", R"({"type": "settings", "jpeg_quality": 50.5})",
                            R"({"type": "settings", "quality": "best"})", R"({"type": "settings", "zoom": 2})"}) {
        client.send_text(bad);
        json error = receive_json(client, "error", 3000);
        EXPECT_EQ(error["code"], "bad_message") << bad << ": " << error.dump();
        EXPECT_NE(error.value("message", "").find("settings"), std::string::npos) << error.dump();
    }
    client.send_text(R"({"type": "reset"})");
    EXPECT_TRUE(next_frame(client)) << "the connection streams on";
    json stats = receive_json(client, "stats", 3000);
    EXPECT_EQ(stats["jpeg_quality"], 80) << "the refused settings left the server's default";
}

// The view turns a little with every frame, so that every frame is fresh, as while walking.
struct MovingViewer {
    WsClient& client;
    std::uint32_t seq = 0;
    std::size_t bytes = 0;
    int frames = 0;
    json stats;
    // Until `done(stats)` or the time is up; false if the time was up.
    template <class Done>
    bool run(double seconds, Done done) {
        auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
        while (Clock::now() < until) {
            client.send_text(json{{"type", "input"}, {"seq", ++seq}, {"events", {{{"kind", "mouse"}, {"dx", 3}, {"dy", 0}}}}}.dump());
            auto message = client.receive(1000);
            if (!message) continue;
            if (message->opcode == 2) {
                auto frame = decode_frame(*message);
                if (!frame) continue;
                bytes += message->data.size();
                ++frames;
                client.send_text(json{{"type", "ack"}, {"frame", frame->header.frame_id}}.dump());
            } else if (message->opcode == 1) {
                json parsed = json::parse(message->data);
                if (parsed["type"] == "stats") {
                    stats = parsed;
                    if (done(stats)) return true;
                }
            }
        }
        return false;
    }
};

TEST(AdaptiveQuality, AThrottledLinkGetsFramesThatFitItAndQualityReturnsWhenItIsFast) {
    TestServer server({"--max-width", "640", "--max-height", "480"});
    WsClient client(server.port(), "/ws", "", nullptr, 32 * 1024);
    greet(client, "auto", 640, 480);
    client.send_text(R"({"type": "settings", "quality": "auto"})");
    constexpr double kCap = 2e6 / 8;  // 2 Mbit/s
    client.limit_reading(kCap);
    MovingViewer viewer{client};
    auto lowered = [](const json& stats) { return stats["render_scale"].get<double>() < 1 && stats["jpeg_quality"] < 80; };
    ASSERT_TRUE(viewer.run(20, lowered)) << viewer.stats.dump();
    // From here on, the frames are sized for the link: fifteen of them a second fit under the cap
    // (how many do come is the bench's to measure: a timing).
    viewer.bytes = 0;
    viewer.frames = 0;
    viewer.run(3, [](const json&) { return false; });
    ASSERT_GT(viewer.frames, 0);
    EXPECT_LT(15.0 * viewer.bytes / viewer.frames, kCap) << viewer.bytes / viewer.frames << " bytes a frame";
    // The link as the acks show it, within what this reader lets through.
    EXPECT_LE(viewer.stats["link_bytes_per_second"].get<double>(), kCap * 1.1) << viewer.stats.dump();
    EXPECT_GT(viewer.stats["link_bytes_per_second"].get<double>(), 0) << viewer.stats.dump();

    client.limit_reading(0);
    auto defaults = [](const json& stats) { return stats["render_scale"] == 1.0 && stats["jpeg_quality"] == 80; };
    EXPECT_TRUE(viewer.run(20, defaults)) << "unthrottled, quality should return: " << viewer.stats.dump();
}

}  // namespace
}  // namespace bolyai::testing
