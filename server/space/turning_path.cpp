// A light path inside rotating regions (SPEC 3.4): the state of a flying body looking along it
// turns as the body's would, and the path follows the curve that makes, in chords.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "space/coincident.h"
#include "space/ray_path.h"

namespace bolyai {
namespace {

// Where regions turn the frame about different axes of its own, the steps a chord's end is found
// in turn by at most this much: the ends' error grows with the fourth power of the step, two
// pixels at 5 degrees over 700-unit paths, an eighth of one at 2.5.
const double kMaxTurnPerStep = glm::radians(2.5);

// The cosine and sine of an angle of a chord (at most some 20 degrees), by their series to the
// ninth power, whose relative error there is below 1e-11: far cheaper than the library's, which
// every chord of every pixel would otherwise spend most of its time in.
std::pair<double, double> cos_sin(double angle) {
    if (std::abs(angle) > 0.4) return {std::cos(angle), std::sin(angle)};
    const double a2 = angle * angle;
    const double cos = 1 - a2 * (1.0 / 2) * (1 - a2 * (1.0 / 12) * (1 - a2 * (1.0 / 30) * (1 - a2 * (1.0 / 56))));
    const double sin = angle * (1 - a2 * (1.0 / 6) * (1 - a2 * (1.0 / 20) * (1 - a2 * (1.0 / 42) * (1 - a2 * (1.0 / 72)))));
    return {cos, sin};
}

// A direction turning about a fixed axis by theta from where it is now: d(theta) = on_axis +
// across cos theta + aside sin theta, and theta' per unit of length likewise.
struct TurningDirection {
    glm::dvec3 on_axis, across, aside;
    double rate_on_axis, rate_across, rate_aside;
    double rate(double cos, double sin) const { return rate_on_axis + rate_across * cos + rate_aside * sin; }
};

// The way along the curve for a turn of at most max_turn and a length of at most `length`: the
// integral over theta of d / theta' (its length that of 1 / theta'), smooth where theta' keeps its
// sign, by Gauss-Legendre quadrature on five nodes, whose error for such a turn is far below a
// pixel, and no steps.
glm::dvec3 way_about_one_axis(const TurningDirection& d, double length, double max_turn) {
    static constexpr double kNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0, 0.5384693101056831, 0.9061798459386640};
    static constexpr double kWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                           0.2369268850561891};
    const double start_rate = d.rate_on_axis + d.rate_across;  // theta' here
    // The first guess such that the curve's length by the trapezoid rule, from theta' here and at
    // the guess's end, is just below the length asked for: most chords need no other.
    double angle = std::clamp(start_rate * length, -max_turn, max_turn);
    {
        const auto [c, s] = cos_sin(angle);
        const double end_rate = d.rate(c, s);
        if (4 * end_rate * start_rate > start_rate * start_rate) {  // (else the loop halves it first)
            const double trapezoid = angle / 2 * (1 / start_rate + 1 / end_rate);
            if (trapezoid > 0.98 * length) angle *= 0.98 * length / trapezoid;
        }
    }
    for (;;) {
        double along = 0, cosines = 0, sines = 0, slowest = std::numeric_limits<double>::infinity(), fastest = 0;
        for (int i = 0; i < 5; ++i) {
            const auto [c, s] = cos_sin(angle / 2 * (1 + kNodes[i]));
            const double rate = d.rate(c, s);
            slowest = std::min(slowest, rate * start_rate), fastest = std::max(fastest, rate * start_rate);
            const double weight = kWeights[i] / rate;
            along += weight, cosines += weight * c, sines += weight * s;
        }
        // Where theta' nearly stops (the curve straightening out towards a direction the regions
        // do not turn), a shorter turn, until it changes by at most a factor of two; and one whose
        // curve is no longer than the length asked for, which the bounds hold.
        const double arc = angle / 2 * along;
        const bool smooth = slowest > 0 && fastest <= 4 * slowest;
        if (smooth && arc <= length) return angle / 2 * (d.on_axis * along + d.across * cosines + d.aside * sines);
        angle *= smooth ? std::max(0.5, 0.999 * length / arc) : 0.5;
    }
}

// How much more a chord in free space may turn than a traced one: the ends of chords turning 60
// degrees (the default's 20, three times) are the curve's to 1.2e-4 of their length where the
// rate of turning varies fourfold along them (2.7e-5 at 20 degrees; where it varies less, far
// less), a tenth of the default bound's stray per distance.
constexpr double kFreeTurnPerMaxTurn = 3;

}  // namespace

template <typename T>
bool BasicLightPath<T>::cross_rotating_boundary(int region, bool entering, const Vec3<T>& point) {
    const bool was_turning = turning();
    if (was_turning) catch_up_frame();
    if (!entering) {
        turning_.remove(region);
    } else if (!turning_.add(region)) {
        finish(PathEndKind::Exhausted);
        return false;
    }
    if (turning() && !was_turning) looking_ = LookingFrame::along(glm::dvec3(intended_), glm::dvec3(up_)), turned_at_ = glm::dvec3(point);
    if (turning()) settle_turn();
    move_into(region_);
    return true;
}

