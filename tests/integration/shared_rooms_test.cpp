// Shared rooms: viewers' names and colours in the room's list, a scene switch saying who made
// it, the creator's lock, and avatars that show which way they face.
#include <gtest/gtest.h>

#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/scripted_viewer.h"
#include "support/test_server.h"

namespace bolyai::testing {
namespace {

using nlohmann::json;

// Hello, join as `name` and view; the viewer's id.
int join_named(WsClient& client, const std::string& room, const std::string& name, bool locked = false,
               const std::string& scene = "") {
    client.send_text(R"({"type": "hello", "protocol": 1, "client": "test"})");
    json join{{"type", "join"}, {"room", room}, {"name", name}};
    if (locked) join["locked"] = true;
    if (!scene.empty()) join["scene"] = scene;
    client.send_text(join.dump());
    client.send_text(R"({"type": "view", "width": 160, "height": 120})");
    return receive_json(client, "welcome")["viewer"].get<int>();
}

// The room state once it lists `viewers` viewers and shows `scene` (any, if empty).
json room_with(WsClient& client, std::size_t viewers, const std::string& scene = "") {
    json room = json::object();
    for (int i = 0; i < 30; ++i) {
        room = receive_json(client, "room", 2000);
        if (room["type"] == "closed") break;
        if (room["type"] != "room") continue;  // a scene still loading, on a busy machine
        if (room["viewers"].size() == viewers && (scene.empty() || room["scene"] == scene)) break;
    }
    return room;
}

TEST(SharedRooms, NamesColoursAndWhoSwitchedTheScene) {
    TestServer server;
    WsClient ana(server.port()), bela(server.port());
    int ana_id = join_named(ana, "names", "Ana");
    ASSERT_EQ(room_with(ana, 1)["creator"], ana_id);
    int bela_id = join_named(bela, "names", "Béla");
    json room = room_with(ana, 2);
    ASSERT_EQ(room["viewers"].size(), 2u);
    std::map<int, json> by_id;
    for (const json& viewer : room["viewers"]) by_id[viewer["id"].get<int>()] = viewer;
    EXPECT_EQ(by_id[ana_id]["name"], "Ana");
    EXPECT_EQ(by_id[bela_id]["name"], "Béla");
    const std::regex colour("#[0-9a-f]{6}");
    for (const auto& [id, viewer] : by_id) EXPECT_TRUE(std::regex_match(viewer["colour"].get<std::string>(), colour)) << viewer;
    EXPECT_NE(by_id[ana_id]["colour"], by_id[bela_id]["colour"]);
    EXPECT_EQ(room["chosen_by"], 0) << "the default scene is nobody's choice";
    EXPECT_FALSE(room["locked"].get<bool>());

    bela.send_text(R"({"type": "select_scene", "scene": "2-simple-portal"})");
    json switched = room_with(ana, 2, "2-simple-portal");
    ASSERT_EQ(switched["scene"], "2-simple-portal");
    EXPECT_EQ(switched["chosen_by"], bela_id);
    EXPECT_EQ(switched["chosen_by_name"], "Béla");
}

TEST(SharedRooms, ALockedRoomSwitchesOnlyForItsCreatorUntilItLeaves) {
    TestServer server;
    WsClient owner(server.port()), guest(server.port());
    int owner_id = join_named(owner, "locked", "Owner", true);
    ASSERT_TRUE(room_with(owner, 1)["locked"].get<bool>());
    join_named(guest, "locked", "Guest", true);  // joining, not creating: its lock asks nothing
    json room = room_with(guest, 2);
    EXPECT_EQ(room["creator"], owner_id);
    EXPECT_TRUE(room["locked"].get<bool>());

    guest.send_text(R"({"type": "select_scene", "scene": "2-simple-portal"})");
    EXPECT_EQ(receive_json(guest, "error")["code"], "room_locked");
    guest.send_text(R"({"type": "lock", "locked": false})");
    EXPECT_EQ(receive_json(guest, "error")["code"], "not_creator");

    owner.send_text(R"({"type": "select_scene", "scene": "2-simple-portal"})");
    EXPECT_EQ(room_with(guest, 2, "2-simple-portal")["chosen_by"], owner_id);
    owner.send_text(R"({"type": "lock", "locked": false})");
    json unlocked = json::object();
    for (int i = 0; i < 10 && unlocked.value("locked", true); ++i) unlocked = receive_json(guest, "room", 2000);
    EXPECT_FALSE(unlocked.value("locked", true));
    owner.send_text(R"({"type": "lock", "locked": true})");
    json relocked = json::object();
    for (int i = 0; i < 10 && !relocked.value("locked", false); ++i) relocked = receive_json(guest, "room", 2000);
    EXPECT_TRUE(relocked.value("locked", false));

    // The lock goes with its creator: nobody else could lift it.
    owner.send_text(R"({"type": "join", "room": "elsewhere"})");
    json left = room_with(guest, 1);
    EXPECT_FALSE(left["locked"].get<bool>());
    guest.send_text(R"({"type": "select_scene", "scene": "3-infinite-tunnel"})");
    EXPECT_EQ(room_with(guest, 1, "3-infinite-tunnel")["scene"], "3-infinite-tunnel");
}

// B stands 200 units ahead of A in the tunnel and turns; A's picture of B changes with B's
// facing (its nose), B's position staying the same.
TEST(SharedRooms, AvatarsShowWhichWayTheyFace) {
    TestServer server;
    WsClient a(server.port()), b(server.port());
    join_named(a, "facing", "A", false, "3-infinite-tunnel");
    join_named(b, "facing", "B", false, "3-infinite-tunnel");
    ASSERT_EQ(room_with(b, 2, "3-infinite-tunnel")["scene"], "3-infinite-tunnel");
    b.send_text(R"({"type": "input", "seq": 1, "events": [{"kind": "key", "key": "w", "down": true}]})");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    b.send_text(R"({"type": "input", "seq": 2, "events": [{"kind": "key", "key": "w", "down": false}]})");
    auto settled = [&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        std::optional<Frame> last;
        auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
        while (std::chrono::steady_clock::now() < until)
            if (auto frame = next_frame(a, 300)) last = frame;
        return last;
    };
    auto facing_away = settled();
    // B turns round (1800 counts of 0.1 degree) to face A: its nose comes into A's view.
    b.send_text(R"({"type": "input", "seq": 3, "events": [{"kind": "mouse", "dx": 1800, "dy": 0}]})");
    auto facing_a = settled();
    ASSERT_TRUE(facing_away && facing_a);
    glm::vec3 centre_away = facing_away->mean(76, 56, 84, 64), centre_facing = facing_a->mean(76, 56, 84, 64);
    EXPECT_GT(glm::length(centre_away - centre_facing), 20) << "B's nose should show where it faces";
    EXPECT_LT(glm::length(facing_away->mean(0, 0, 20, 20) - facing_a->mean(0, 0, 20, 20)), 10);
}

}  // namespace
}  // namespace bolyai::testing

