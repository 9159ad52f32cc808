#include "sim/room.h"

#include <cmath>

namespace bolyai {
namespace {

bool same_state(const BodyState& a, const BodyState& b) {
    return a.eye == b.eye && a.frame == b.frame && a.pitch_deg == b.pitch_deg && a.scale == b.scale;
}

}  // namespace

glm::vec3 viewer_colour(int viewer) {
    double hue = std::fmod(viewer * 0.618033988749895, 1.0) * 6;
    int sector = int(hue);
    float f = float(hue - sector), q = 1 - f;
    const glm::vec3 colours[6] = {{1, f, 0}, {q, 1, 0}, {0, 1, f}, {0, q, 1}, {f, 0, 1}, {1, 0, q}};
    return 0.15f + 0.7f * colours[sector % 6];
}

Room::Room(std::string name, std::shared_ptr<const World> world) : name_(std::move(name)), world_(std::move(world)) {}

std::unique_ptr<Simulation> Room::start_simulation() const {
    return std::make_unique<Simulation>(world_->scene, world_->bodies, world_->bodies.start(), time_);
}

void Room::add(int viewer) {
    viewers_[viewer].simulation = start_simulation();
    members_changed_ = true;  // a new avatar in the others' views
}

void Room::remove(int viewer) {
    viewers_.erase(viewer);
    members_changed_ = true;  // its avatar disappears from the others' views
}

std::vector<int> Room::viewer_ids() const {
    std::vector<int> ids;
    for (const auto& [id, member] : viewers_) ids.push_back(id);
    return ids;
}

void Room::queue_input(int viewer, std::uint32_t seq, std::vector<InputEvent> events) {
    Member& member = viewers_.at(viewer);
    for (auto& event : events) member.pending.push_back(event);
    member.pending_seq = std::max(member.pending_seq, seq);
}

void Room::reset(int viewer) {
    Member& member = viewers_.at(viewer);
    MoveMode mode = member.simulation->body().mode;
    InputEvent reset{InputEvent::Type::Reset};
    member.simulation->apply(reset);
    InputEvent keep_mode{InputEvent::Type::Mode};
    keep_mode.mode = mode;
    member.simulation->apply(keep_mode);
    member.changed = true;
}

bool Room::place(int viewer, const glm::dvec3& eye, double yaw_deg, double pitch_deg) {
    Member& member = viewers_.at(viewer);
    BodyState body = world_->bodies.at(eye, yaw_deg, pitch_deg);
    if (world_->bodies.overlaps_solid(body.eye, world_->bodies.radius(body))) return false;
    member.simulation->place(body);
    member.changed = true;
    return true;
}

void Room::switch_scene(std::shared_ptr<const World> world, std::string id) {
    world_ = std::move(world);
    scene_id_ = std::move(id);
    for (auto& [viewer, member] : viewers_) {
        member.simulation = start_simulation();
        member.pending.clear();
        member.changed = true;
    }
    members_changed_ = true;
}

void Room::tick(double time) {
    any_changed_ = members_changed_;
    members_changed_ = false;
    for (auto& [viewer, member] : viewers_) {
        BodyState before = member.simulation->body();
        while (!member.pending.empty()) {
            member.simulation->apply(member.pending.front());
            member.pending.pop_front();
        }
        member.last_seq = member.pending_seq;
        member.simulation->advance_to(time);
        if (!same_state(before, member.simulation->body())) member.changed = any_changed_ = true;
    }
    time_ = time;
}

bool Room::take_changed(int viewer) {
    Member& member = viewers_.at(viewer);
    bool changed = member.changed;
    member.changed = false;
    return changed;
}

std::vector<Avatar> Room::avatars_seen_by(int viewer) const {
    std::vector<Avatar> avatars;
    for (const auto& [id, member] : viewers_) {
        if (id == viewer) continue;
        const BodyState& body = member.simulation->body();
        const double radius = world_->scene.body_radius * body.scale;
        avatars.push_back({glm::vec3(body.eye), float(radius), viewer_colour(id)});
        // A pale nose where it looks, half out of the body, so that others see which way it faces.
        const glm::dvec3 facing = body.view() * glm::dvec3(0, 0, -1);
        avatars.push_back({glm::vec3(body.eye + facing * radius), float(0.45 * radius), glm::vec3(0.9f)});
    }
    return avatars;
}

}  // namespace bolyai