template <typename T>
void BasicLightPath<T>::settle_turn() {
    TurnAboutOneAxis& turn = one_axis_;
    turn.holds = false;
    const glm::dvec3 body_axis = scene_->regions[turning_.index[0]].rotating.body_axis;
    turn.k = glm::dvec3(0);
    for (int i = 0; i < turning_.count; ++i) {
        const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
        if (rotating.body_axis != body_axis) return;
        turn.k += rotation_rate(rotating) * rotating.axis;
    }
    turn.u = looking_.frame * body_axis;
    turn.start = turned_at_;
    turn.frame = looking_.frame;
    auto split = [&](const glm::dvec3& v, glm::dvec3& on_axis, glm::dvec3& across, glm::dvec3& aside) {
        on_axis = turn.u * glm::dot(turn.u, v), across = v - on_axis, aside = glm::cross(turn.u, v);
    };
    split(looking_.direction(), turn.on_axis, turn.across, turn.aside);
    split(looking_.up(), turn.up_on_axis, turn.up_across, turn.up_aside);
    turn.rate_on_axis = glm::dot(turn.k, turn.on_axis);
    turn.rate_across = glm::dot(turn.k, turn.across);
    turn.rate_aside = glm::dot(turn.k, turn.aside);
    turn.bend = glm::length(glm::cross(body_axis, LookingFrame::looking(looking_.pitch)));
    theta_ = 0, cos_theta_ = 1, sin_theta_ = 0;
    crossing_cap_ = std::numeric_limits<double>::infinity();
    turn.holds = true;
}

template <typename T>
void BasicLightPath<T>::catch_up_frame() {
    if (one_axis_.holds) looking_.frame = glm::normalize(glm::angleAxis(theta_, one_axis_.u) * one_axis_.frame);
}

template <typename T>
void BasicLightPath<T>::turn_to(const Vec3<T>& point) {
    // The turn is the laws' for the axial distance covered (as a body's, chord by chord), so it
    // does not depend on how the way there was cut.
    if (one_axis_.holds) {
        const TurnAboutOneAxis& turn = one_axis_;
        theta_ = glm::dot(turn.k, glm::dvec3(point) - turn.start);
        cos_theta_ = std::cos(theta_), sin_theta_ = std::sin(theta_);
        intended_ = Vec3<T>(turn.on_axis + turn.across * cos_theta_ + turn.aside * sin_theta_);
        up_ = Vec3<T>(turn.up_on_axis + turn.up_across * cos_theta_ + turn.up_aside * sin_theta_);
        turned_at_ = glm::dvec3(point);
        return;
    }
    const glm::dvec3 way = glm::dvec3(point) - turned_at_;
    for (int i = 0; i < turning_.count; ++i) {
        const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
        looking_.frame = turn_after(rotating, looking_.frame, glm::dot(rotating.axis, way));
    }
    turned_at_ = glm::dvec3(point);
    intended_ = Vec3<T>(looking_.direction());
    up_ = Vec3<T>(looking_.up());
}

template <typename T>
double BasicLightPath<T>::free_reach() const {
    const glm::dvec3 from(from_);
    double reach = rays_->free_space().clearance(from);
    for (const Avatar& avatar : avatars_) reach = std::min(reach, glm::distance(from, glm::dvec3(avatar.centre)) - avatar.radius);
    // A free chord ends at least two coincidence reaches from every surface: a traced chord,
    // whose ray reaches one past its end, would not have met one there either, nor would the
    // rounding of the end's coordinates (far below the reach) bring one within it.
    return reach - 2 * coincidence_tolerance(from);
}

