// A light path inside rotating regions (SPEC 3.4): the state of a flying body looking along it
// turns as the body's would, and the path follows the curve that makes, in chords.
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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

}  // namespace

template <typename T>
bool BasicLightPath<T>::cross_rotating_boundary(int region, bool entering, const Vec3<T>& point) {
    const bool was_turning = turning();
    if (!entering) {
        turning_.remove(region);
    } else if (!turning_.add(region)) {
        finish(PathEndKind::Exhausted);
        return false;
    }
    if (turning() && !was_turning) looking_ = LookingFrame::along(glm::dvec3(intended_), glm::dvec3(up_)), turned_at_ = glm::dvec3(point);
    move_into(region_);
    return true;
}

template <typename T>
void BasicLightPath<T>::turn_to(const Vec3<T>& point) {
    // The turn is the laws' for the axial distance covered (as a body's, chord by chord), so it
    // does not depend on how the way there was cut.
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
typename BasicLightPath<T>::Chord BasicLightPath<T>::next_chord() const {
    // The frame's rate of turning per unit of length along v, in the frame's own axes.
    auto turn_rate_along = [&](const glm::dvec3& v) {
        glm::dvec3 rate(0);
        for (int i = 0; i < turning_.count; ++i) {
            const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
            rate += rotation_rate(rotating) * glm::dot(rotating.axis, v) * rotating.body_axis;
        }
        return rate;
    };
    const glm::dvec3 start = looking_.direction();
    const glm::dvec3 rate = turn_rate_along(start);
    // How fast the direction turns: not at all where the frame turns about it (a roll about a
    // path along a tunnel's axis), and then the chord is the path, however long.
    const double curvature = glm::length(glm::cross(rate, LookingFrame::looking(looking_.pitch)));
    if (curvature < 1e-15) return {Vec3<T>(start), std::numeric_limits<T>::infinity()};
    double length = chords_.max_turn / glm::length(rate);
    // A chord of length h strays h^2 curvature / 8 from the curve; the viewer sees its middle
    // from (seen + h/2), where a stray of s (seen + h/2) is allowed: solved for h.
    const double s = chords_.max_stray_per_distance;
    if (s > 0) {
        const double seen = double(apparent_) * double(scale_);
        length = std::min(length, (4 * s + std::sqrt(16 * s * s + 32 * curvature * s * seen)) / (2 * curvature));
    }
    // The chord from here to where the curve is after that length: the curve followed in steps
    // of at most kMaxTurnPerStep, each the secant by the classical Runge-Kutta rule (as a body's
    // chords are found, space/body.cpp), so that the chord's end is the curve's to far below a
    // pixel however long the chord (the straight chord strays from the curve between, within
    // the bound).
    glm::dvec3 way(0);
    const RotatingRegion& first = scene_->regions[turning_.index[0]].rotating;
    bool one_axis = true;
    glm::dvec3 k(0);
    for (int i = 0; i < turning_.count; ++i) {
        const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
        one_axis = one_axis && rotating.body_axis == first.body_axis;
        k += rotation_rate(rotating) * rotating.axis;
    }
    if (one_axis) {
        // Regions that all turn the frame about one axis b of its own (any one region, scene 8's
        // two) turn the direction about the fixed world axis u = frame b, by theta = k . way (k
        // their axes weighted by their rates): d(theta) = on_axis + across cos theta + aside
        // sin theta, and theta' = k . d(theta) per unit of length. So the chord's way is the
        // integral over theta of d / theta', smooth where theta' keeps its sign: Gauss-Legendre
        // quadrature on five nodes, whose error for the chord's turn of at most max_turn is far
        // below a pixel, and no steps.
        const glm::dvec3 u = looking_.frame * first.body_axis;
        const glm::dvec3 on_axis = u * glm::dot(u, start), across = start - on_axis, aside = glm::cross(u, start);
        const double rate_on = glm::dot(k, on_axis), rate_across = glm::dot(k, across), rate_aside = glm::dot(k, aside);
        static constexpr double kNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0, 0.5384693101056831, 0.9061798459386640};
        static constexpr double kWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                               0.2369268850561891};
        const double start_rate = rate_on + rate_across;  // theta' at theta = 0
        double turn = std::clamp(start_rate * length, -chords_.max_turn, chords_.max_turn);
        for (;;) {
            way = glm::dvec3(0);
            double slowest = std::numeric_limits<double>::infinity(), fastest = 0;
            for (int i = 0; i < 5; ++i) {
                const auto [c, s] = cos_sin(turn / 2 * (1 + kNodes[i]));
                const double rate = rate_on + rate_across * c + rate_aside * s;
                slowest = std::min(slowest, rate * start_rate), fastest = std::max(fastest, rate * start_rate);
                way += (kWeights[i] / rate) * (on_axis + across * c + aside * s);
            }
            way *= turn / 2;
            // Where theta' nearly stops (the curve straightening out towards a direction the
            // regions do not turn), a shorter turn, until it changes by at most a factor of two.
            if (slowest > 0 && fastest <= 4 * slowest) break;
            turn /= 2;
        }
    } else {
        auto turned_by = [&](LookingFrame turned, const glm::dvec3& displacement) {
            for (int i = 0; i < turning_.count; ++i) {
                const RotatingRegion& rotating = scene_->regions[turning_.index[i]].rotating;
                turned.frame = turn_after(rotating, turned.frame, glm::dot(rotating.axis, displacement));
            }
            return turned;
        };
        const int steps = int(std::ceil(length * glm::length(rate) / kMaxTurnPerStep));
        const double step = length / steps;
        LookingFrame along = looking_;
        for (int i = 0; i < steps; ++i) {
            const glm::dvec3 v1 = along.direction(), v2 = turned_by(along, v1 * (step / 2)).direction();
            const glm::dvec3 v3 = turned_by(along, v2 * (step / 2)).direction(), v4 = turned_by(along, v3 * step).direction();
            const glm::dvec3 secant = step * (v1 + 2.0 * v2 + 2.0 * v3 + v4) / 6.0;
            way += secant;
            along = turned_by(along, secant);
        }
    }
    const double chord_length = glm::length(way);
    return {Vec3<T>(way / chord_length), T(chord_length)};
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
template BasicLightPath<float>::Chord BasicLightPath<float>::next_chord() const;
template BasicLightPath<double>::Chord BasicLightPath<double>::next_chord() const;
template void BasicLightPath<float>::end_chord(float);
template void BasicLightPath<double>::end_chord(double);

}  // namespace bolyai
