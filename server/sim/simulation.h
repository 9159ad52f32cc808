// One viewer's body under input: held keys move it at the scene's walking speed (scaled by the
// body's size), mouse deltas turn it, all through BodySpace. Movement between two instants is
// one transport call, so the result does not depend on how time is cut into ticks.
#pragma once

#include <string>
#include <vector>

#include "sim/input.h"
#include "space/body.h"

namespace bolyai {

// Degrees of turn per pointer-lock count.
constexpr double kMouseDegreesPerCount = 0.1;

struct TimedCrossing {
    double time;
    Crossing crossing;
};

class Simulation {
public:
    Simulation(const Scene& scene, const BodySpace& space);
    Simulation(const Scene& scene, const BodySpace& space, const BodyState& start, double start_time = 0);

    void apply(const InputEvent& event);  // at the current time
    void place(const BodyState& body);    // moved there as it is, keeping its mode
    void advance_to(double time);         // moves with the keys held now
    bool moving() const;                  // a movement key is held

    const BodyState& body() const { return body_; }
    double time() const { return time_; }
    const std::vector<TimedCrossing>& crossings() const { return crossings_; }

private:
    glm::dvec3 held_direction() const;

    const Scene& scene_;
    const BodySpace& space_;
    BodyState body_;
    double time_ = 0;
    bool held_[4] = {};  // w a s d
    std::vector<TimedCrossing> crossings_;
};

// Replays events at a fixed tick rate until the given time (default: the last event's), from the
// scene's start pose or the given body.
Simulation replay(const Scene& scene, const BodySpace& space, const std::vector<InputEvent>& events, double tick_hz,
                  double until = -1, const BodyState* start = nullptr);

}  // namespace bolyai
