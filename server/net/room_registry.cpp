#include "net/room_registry.h"

namespace bolyai {

LiveRoom::LiveRoom(std::string name, std::shared_ptr<const LoadedScene> shown, std::string scene_id, double now)
    : room(std::move(name), world_of(shown)), scene(std::move(shown)) {
    room.set_scene_id(std::move(scene_id));
    room.tick(now);
}

RoomRegistry::RoomRegistry(SceneCatalog& catalog, std::string default_id, std::shared_ptr<const LoadedScene> default_scene,
                           Limits limits)
    : catalog_(catalog), default_id_(std::move(default_id)), default_scene_(std::move(default_scene)), limits_(limits) {}

RoomRegistry::~RoomRegistry() {
    for (auto& [id, load] : loads_) load->thread.join();
}

RoomRegistry::Join RoomRegistry::join(int viewer, const std::string& current, const std::string& name,
                                      const std::string& scene, double now) {
    if (name == current && rooms_.count(name)) return Join::AlreadyThere;
    auto found = rooms_.find(name);
    if (found == rooms_.end() && int(rooms_.size()) >= limits_.max_rooms) return Join::TooManyRooms;
    if (found != rooms_.end() && int(found->second.live.room.size()) >= limits_.max_viewers_per_room) return Join::RoomFull;
    if (!current.empty()) leave(viewer, current);
    found = rooms_.find(name);  // leaving may have erased rooms: look again
    if (found == rooms_.end()) {
        found = rooms_.try_emplace(name, Slot{LiveRoom(name, default_scene_, default_id_, now), default_id_, viewer}).first;
        if (!scene.empty() && scene != default_id_) select_scene(name, scene, viewer);
    }
    found->second.live.room.add(viewer);
    return Join::Joined;
}

bool RoomRegistry::leave(int viewer, const std::string& name) {
    auto found = rooms_.find(name);
    if (found == rooms_.end() || !found->second.live.room.contains(viewer)) return false;
    found->second.live.room.remove(viewer);
    if (found->second.live.room.size() == 0) rooms_.erase(found);
    return true;
}

LiveRoom* RoomRegistry::find(const std::string& name) {
    auto found = rooms_.find(name);
    return found == rooms_.end() ? nullptr : &found->second.live;
}

void RoomRegistry::for_each(const std::function<void(const std::string&, LiveRoom&)>& visit) {
    for (auto& [name, slot] : rooms_) visit(name, slot.live);
}

bool RoomRegistry::select_scene(const std::string& name, const std::string& scene, int asked_by) {
    auto found = rooms_.find(name);
    if (found == rooms_.end()) return false;
    Slot& slot = found->second;
    slot.wanted = scene;
    slot.wanted_by = asked_by;
    if (auto loaded = catalog_.loaded(scene)) {
        show(slot, scene, std::move(loaded));
        return true;
    }
    if (!loads_.count(scene)) start_load(scene);
    return false;
}

void RoomRegistry::start_load(const std::string& scene) {
    auto load = std::make_unique<Load>();
    Load* running = load.get();
    // The thread captures its own load and the catalog (which outlives the registry), never the
    // registry: it is joined before either goes.
    running->thread = std::thread([running, &catalog = catalog_, scene] {
        running->result = catalog.load(scene);
        running->done = true;
    });
    loads_.emplace(scene, std::move(load));
}

void RoomRegistry::show(Slot& slot, const std::string& scene, std::shared_ptr<const LoadedScene> loaded) {
    slot.live.room.switch_scene(world_of(loaded), scene);
    slot.live.scene = std::move(loaded);
    slot.live.scene_chosen_by = slot.wanted_by;
}

std::vector<RoomRegistry::SceneNews> RoomRegistry::collect_loads() {
    std::vector<SceneNews> news;
    for (auto load = loads_.begin(); load != loads_.end();) {
        if (!load->second->done) {
            ++load;
            continue;
        }
        load->second->thread.join();
        const std::string& scene = load->first;
        const auto& result = load->second->result;
        for (auto& [name, slot] : rooms_) {
            if (slot.wanted != scene) continue;
            if (result) {
                show(slot, scene, result.value());
                news.push_back({name, true, "", slot.wanted_by});
            } else {
                news.push_back({name, false, result.error(), slot.wanted_by});
                slot.wanted = slot.live.room.scene_id();  // the room keeps what it shows
            }
        }
        load = loads_.erase(load);
    }
    return news;
}

}  // namespace bolyai
