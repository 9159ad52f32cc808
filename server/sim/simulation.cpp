#include "sim/simulation.h"

#include <cmath>

namespace bolyai {

Simulation::Simulation(const Scene& scene, const BodySpace& space)
    : Simulation(scene, space, space.start()) {}

Simulation::Simulation(const Scene& scene, const BodySpace& space, const BodyState& start, double start_time)
    : scene_(scene), space_(space), body_(start), time_(start_time) {}

bool Simulation::moving() const { return glm::length(held_direction()) > 0; }

glm::dvec3 Simulation::held_direction() const {
    // Body frame: x right, -z forward.
    glm::dvec3 d(double(held_[3]) - double(held_[1]), 0, double(held_[2]) - double(held_[0]));
    return glm::length(d) > 0 ? glm::normalize(d) : d;
}

void Simulation::apply(const InputEvent& event) {
    switch (event.type) {
        case InputEvent::Type::Key: {
            const char keys[4] = {'w', 'a', 's', 'd'};
            for (int k = 0; k < 4; ++k)
                if (keys[k] == event.key) held_[k] = event.down;
            break;
        }
        case InputEvent::Type::Mouse:
            // Pointer moving right turns right (negative yaw); moving down looks down.
            space_.turn(body_, -event.dx * kMouseDegreesPerCount, -event.dy * kMouseDegreesPerCount);
            break;
        case InputEvent::Type::Mode:
            body_.mode = event.mode;
            break;
        case InputEvent::Type::Reset: {
            MoveMode mode = body_.mode;
            body_ = space_.start();
            body_.mode = mode;
            break;
        }
    }
}

void Simulation::place(const BodyState& body) {
    MoveMode mode = body_.mode;
    body_ = body;
    body_.mode = mode;
}

void Simulation::advance_to(double time) {
    double dt = time - time_;
    if (dt <= 0) return;
    glm::dvec3 direction = held_direction();
    if (glm::length(direction) > 0) {
        MoveResult moved = space_.move(body_, direction, scene_.walk_speed * dt);
        for (const Crossing& crossing : moved.crossings) crossings_.push_back({time_ + crossing.fraction * dt, crossing});
    }
    time_ = time;
}

Simulation replay(const Scene& scene, const BodySpace& space, const std::vector<InputEvent>& events, double tick_hz,
                  double until, const BodyState* start) {
    Simulation simulation = start ? Simulation(scene, space, *start) : Simulation(scene, space);
    if (until < 0) until = events.empty() ? 0 : events.back().time;
    const double tick = 1 / tick_hz;
    std::size_t next = 0;
    // Tick boundaries are whole multiples of the tick, so no rounding drifts over a long replay.
    for (long k = 1;; ++k) {
        double tick_end = std::min(until, double(k) * tick);
        while (next < events.size() && events[next].time <= tick_end) {
            simulation.advance_to(events[next].time);
            simulation.apply(events[next++]);
        }
        simulation.advance_to(tick_end);
        if (tick_end >= until) break;
    }
    return simulation;
}

}  // namespace bolyai