template <typename T>
typename BasicLightPath<T>::Chord BasicLightPath<T>::next_chord(double free_reach) const {
    // Where the frame turns about one axis, its constants; the direction and how fast it turns.
    const TurnAboutOneAxis& turn = one_axis_;
    const glm::dvec3 across = turn.across * cos_theta_ + turn.aside * sin_theta_;
    const glm::dvec3 aside = turn.aside * cos_theta_ - turn.across * sin_theta_;
    const double rate_across = turn.rate_across * cos_theta_ + turn.rate_aside * sin_theta_;
    const double rate_aside = turn.rate_aside * cos_theta_ - turn.rate_across * sin_theta_;
    const double start_rate = turn.rate_on_axis + rate_across;  // theta' here

    // Elsewhere, the frame's rate of turning per unit of length along v, in the frame's own axes.
    auto turn_rate_along = [&](const glm::dvec3& v) {
        glm::dvec3 rate(0);
        for (int i = 0; i < turning_.count; ++i) {
            const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
            rate += rotation_rate(rotating) * glm::dot(rotating.axis, v) * rotating.body_axis;
        }
        return rate;
    };
    const glm::dvec3 start = turn.holds ? turn.on_axis + across : looking_.direction();
    const glm::dvec3 rate = turn.holds ? glm::dvec3(0) : turn_rate_along(start);
    const double turn_rate = turn.holds ? std::abs(start_rate) : glm::length(rate);
    // How fast the direction turns: not at all where the frame turns about it (a roll about a
    // path along a tunnel's axis), and then the chord is the path, however long.
    const double curvature =
        turn.holds ? turn_rate * turn.bend : glm::length(glm::cross(rate, LookingFrame::looking(looking_.pitch)));
    if (curvature < 1e-15) return {Vec3<T>(start), std::numeric_limits<T>::infinity(), true, std::numeric_limits<double>::infinity()};
    const double turn_length = chords_.max_turn / turn_rate;
    // A chord of length h strays h^2 curvature / 8 from the curve; the viewer sees its middle
    // from (seen + h/2), where a stray of s (seen + h/2) is allowed: solved for h.
    double length = std::min(turn_length, crossing_cap_);
    // A chord crossing an element where the curve crosses it a stray d away turns what follows
    // by d times the rate of turning: by at most the bound's angle if h^2 curvature / 8 <= that
    // angle / rate.
    double crossing_length = std::numeric_limits<double>::infinity();
    const double s = chords_.max_stray_per_distance;
    if (s > 0) {
        const double seen = double(apparent_) * double(scale_);
        length = std::min(length, (4 * s + std::sqrt(16 * s * s + 32 * curvature * s * seen)) / (2 * curvature));
        crossing_length = std::sqrt(8 * s / (curvature * turn_rate));
    }
    // In free space how far the chord strays does not matter: it goes as far as its end can be
    // found to within a small part of the bound.
    const bool traced = free_reach <= length;
    const double max_turn = traced ? chords_.max_turn : kFreeTurnPerMaxTurn * chords_.max_turn;
    if (!traced) length = std::min(kFreeTurnPerMaxTurn * turn_length, free_reach);
    // The chord from here to where the curve is after that length (its end the curve's to far
    // below a pixel however long the chord; the straight chord strays from the curve between,
    // within the bound): where the regions turn about one axis, in closed form but for the
    // quadrature, else in steps.
    const glm::dvec3 way = turn.holds ? way_about_one_axis({turn.on_axis, across, aside, turn.rate_on_axis, rate_across, rate_aside},
                                                           length, max_turn)
                                      : way_in_steps(length, turn_rate);
    const double chord_length = glm::length(way);
    return {Vec3<T>(way / chord_length), T(chord_length), traced, crossing_length};
}

template <typename T>
glm::dvec3 BasicLightPath<T>::way_in_steps(double length, double turn_rate) const {
    // The curve followed in steps of at most kMaxTurnPerStep, each the secant by the classical
    // Runge-Kutta rule (as a body's chords are found, space/body.cpp).
    auto turned_by = [&](LookingFrame turned, const glm::dvec3& displacement) {
        for (int i = 0; i < turning_.count; ++i) {
            const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
            turned.frame = turn_after(rotating, turned.frame, glm::dot(rotating.axis, displacement));
        }
        return turned;
    };
    const int steps = int(std::ceil(length * turn_rate / kMaxTurnPerStep));
    const double step = length / steps;
    glm::dvec3 way(0);
    LookingFrame along = looking_;
    for (int i = 0; i < steps; ++i) {
        const glm::dvec3 v1 = along.direction(), v2 = turned_by(along, v1 * (step / 2)).direction();
        const glm::dvec3 v3 = turned_by(along, v2 * (step / 2)).direction(), v4 = turned_by(along, v3 * step).direction();
        const glm::dvec3 secant = step * (v1 + 2.0 * v2 + 2.0 * v3 + v4) / 6.0;
        way += secant;
        along = turned_by(along, secant);
    }
    return way;
}

template <typename T>
void BasicLightPath<T>::end_chord(T length) {
    if (meets_avatar_before(length)) return;
    // From the point the chord left, not from its ray's origin (offset off the surface there).
    const Vec3<T> point = from_ + velocity_ * length;
    cover(glm::length(point - from_));
    turn_to(point);
    note(PathEvent::Kind::Chord, point);
    from_ = origin_ = point;  // in open space: no surface to step off
    skip_geometry_ = RTC_INVALID_GEOMETRY_ID;
}

template bool BasicLightPath<float>::cross_rotating_boundary(int, bool, const Vec3<float>&);
template bool BasicLightPath<double>::cross_rotating_boundary(int, bool, const Vec3<double>&);
template void BasicLightPath<float>::turn_to(const Vec3<float>&);
template void BasicLightPath<double>::turn_to(const Vec3<double>&);
template BasicLightPath<float>::Chord BasicLightPath<float>::next_chord(double) const;
template BasicLightPath<double>::Chord BasicLightPath<double>::next_chord(double) const;
template double BasicLightPath<float>::free_reach() const;
template double BasicLightPath<double>::free_reach() const;
template void BasicLightPath<float>::settle_turn();
template void BasicLightPath<double>::settle_turn();
template void BasicLightPath<float>::catch_up_frame();
template void BasicLightPath<double>::catch_up_frame();
template glm::dvec3 BasicLightPath<float>::way_in_steps(double, double) const;
template glm::dvec3 BasicLightPath<double>::way_in_steps(double, double) const;
template void BasicLightPath<float>::end_chord(float);
template void BasicLightPath<double>::end_chord(double);

}  // namespace bolyai
