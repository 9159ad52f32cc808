#include "space/body.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/mesh.h"
#include "space/laws.h"
#include "space/ray_path.h"

namespace bolyai {
namespace {

// Inside a rotating region the body's heading turns as it goes, so its path curves. It is
// followed in chords that turn the body by at most this much, each taken along the direction
// at its middle (the midpoint rule: the path's error shrinks with the square of the step).
const double kMaxTurnPerStep = glm::radians(0.01);
// Inside a scaling region the sphere grows or shrinks along a chord; it is swept with its larger
// radius, so chords are cut where the scale has changed by 1%, keeping that margin small.
const double kMaxLogScalePerChord = std::log(1.01);
// Contacts and crossings within one move: far more than any tick meets, and a bound on what
// degenerate geometry could make of it. (Chords are not counted: each one makes progress of
// at least a fixed fraction of the body's size or of a region's turning length.)
constexpr int kEventLimit = 4096;
// A sphere stops this fraction of its radius short of a contact, more than the rounding of the
// contact computation, so the next sweep starts outside the solid.
constexpr double kSkin = 1e-9;
// Solids within this fraction of the radius beyond touching count as touching: it covers the
// skin, and the drift off an edge that a chord of kMaxSlideAnglePerChord makes (r*angle^2/2).
constexpr double kTouchingBand = 1e-5;
// Sliding round an edge or corner follows a curve (the centre keeps its distance from the
// feature); like turning, it is taken in chords of at most this angle about the feature.
const double kMaxSlideAnglePerChord = glm::radians(0.1);

glm::dvec3 up_of(const glm::dquat& frame) { return frame * glm::dvec3(0, 1, 0); }

Triangle triangle_of(const TriangleMesh& mesh, std::size_t t) {
    const auto& tri = mesh.triangles[t];
    return {glm::dvec3(mesh.positions[tri.x]), glm::dvec3(mesh.positions[tri.y]), glm::dvec3(mesh.positions[tri.z])};
}

struct NearbySolids {
    const RayScene* rays;
    std::vector<Triangle>* out;
};

bool collect_solid(RTCPointQueryFunctionArguments* args) {
    auto* nearby = static_cast<NearbySolids*>(args->userPtr);
    const Surface& surface = nearby->rays->surface(args->geomID);
    if (surface.kind == SurfaceKind::Object) nearby->out->push_back(triangle_of(*surface.mesh, args->primID));
    return false;  // the query sphere stays as it is
}

}  // namespace

glm::dquat BodyState::view() const {
    return glm::normalize(frame * glm::angleAxis(glm::radians(pitch_deg), glm::dvec3(1, 0, 0)));
}

BodySpace::BodySpace(const Scene& scene, const RayScene& rays) : scene_(scene), rays_(rays) {
    auto add = [&](const TriangleMesh& mesh, SurfaceKind kind, int index) {
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            Triangle triangle = triangle_of(mesh, t);
            glm::dvec3 normal = glm::normalize(glm::cross(triangle.b - triangle.a, triangle.c - triangle.a));
            elements_.push_back({triangle, normal, kind, index, int(t)});
        }
    };
    for (std::size_t p = 0; p < scene.portals.size(); ++p) add(scene.portals[p].mesh, SurfaceKind::Portal, int(p));
    for (std::size_t r = 0; r < scene.regions.size(); ++r) add(scene.regions[r].mesh, SurfaceKind::Region, int(r));
}

BodyState BodySpace::start() const { return at(scene_.start.position, scene_.start.yaw_deg, scene_.start.pitch_deg); }

BodyState BodySpace::at(const glm::dvec3& eye, double yaw_deg, double pitch_deg) const {
    BodyState body;
    body.eye = eye;
    body.frame = glm::angleAxis(glm::radians(yaw_deg), glm::dvec3(0, 1, 0));
    body.pitch_deg = std::clamp(pitch_deg, -89.9, 89.9);
    refresh_memberships(body);
    return body;
}

void BodySpace::refresh_memberships(BodyState& body) const {
    glm::vec3 eye(body.eye);
    body.warped_region = warped_region_at(scene_, eye);
    body.body_regions.clear();
    for (std::size_t r = 0; r < scene_.regions.size(); ++r)
        if (!scene_.regions[r].affects_rays() && point_inside_closed(eye, scene_.regions[r].mesh))
            body.body_regions.push_back(int(r));
}

void BodySpace::turn(BodyState& body, double yaw_deg, double pitch_deg) const {
    body.frame = glm::normalize(body.frame * glm::angleAxis(glm::radians(yaw_deg), glm::dvec3(0, 1, 0)));
    body.pitch_deg = std::clamp(body.pitch_deg + pitch_deg, -89.9, 89.9);
}

