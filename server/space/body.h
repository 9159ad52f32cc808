// Bodies: a viewer's eye with its frame, pitch and scale, moved through the space by the same
// element laws as light (space/laws.h), in double precision, as a sphere of radius r0*s that
// slides along solids and never passes through them.
#pragma once

#include <limits>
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
                                      const ElementTriangle* skip) const;
    struct Slide {
        glm::dvec3 velocity;
        bool round_a_feature;  // sliding round an edge or corner, whose normal turns as it goes
        // World distance along velocity after which a face slid along ends (infinity: none).
        double release = std::numeric_limits<double>::infinity();
    };
    Slide slide_along_contacts(const glm::dvec3& centre, double radius, glm::dvec3 velocity) const;
    std::optional<SweepHit> first_contact(const glm::dvec3& centre, const glm::dvec3& direction, double length,
                                          double radius) const;
    std::vector<Triangle> solids_near(const glm::dvec3& centre, double reach) const;
    void refresh_memberships(BodyState& body) const;

    const Scene& scene_;
    const RayScene& rays_;
    std::vector<ElementTriangle> elements_;
};

}  // namespace bolyai
