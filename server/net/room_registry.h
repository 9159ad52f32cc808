// The rooms of a server, each in one place with the scene its frames render: created by the first
// viewer to join, gone with the last. Scenes load off the network thread, on threads the registry
// owns and joins: one load per scene at a time however many rooms ask for it, and a room shows the
// last scene chosen for it, whatever order loads finish in. No sockets here: the network thread
// calls in, and hears of finished loads from collect_loads().
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "sim/room.h"
#include "stream/scene_catalog.h"

namespace bolyai {

// A room and the scene it shows.
struct LiveRoom {
    LiveRoom(std::string name, std::shared_ptr<const LoadedScene> shown, std::string scene_id, double now);
    Room room;
    std::shared_ptr<const LoadedScene> scene;
    // Its members hear of changes (`room` messages) at most every kNewsInterval seconds, however
    // fast viewers come and go: news waiting is sent once the interval is over.
    static constexpr double kNewsInterval = 0.1;
    bool news_waiting = false;
    double last_news = -kNewsInterval;
    int creator = 0;          // the viewer who made the room; 0 until the network thread says
    bool locked = false;      // only the creator switches scenes (while it is in the room)
    int scene_chosen_by = 0;  // the viewer whose choice the room shows; 0: nobody's (the default)
};

class RoomRegistry {
public:
    struct Limits {
        int max_rooms = 64, max_viewers_per_room = 16;
    };
    // New rooms show the default scene (loaded already) until the one asked for is ready.
    RoomRegistry(SceneCatalog& catalog, std::string default_id, std::shared_ptr<const LoadedScene> default_scene,
                 Limits limits);
    ~RoomRegistry();  // waits for the loads still running
    RoomRegistry(const RoomRegistry&) = delete;
    RoomRegistry& operator=(const RoomRegistry&) = delete;

    enum class Join { Joined, AlreadyThere, RoomFull, TooManyRooms };
    // Into `room` from `current` (empty: none), which the viewer leaves unless the join fails. A
    // new room is created with `scene` chosen for it (empty: the default).
    Join join(int viewer, const std::string& current, const std::string& room, const std::string& scene, double now);
    // Out of the room (erased once empty); false if the viewer was in none.
    bool leave(int viewer, const std::string& room);

    LiveRoom* find(const std::string& name);
    std::size_t size() const { return rooms_.size(); }
    void for_each(const std::function<void(const std::string& name, LiveRoom& room)>& visit);

    // From now on the room is to show `scene` (a catalog id): at once if it is loaded (true), else
    // when its load is done, started if none is running.
    bool select_scene(const std::string& room, const std::string& scene, int asked_by);

    // What finished loads did: a room switched, or a scene failed (the viewer who chose it is told).
    struct SceneNews {
        std::string room;
        bool switched = false;
        std::string error;  // when the scene could not be loaded
        int asked_by = 0;
    };
    std::vector<SceneNews> collect_loads();

private:
    struct Slot {
        LiveRoom live;
        std::string wanted;  // the scene chosen last
        int wanted_by = 0;
    };
    struct Load {
        std::thread thread;
        std::atomic<bool> done{false};
        Expected<std::shared_ptr<const LoadedScene>> result{Error{"not loaded yet"}};
    };
    void start_load(const std::string& scene);
    void show(Slot& slot, const std::string& scene, std::shared_ptr<const LoadedScene> loaded);

    SceneCatalog& catalog_;
    std::string default_id_;
    std::shared_ptr<const LoadedScene> default_scene_;
    Limits limits_;
    std::map<std::string, Slot> rooms_;
    std::map<std::string, std::unique_ptr<Load>> loads_;  // by scene id: one at a time each
};

}  // namespace bolyai