std::vector<Triangle> BodySpace::solids_near(const glm::dvec3& centre, double reach) const {
    std::vector<Triangle> found;
    NearbySolids nearby{&rays_, &found};
    RTCPointQuery query{};
    query.x = float(centre.x), query.y = float(centre.y), query.z = float(centre.z);
    // Float rounding of the centre is at most 2^-24 of its size; widen the sphere by far more.
    query.radius = float(reach + 1e-5 * (glm::length(centre) + reach));
    query.time = 0;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(rays_.handle(), &query, &context, collect_solid, &nearby);
    return found;
}

bool BodySpace::overlaps_solid(const glm::dvec3& centre, double radius) const {
    for (const Triangle& triangle : solids_near(centre, radius))
        if (glm::length(closest_point_on_triangle(centre, triangle) - centre) < radius) return true;
    return false;
}

std::optional<SweepHit> BodySpace::first_contact(const glm::dvec3& centre, const glm::dvec3& direction, double length,
                                                 double radius) const {
    std::optional<SweepHit> first;
    for (const Triangle& triangle : solids_near(centre + direction * (length / 2), length / 2 + radius)) {
        auto hit = sweep_sphere_triangle(centre, direction, length, radius, triangle);
        if (hit && (!first || hit->t < first->t)) first = hit;
    }
    return first;
}

BodySpace::ElementHit BodySpace::first_element_crossing(const glm::dvec3& from, const glm::dvec3& direction,
                                                        double length, const ElementTriangle* skip) const {
    ElementHit first{std::numeric_limits<double>::infinity(), nullptr};
    for (const ElementTriangle& element : elements_) {
        if (&element == skip) continue;
        if (auto t = ray_triangle(from, direction, element.triangle, 0, std::min(length, first.t)))
            if (*t < first.t) first = {*t, &element};
    }
    return first;
}

namespace {

// How far the point p (on the triangle's plane, or near it) can move along the unit direction
// n, parallel to that plane, before its projection leaves the triangle; 0 if it is leaving.
double distance_to_leave(const glm::dvec3& p, const glm::dvec3& n, const Triangle& triangle) {
    const glm::dvec3 corners[3] = {triangle.a, triangle.b, triangle.c};
    glm::dvec3 face = glm::normalize(glm::cross(triangle.b - triangle.a, triangle.c - triangle.a));
    double leave = std::numeric_limits<double>::infinity();
    for (int e = 0; e < 3; ++e) {
        const glm::dvec3& a = corners[e];
        glm::dvec3 inward = glm::cross(face, corners[(e + 1) % 3] - a);  // counter-clockwise: points inside
        double towards = glm::dot(n, inward);
        if (towards >= 0) continue;
        leave = std::min(leave, std::max(0.0, glm::dot(p - a, inward)) / -towards);
    }
    return leave;
}

}  // namespace

BodySpace::Slide BodySpace::slide_along_contacts(const glm::dvec3& centre, double radius, glm::dvec3 velocity) const {
    // Touching solids take away the part of the velocity that pushes into them (Gauss-Seidel over
    // the contacts; three rounds settle any corner, and what still pushes in is stopped).
    struct Touch {
        glm::dvec3 normal;
        bool feature;  // an edge or corner rather than a face
        Triangle triangle;
        glm::dvec3 face;     // the triangle's unit normal
        glm::dvec3 closest;  // the point touched
        bool pushed = false;
    };
    std::vector<Touch> touches;
    for (const Triangle& triangle : solids_near(centre, radius * (1 + kTouchingBand))) {
        glm::dvec3 closest = closest_point_on_triangle(centre, triangle);
        glm::dvec3 away = centre - closest;
        double distance = glm::length(away);
        if (distance > radius * (1 + kTouchingBand) || distance == 0) continue;
        glm::dvec3 normal = away / distance;
        glm::dvec3 face = glm::normalize(glm::cross(triangle.b - triangle.a, triangle.c - triangle.a));
        touches.push_back({normal, std::abs(glm::dot(normal, face)) < 1 - 1e-12, triangle, face, closest});
    }
    // Two triangles of one flat surface (a box face is two): where the sphere is over one, the
    // other's shared edge is no edge of the solid, and its tilted normal would bend the slide
    // (out of the horizontal, by where the tick happened to end). The same plane within the skin.
    auto continues_flat = [&](const Touch& touch) {
        for (const Touch& other : touches)
            if (&other != &touch && !other.feature && std::abs(glm::dot(other.face, touch.face)) > 1 - 1e-12 &&
                std::abs(glm::dot(touch.closest - other.closest, other.face)) <= kSkin * radius)
                return true;
        return false;
    };
    std::erase_if(touches, [&](const Touch& touch) { return touch.feature && continues_flat(touch); });
    Slide slide{velocity, false};
    for (int round = 0; round < 3; ++round) {
        bool pushed = false;
        for (Touch& touch : touches) {
            double into = glm::dot(slide.velocity, touch.normal);
            if (into >= 0) continue;
            slide.velocity -= into * touch.normal;
            slide.round_a_feature = slide.round_a_feature || touch.feature;
            touch.pushed = pushed = true;
        }
        if (!pushed) break;
    }
    for (const Touch& touch : touches)
        if (glm::dot(slide.velocity, touch.normal) < -1e-9 * glm::length(velocity)) return {glm::dvec3(0), false};
    // Sliding along a face holds only while the centre is over it; past its edge the velocity
    // must turn back towards what was intended (round the edge, or free), so the slide ends there.
    // A face being left right now is an edge already (unless the flat goes on): rounded in short
    // chords like one.
    double speed = glm::length(slide.velocity);
    if (speed > 0)
        for (const Touch& touch : touches) {
            if (!touch.pushed || touch.feature) continue;
            double leave = distance_to_leave(centre, slide.velocity / speed, touch.triangle);
            if (leave > kSkin * radius) {
                // A skin beyond the edge: a portal or region boundary standing at the edge is
                // then crossed inside this chord, never exactly at its end.
                slide.release = std::min(slide.release, leave + kSkin * radius);
            } else if (!continues_flat(touch)) {
                slide.round_a_feature = true;
            }
        }
    return slide;
}

