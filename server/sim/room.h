// A room: one running scene and the bodies of the viewers in it, simulated together at a fixed
// tick. Input is queued as it arrives and applied in sequence order at the next tick.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "space/world.h"
#include "sim/simulation.h"
#include "space/ray_path.h"

namespace bolyai {

// A viewer's colour (linear), for its avatar and its name in the room's list: hues apart by the
// golden angle, so that any number of viewers look distinct.
glm::vec3 viewer_colour(int viewer);

class Room {
public:
    Room(std::string name, std::shared_ptr<const World> world);

    const std::string& name() const { return name_; }
    const World& world() const { return *world_; }
    const std::string& scene_id() const { return scene_id_; }
    void set_scene_id(std::string id) { scene_id_ = std::move(id); }
    double time() const { return time_; }

    void add(int viewer);
    void remove(int viewer);
    bool contains(int viewer) const { return viewers_.count(viewer) != 0; }
    std::size_t size() const { return viewers_.size(); }
    std::vector<int> viewer_ids() const;

    void queue_input(int viewer, std::uint32_t seq, std::vector<InputEvent> events);
    void reset(int viewer);
    // Moves the viewer's body to `eye` (scene coordinates) facing yaw and pitch, as a shared link
    // asks; false, and nothing moves, if the body would cut into a solid's surface there (one
    // wholly inside a thick solid is not told apart: the scenes' solids are walls and boxes a
    // link made by walking cannot be inside).
    bool place(int viewer, const glm::dvec3& eye, double yaw_deg, double pitch_deg);
    // Every body starts again at the new scene's start pose.
    void switch_scene(std::shared_ptr<const World> world, std::string id);

    // Applies queued input and moves every body on to the given time.
    void tick(double time);

    const BodyState& body(int viewer) const { return viewers_.at(viewer).simulation->body(); }
    std::uint32_t last_input_seq(int viewer) const { return viewers_.at(viewer).last_seq; }
    // Whether the body moved, turned or was reset since the last call for it.
    bool take_changed(int viewer);
    // Whether any body in the room changed, joined or left in the last tick (avatars may need
    // redrawing).
    bool any_changed_last_tick() const { return any_changed_; }
    // The other viewers' bodies as spheres, each in its own colour, with a pale nose where it looks.
    std::vector<Avatar> avatars_seen_by(int viewer) const;

private:
    struct Member {
        std::unique_ptr<Simulation> simulation;
        std::deque<InputEvent> pending;
        std::uint32_t last_seq = 0, pending_seq = 0;
        bool changed = true;
    };
    std::unique_ptr<Simulation> start_simulation() const;

    std::string name_, scene_id_;
    std::shared_ptr<const World> world_;
    std::map<int, Member> viewers_;
    double time_ = 0;
    bool any_changed_ = false;
    bool members_changed_ = false;  // someone joined or left since the last tick
};

}  // namespace bolyai