namespace bolyai::testing {
namespace {

// A shared link's pose: the body stands there facing that way, and stats say so; a pose where
// the body would cut into a solid is refused and moves nothing.
TEST(SharedRooms, APlaceMovesTheBodyToTheLinksPose) {
    TestServer server;
    WsClient client(server.port());
    greet(client, "placed");
    ASSERT_TRUE(next_frame(client));
    client.send_text(R"({"type": "place", "position": [-150, 0, 40], "yaw_deg": 170, "pitch_deg": -5})");
    json stats;
    for (int i = 0; i < 5; ++i) {
        stats = receive_json(client, "stats", 3000);
        if (std::abs(stats["position"][2].get<double>() - 40) < 1e-9) break;
    }
    EXPECT_NEAR(stats["position"][0].get<double>(), -150, 1e-9) << stats.dump();
    EXPECT_NEAR(stats["position"][2].get<double>(), 40, 1e-9) << stats.dump();
    EXPECT_NEAR(stats["yaw_deg"].get<double>(), 170, 1e-9);
    EXPECT_NEAR(stats["pitch_deg"].get<double>(), -5, 1e-9);

    // 5 units from the brick cube's face (z = -100): the body (radius 20) would cut into it.
    client.send_text(R"({"type": "place", "position": [-150, 0, -95], "yaw_deg": 0, "pitch_deg": 0})");
    json error = receive_json(client, "error", 3000);
    EXPECT_EQ(error["code"], "bad_message");
    EXPECT_NE(error.value("message", "").find("solid"), std::string::npos) << error.dump();
    json after = receive_json(client, "stats", 3000);
    EXPECT_NEAR(after["position"][2].get<double>(), 40, 1e-9) << "a refused place moves nothing";
}

}  // namespace
}  // namespace bolyai::testing