MoveResult BodySpace::move(BodyState& body, const glm::dvec3& local_direction, double distance) const {
    MoveResult result;
    glm::dvec3 local = body.mode == MoveMode::Walk ? glm::dvec3(local_direction.x, 0, local_direction.z) : local_direction;
    if (distance <= 0 || glm::length(local) == 0) return result;
    local = glm::normalize(local);

    const ElementTriangle* skip = nullptr;  // the surface just crossed
    double remaining = distance;
    bool stalled = false;                   // the last chord met a wall without moving

    // World velocity per unit of own distance at unit scale: the warp applied to the intended
    // direction.
    auto velocity_for = [&](const BodyState& state) {
        glm::dvec3 intended = (state.mode == MoveMode::Fly ? state.view() : state.frame) * local;
        return state.warped_region < 0 ? intended : warped_velocity(scene_.regions[state.warped_region].warped, intended);
    };
    // Scale and turn laws for a straight chord of world length t along the unit direction n.
    auto apply_region_laws = [&](BodyState& state, const glm::dvec3& n, double t) {
        for (int r : state.body_regions) {
            const Region& region = scene_.regions[r];
            double axial = glm::dot(region.kind == Region::Kind::Scaling ? region.scaling.axis : region.rotating.axis, n) * t;
            if (region.kind == Region::Kind::Scaling) {
                state.scale = scale_after(region.scaling, state.scale, axial);
            } else {
                state.frame = turn_after(region.rotating, state.frame, axial);
            }
        }
    };

    for (int events = 0; remaining > 0;) {
        if (events == kEventLimit) {
            result.stop = MoveStop::EventLimit;
            break;
        }
        Slide slide = slide_along_contacts(body.eye, radius(body), velocity_for(body));
        glm::dvec3 v = slide.velocity;
        double speed = glm::length(v);
        if (!(speed > 0)) break;  // pressed into a wall or corner: nowhere left to go
        glm::dvec3 n = v / speed;
        // Scale changes with axial distance: s(l) = s0 exp(beta l) along the chord, so the own
        // distance u covers world length l(u) = -ln(1 - speed s0 beta u) / beta.
        auto log_scale_rate = [&](const glm::dvec3& dir) {
            double beta = 0;
            for (int r : body.body_regions)
                if (scene_.regions[r].kind == Region::Kind::Scaling)
                    beta += scaling_log_rate(scene_.regions[r].scaling) * glm::dot(scene_.regions[r].scaling.axis, dir);
            return beta;
        };
        double turn_rate = 0;
        for (int r : body.body_regions)
            if (scene_.regions[r].kind == Region::Kind::Rotating)
                turn_rate += std::abs(rotation_rate(scene_.regions[r].rotating) * glm::dot(scene_.regions[r].rotating.axis, n));

        const double s0 = body.scale;
        // World length of the chord that uses up the remaining own distance at this velocity:
        // with the scale changing as s0 exp(beta l), own distance u covers
        // l(u) = -ln(1 - speed s0 beta u) / beta.
        auto full_length = [&](double chord_speed, double chord_beta) {
            if (chord_beta == 0) return chord_speed * s0 * remaining;
            double growth = chord_speed * s0 * chord_beta * remaining;
            return growth < 1 ? -std::log1p(-growth) / chord_beta : std::numeric_limits<double>::infinity();
        };
        // The longest chord the curves allow: round an edge, or turning in a rotating region.
        double limit = std::numeric_limits<double>::infinity();
        if (slide.round_a_feature) limit = kMaxSlideAnglePerChord * radius(body);
        limit = std::min(limit, slide.release);
        if (turn_rate > 0) {
            limit = std::min(limit, kMaxTurnPerStep / turn_rate);
            // Midpoint rule: take the chord along the direction the body has halfway along it.
            BodyState middle = body;
            apply_region_laws(middle, n, std::min(limit, full_length(speed, log_scale_rate(n))) / 2);
            v = slide_along_contacts(body.eye, radius(body), velocity_for(middle)).velocity;
            speed = glm::length(v);
            if (!(speed > 0)) break;
            n = v / speed;
        }
        double beta = log_scale_rate(n);
        if (beta != 0) limit = std::min(limit, kMaxLogScalePerChord / std::abs(beta));
        double step = full_length(speed, beta);
        bool step_is_partial = limit < step;
        if (step_is_partial) step = limit;

        const double radius_now = scene_.body_radius * std::max(s0, s0 * std::exp(beta * step));
        if (radius_now > radius(body) && overlaps_solid(body.eye, radius_now)) {
            result.stop = MoveStop::Ceiling;  // growing here would push into solid geometry
            break;
        }
        auto contact = first_contact(body.eye, n, step, radius_now);
        ElementHit crossing = first_element_crossing(body.eye, n, step, skip);
        double t = step;
        bool hits_wall = false, crosses = false;
        if (contact && contact->t <= t) t = contact->t, hits_wall = true;
        if (crossing.element && crossing.t < t) t = crossing.t, hits_wall = false, crosses = true;
        if (hits_wall) t = std::max(0.0, t - kSkin * radius_now);

        BodyState before = body;
        body.eye += n * t;
        apply_region_laws(body, n, t);
        double used = beta == 0 ? t / (speed * s0) : -std::expm1(-beta * t) / (speed * s0 * beta);
        remaining = (hits_wall || crosses || step_is_partial) ? std::max(0.0, remaining - used) : 0;

        if (body.mode == MoveMode::Walk && body.scale != before.scale) {
            // The feet stay on the floor: the eye rides s * eye_height above them.
            glm::dvec3 lift = up_of(body.frame) * (scene_.eye_height * (body.scale - before.scale));
            bool above_ceiling = false;
            for (int r : body.body_regions)
                if (scene_.regions[r].kind == Region::Kind::Scaling && body.eye.y + lift.y > scene_.regions[r].scaling.ceiling)
                    above_ceiling = true;
            double lift_length = glm::length(lift);
            if (above_ceiling || (lift_length > 0 && first_contact(body.eye, lift / lift_length, lift_length, radius(body)))) {
                body = before;  // too large to fit: the move is refused
                result.stop = MoveStop::Ceiling;
                break;
            }
            body.eye += lift;
        }

        if (hits_wall || crosses) ++events;
        if (hits_wall) {
            // A second contact without moving means the sliding found no way on.
            if (t == 0 && stalled) break;
            stalled = t == 0;
            skip = nullptr;
            continue;  // the next chord slides along what it met
        }
        stalled = false;
        if (!crosses) continue;

        const ElementTriangle& element = *crossing.element;
        double fraction = 1 - remaining / distance;
        if (element.kind == SurfaceKind::Portal) {
            const Portal& portal = scene_.portals[element.index];
            BodyState exited = body;
            exited.eye = portal.transform.apply_point(body.eye);
            exited.frame = portal_orientation(portal.transform, body.frame);
            exited.scale = portal_scale(portal.transform, body.scale);
            if (overlaps_solid(exited.eye, radius(exited))) {
                result.stop = MoveStop::BlockedExit;  // no room on the other side: stay at the door
                break;
            }
            refresh_memberships(exited);
            body = exited;
            skip = nullptr;
            if (portal.twin >= 0)
                for (const ElementTriangle& twin : elements_)
                    if (twin.kind == SurfaceKind::Portal && twin.index == portal.twin && twin.primitive == element.primitive)
                        skip = &twin;
            result.crossings.push_back({Crossing::Kind::Portal, element.index, fraction});
            continue;
        }
        const Region& region = scene_.regions[element.index];
        bool entering = glm::dot(element.normal, n) < 0;
        if (region.affects_rays()) {
            if (entering) {
                body.warped_region = element.index;
            } else if (body.warped_region == element.index) {
                body.warped_region = -1;
            }
        } else {
            auto& inside = body.body_regions;
            auto found = std::find(inside.begin(), inside.end(), element.index);
            if (entering && found == inside.end()) inside.push_back(element.index);
            if (!entering && found != inside.end()) inside.erase(found);
        }
        skip = &element;
        result.crossings.push_back({entering ? Crossing::Kind::EnterRegion : Crossing::Kind::LeaveRegion, element.index, fraction});
    }
    body.frame = glm::normalize(body.frame);
    return result;
}

}  // namespace bolyai
