// Bodies: a viewer's eye with its frame, pitch and scale, moved through the space by the same
// element laws as light (space/laws.h), in double precision, as a sphere of radius r0*s that
// slides along solids and never passes through them.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/scene.h"
#include "space/ray_scene.h"
#include "space/sweep.h"

namespace bolyai {

enum class MoveMode { Walk, Fly };

struct BodyState {
    glm::dvec3 eye{0};
    glm::dquat frame{1, 0, 0, 0};  // the body frame without pitch: yaw, roll and region turns
    double pitch_deg = 0;           // about the frame's right axis, within +-89.9
    double scale = 1;
    MoveMode mode = MoveMode::Walk;
    int warped_region = -1;         // tracked by crossings
    std::vector<int> body_regions;  // scaling and rotating regions containing the eye, ditto
    // The portals' and regions' triangles (BodySpace's list) the eye lies on, crossed already:
    // not crossed again until it has moved off them, however the move is cut into ticks.
    std::vector<int> standing_on;

    glm::dquat view() const;        // frame turned by pitch: what the camera uses
};

struct Crossing {
    enum class Kind { Portal, EnterRegion, LeaveRegion } kind;
    int index;        // into Scene::portals or Scene::regions
    double fraction;  // how far through the move it happened, 0..1
};

// Why a move ended early, if it did.
enum class MoveStop { None, Ceiling, BlockedExit, EventLimit };

struct MoveResult {
    std::vector<Crossing> crossings;
    MoveStop stop = MoveStop::None;
};

class BodySpace {
public:
    // Both must outlive the body space.
    BodySpace(const Scene& scene, const RayScene& rays);

    // The scene's start pose, with region memberships found by point tests.
    BodyState start() const;
    // A body at the given pose (degrees), memberships likewise.
    BodyState at(const glm::dvec3& eye, double yaw_deg, double pitch_deg) const;
    double radius(const BodyState& body) const { return scene_.body_radius * body.scale; }

    // Mouse look: yaw about the frame's up axis, pitch clamped to +-89.9 degrees.
    void turn(BodyState& body, double yaw_deg, double pitch_deg) const;
    // Moves the body by distance in its own length unit (world distance = scale * distance outside
    // regions) along local_direction, a unit vector in the body frame (walk: its horizontal part,
    // x right, -z forward; fly: turned by pitch too). Crossings are reported in order.
    MoveResult move(BodyState& body, const glm::dvec3& local_direction, double distance) const;

    // Whether a sphere overlaps solid geometry (used for spawning and exits).
    bool overlaps_solid(const glm::dvec3& centre, double radius) const;

private:
    struct ElementTriangle {
        Triangle triangle;
        glm::dvec3 normal;  // unit, counter-clockwise
        SurfaceKind kind;   // Portal or Region
        int index;          // portal or region
        int primitive;
    };
    struct ElementHit {
        double t;
        const ElementTriangle* element;
    };
    ElementHit first_element_crossing(const glm::dvec3& from, const glm::dvec3& direction, double length,
                                      const std::vector<int>& skip) const;
    struct Slide {
        glm::dvec3 velocity;
        bool round_a_feature;  // sliding round an edge or corner, whose normal turns as it goes
        // World distance along velocity after which a face slid along ends (infinity: none).
        double release = std::numeric_limits<double>::infinity();
        bool free = true;  // nothing touched
    };
    Slide slide_along_contacts(const glm::dvec3& centre, double radius, glm::dvec3 velocity) const;
    std::optional<SweepHit> first_contact(const glm::dvec3& centre, const glm::dvec3& direction, double length,
                                          double radius) const;
    std::vector<Triangle> solids_near(const glm::dvec3& centre, double reach) const;
    void refresh_memberships(BodyState& body) const;

    // A straight piece of a move: along the unit direction, world length per own unit at unit
    // scale speed, the scale changing as exp(log_scale_rate * world distance).
    struct Chord {
        glm::dvec3 direction;
        double speed, log_scale_rate, length;
        bool partial;        // the move goes on after it
        double own = 0;      // a curve's secant: the own distance along the curve it spans
    };
    // World velocity per unit of own distance at unit scale: the warp applied to the intended
    // direction local (in the body frame).
    glm::dvec3 velocity_for(const BodyState& body, const glm::dvec3& local) const;
    // The scale and turn laws of the body's regions for a straight world distance along direction.
    void apply_region_laws(BodyState& body, const glm::dvec3& direction, double distance) const;
    double log_scale_rate(const BodyState& body, const glm::dvec3& direction) const;
    Chord next_chord(const BodyState& body, const glm::dvec3& local, const Slide& slide, double remaining) const;
    // Turning, the secant of the curve the body follows for own distance own.
    Chord secant(const BodyState& body, const glm::dvec3& local, const Slide& slide, double own) const;
    // The secant ending where the curve meets the plane of the triangle, which the chord's
    // secant meets after world distance t: the curve, not its secant, crosses there.
    Chord secant_to(const BodyState& body, const glm::dvec3& local, const Slide& slide, const Chord& chord, double t,
                    const Triangle& triangle) const;
    // Where along the chord the body's eye is after world distance l: in walk mode the eye rides
    // s * eye height above the feet, so it rises and falls with the scale.
    glm::dvec3 eye_along(const BodyState& body, const Chord& chord, double l) const;
    void advance(BodyState& body, const Chord& chord, double l) const;
    std::optional<double> first_scaling_contact(const BodyState& body, const Chord& chord) const;
    std::optional<double> ceiling_distance(const BodyState& body, const Chord& chord) const;
    // The crossings of what lies at the crossed triangle, in order; false where the move stops
    // (the exit has no room).
    bool cross(BodyState& body, const ElementTriangle& crossed, const glm::dvec3& point, const glm::dvec3& direction,
               double fraction, MoveResult& result) const;
    bool exit_has_room(const BodyState& exited) const;
    // Memberships where the body goes on from the point along direction (coincident.h).
    void memberships_beyond(BodyState& body, const glm::dvec3& direction) const;

    const Scene& scene_;
    const RayScene& rays_;
    std::vector<ElementTriangle> elements_;
    std::vector<std::vector<int>> coplanar_;  // per element triangle, others' that may lie on it
};

}  // namespace bolyai
