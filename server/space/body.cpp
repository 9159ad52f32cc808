#include "space/body.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/mesh.h"
#include "space/coincident.h"
#include "space/laws.h"
#include "space/ray_path.h"

namespace bolyai {
namespace {

// Inside a rotating region the body's heading turns as it goes, so its path curves. It is
// followed in chords that turn the body by at most this much, each the secant of the curve
// (its displacement found by the classical Runge-Kutta rule, whose error shrinks with the fourth
// power of the step), so that the turn, which the laws tie to the axial distance covered, is the
// curve's own.
const double kMaxTurnPerStep = glm::radians(0.01);
// Inside a scaling region the sphere grows or shrinks along a chord; chords are cut where the
// scale has changed by 1%, so that the rise of the eye they leave out of their straight line
// (crossings are found along it) stays small.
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
// A contact of a sphere that changes size as it moves is found to this fraction of its radius,
// far below the skin it stops short by.
constexpr double kContactPrecision = 1e-12;
// Steps of the search for it: each closes a fixed fraction of the gap to a solid the sphere
// grows or moves straight into; a contact approached ever more slowly is taken as reached after
// these.
constexpr int kMaxContactSteps = 10000;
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
    std::vector<Triangle> triangles;
    for (const ElementTriangle& element : elements_) triangles.push_back(element.triangle);
    coplanar_ = coplanar_neighbours(triangles);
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
    body.standing_on.clear();
    body.warped_region = warped_region_at(scene_, eye);
    body.body_regions.clear();
    for (std::size_t r = 0; r < scene_.regions.size(); ++r)
        if (!scene_.regions[r].warps_light() && point_inside_closed(eye, scene_.regions[r].mesh))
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
                                                        double length, const std::vector<int>& skip) const {
    ElementHit first{std::numeric_limits<double>::infinity(), nullptr};
    for (const ElementTriangle& element : elements_) {
        if (std::find(skip.begin(), skip.end(), int(&element - elements_.data())) != skip.end()) continue;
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
    slide.free = touches.empty();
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

glm::dvec3 BodySpace::velocity_for(const BodyState& body, const glm::dvec3& local) const {
    const glm::dvec3 intended = (body.mode == MoveMode::Fly ? body.view() : body.frame) * local;
    return body.warped_region < 0 ? intended : warped_velocity(scene_.regions[body.warped_region].warped, intended);
}

void BodySpace::apply_region_laws(BodyState& body, const glm::dvec3& direction, double distance) const {
    for (int r : body.body_regions) {
        const Region& region = scene_.regions[r];
        if (region.kind == Region::Kind::Scaling)
            body.scale = scale_after(region.scaling, body.scale, glm::dot(region.scaling.axis, direction) * distance);
        else
            body.frame = turn_after(region.rotating, body.frame, glm::dot(region.rotating.axis, direction) * distance);
    }
}

double BodySpace::log_scale_rate(const BodyState& body, const glm::dvec3& direction) const {
    double rate = 0;
    for (int r : body.body_regions)
        if (scene_.regions[r].kind == Region::Kind::Scaling)
            rate += scaling_log_rate(scene_.regions[r].scaling) * glm::dot(scene_.regions[r].scaling.axis, direction);
    return rate;
}

namespace {

// World length covered by own distance u at a velocity of world length speed per own unit at
// unit scale, from scale s0 changing as s0 exp(beta l): l(u) = -ln(1 - speed s0 beta u) / beta
// (infinite where the body shrinks to nothing first).
double world_length(double own, double speed, double s0, double beta) {
    if (beta == 0) return speed * s0 * own;
    const double growth = speed * s0 * beta * own;
    return growth < 1 ? -std::log1p(-growth) / beta : std::numeric_limits<double>::infinity();
}

// The own distance that world length l takes (the inverse of world_length).
double own_length(double world, double speed, double s0, double beta) {
    return beta == 0 ? world / (speed * s0) : -std::expm1(-beta * world) / (speed * s0 * beta);
}

}  // namespace

BodySpace::Chord BodySpace::next_chord(const BodyState& body, const glm::dvec3& local, const Slide& slide,
                                       double remaining) const {
    const double s0 = body.scale;
    glm::dvec3 v = slide.velocity;
    double speed = glm::length(v);
    glm::dvec3 n = v / speed;
    double turn_rate = 0;
    for (int r : body.body_regions)
        if (scene_.regions[r].kind == Region::Kind::Rotating)
            turn_rate += std::abs(rotation_rate(scene_.regions[r].rotating) * glm::dot(scene_.regions[r].rotating.axis, n));
    // The longest chord the curves allow: round an edge, or turning in a rotating region.
    double limit = std::numeric_limits<double>::infinity();
    if (slide.round_a_feature) limit = kMaxSlideAnglePerChord * radius(body);
    limit = std::min(limit, slide.release);
    if (turn_rate == 0) {
        const double beta = log_scale_rate(body, n);
        if (beta != 0) limit = std::min(limit, kMaxLogScalePerChord / std::abs(beta));
        const double length = world_length(remaining, speed, s0, beta);
        return {n, speed, beta, std::min(length, limit), limit < length};
    }
    // Turning: the chord is the secant of the curve for as far as the turn allows.
    limit = std::min(limit, kMaxTurnPerStep / turn_rate);
    const double first_beta = log_scale_rate(body, n), whole = world_length(remaining, speed, s0, first_beta);
    const bool partial = limit < whole;
    Chord chord = secant(body, local, slide, partial ? own_length(limit, speed, s0, first_beta) : remaining);
    chord.partial = partial;
    return chord;
}

BodySpace::Chord BodySpace::secant(const BodyState& body, const glm::dvec3& local, const Slide& slide, double own) const {
    // From the body's position to where the curve is after own distance h, along the mean of the
    // velocities along it (Runge-Kutta's weights); the orientation along the curve is the laws'
    // turn for the displacement so far.
    const double s0 = body.scale;
    const glm::dvec3 v = slide.velocity;
    auto velocity_after = [&](const glm::dvec3& velocity, double distance) {
        BodyState along = body;
        const double velocity_speed = glm::length(velocity);
        apply_region_laws(along, velocity / velocity_speed, s0 * distance * velocity_speed);
        const glm::dvec3 turned = velocity_for(along, local);
        // Sliding, the velocity along the curve is what the contacts leave of it.
        return slide.free ? turned : slide_along_contacts(body.eye, radius(body), turned).velocity;
    };
    glm::dvec3 mean;
    if (slide.free) {
        const glm::dvec3 v2 = velocity_after(v, own / 2), v3 = velocity_after(v2, own / 2), v4 = velocity_after(v3, own);
        mean = (v + 2.0 * v2 + 2.0 * v3 + v4) / 6.0;
    } else {
        // Along what it touches the velocity turns by the contacts too: the midpoint rule.
        mean = velocity_after(v, own / 2);
    }
    const double speed = glm::length(mean);
    if (!(speed > 0)) return {v, 0, 0, 0, false, own};
    const glm::dvec3 n = mean / speed;
    const double beta = log_scale_rate(body, n);
    return {n, speed, beta, world_length(own, speed, s0, beta), false, own};
}

BodySpace::Chord BodySpace::secant_to(const BodyState& body, const glm::dvec3& local, const Slide& slide, const Chord& chord,
                                      double t, const Triangle& triangle) const {
    // The secant method on the own distance, from the chord's own and the share of it the
    // straight secant had covered at the plane; a few steps meet the plane to rounding.
    const glm::dvec3 normal = glm::normalize(glm::cross(triangle.b - triangle.a, triangle.c - triangle.a));
    auto beyond = [&](const Chord& c) { return glm::dot(normal, eye_along(body, c, c.length) - triangle.a); };
    Chord near = secant(body, local, slide, chord.own * t / chord.length), far = chord;
    double near_off = beyond(near), far_off = beyond(far);
    const double rounding = 64 * std::numeric_limits<double>::epsilon() * (glm::length(body.eye) + chord.length);
    for (int step = 0; step < 8 && std::abs(near_off) > rounding && near_off != far_off; ++step) {
        const double own = near.own - near_off * (near.own - far.own) / (near_off - far_off);
        far = near, far_off = near_off;
        near = secant(body, local, slide, own);
        near_off = beyond(near);
    }
    near.partial = true;
    return near;
}

glm::dvec3 BodySpace::eye_along(const BodyState& body, const Chord& chord, double l) const {
    glm::dvec3 eye = body.eye + chord.direction * l;
    if (body.mode == MoveMode::Walk && chord.log_scale_rate != 0)
        eye += up_of(body.frame) * (scene_.eye_height * body.scale * std::expm1(chord.log_scale_rate * l));
    return eye;
}

void BodySpace::advance(BodyState& body, const Chord& chord, double l) const {
    body.eye = eye_along(body, chord, l);
    apply_region_laws(body, chord.direction, l);
}

std::optional<double> BodySpace::first_scaling_contact(const BodyState& body, const Chord& chord) const {
    // Conservative advancement (Mirtich): along the chord the gap to the nearest solid changes no
    // faster than the eye moves plus the radius grows, so a step of the gap over that rate never
    // passes the contact, and the steps close in on it.
    const double beta = chord.log_scale_rate, r0 = radius(body);
    const double lift = body.mode == MoveMode::Walk ? scene_.eye_height * body.scale : 0;
    const double largest = std::exp(std::max(0.0, beta * chord.length));  // of the scale, relative to s0
    const double rate = 1 + (lift + r0) * std::abs(beta) * largest;
    const glm::dvec3 end = eye_along(body, chord, chord.length);
    // The eye's curve lies in the parallelogram of its straight part and its rise.
    const double reach = (chord.length + lift * std::abs(std::expm1(beta * chord.length))) / 2 + r0 * largest;
    const std::vector<Triangle> near = solids_near((body.eye + end) / 2.0, reach);
    if (near.empty()) return std::nullopt;
    auto gap = [&](double l) {
        const glm::dvec3 centre = eye_along(body, chord, l);
        double nearest = std::numeric_limits<double>::infinity();
        for (const Triangle& triangle : near)
            nearest = std::min(nearest, glm::length(closest_point_on_triangle(centre, triangle) - centre));
        return nearest - (1 + kSkin) * r0 * std::exp(beta * l);
    };
    double l = 0;
    for (int step = 0; step < kMaxContactSteps; ++step) {
        const double g = gap(l);
        if (g <= kContactPrecision * r0) return l;
        l += g / rate;
        if (l >= chord.length) return std::nullopt;
    }
    return l;
}

std::optional<double> BodySpace::ceiling_distance(const BodyState& body, const Chord& chord) const {
    // Growing in walk mode the eye rises: y(l) = y0 + rise (exp(beta l) - 1).
    const double rise = up_of(body.frame).y * scene_.eye_height * body.scale;
    if (body.mode != MoveMode::Walk || chord.log_scale_rate <= 0 || rise <= 0) return std::nullopt;
    std::optional<double> first;
    for (int r : body.body_regions) {
        if (scene_.regions[r].kind != Region::Kind::Scaling) continue;
        const double room = scene_.regions[r].scaling.ceiling - body.eye.y;
        const double l = room <= 0 ? 0 : std::log1p(room / rise) / chord.log_scale_rate;
        if (!first || l < *first) first = l;
    }
    return first;
}

void BodySpace::memberships_beyond(BodyState& body, const glm::dvec3& direction) const {
    body.warped_region = warped_region_beyond(scene_, body.eye, direction);
    body.body_regions.clear();
    for (std::size_t r = 0; r < scene_.regions.size(); ++r)
        if (!scene_.regions[r].warps_light() && inside_beyond(scene_.regions[r].mesh, body.eye, direction))
            body.body_regions.push_back(int(r));
}

bool BodySpace::exit_has_room(const BodyState& exited) const {
    if (overlaps_solid(exited.eye, radius(exited))) return false;
    // Too large to stand there: the eye above the ceiling of a scaling region it comes out in.
    if (exited.mode == MoveMode::Walk)
        for (int r : exited.body_regions)
            if (scene_.regions[r].kind == Region::Kind::Scaling && exited.eye.y > scene_.regions[r].scaling.ceiling)
                return false;
    return true;
}

bool BodySpace::cross(BodyState& body, const ElementTriangle& crossed, const glm::dvec3& point, const glm::dvec3& direction,
                      double fraction, MoveResult& result) const {
    // The crossed triangle and what lies on it at the point, each element once, in the order of
    // coincident.h: region boundaries by index, then the portal of lowest index.
    struct Met {
        StackedElement element;
        const ElementTriangle* triangle;
    };
    std::vector<Met> met{{{crossed.kind == SurfaceKind::Portal, crossed.index}, &crossed}};
    std::vector<int>& standing_on = body.standing_on;
    for (int other : coplanar_[std::size_t(&crossed - elements_.data())]) {
        const ElementTriangle& on = elements_[other];
        if (std::find(standing_on.begin(), standing_on.end(), other) == standing_on.end() && passes_through(on.triangle, point))
            met.push_back({{on.kind == SurfaceKind::Portal, on.index}, &on});
    }
    std::vector<int> at_point;  // every triangle met, an element's several too
    for (const Met& m : met) at_point.push_back(int(m.triangle - elements_.data()));
    std::stable_sort(met.begin(), met.end(), [](const Met& a, const Met& b) { return a.element < b.element; });
    met.erase(std::unique(met.begin(), met.end(), [](const Met& a, const Met& b) { return a.element == b.element; }), met.end());

    const auto portal = std::find_if(met.begin(), met.end(), [](const Met& m) { return m.element.portal; });
    BodyState exited;
    if (portal != met.end()) {
        const Portal& door = scene_.portals[portal->element.index];
        exited = body;
        exited.eye = door.transform.apply_point(body.eye);
        exited.frame = portal_orientation(door.transform, body.frame);
        exited.scale = portal_scale(door.transform, body.scale);
        memberships_beyond(exited, door.transform.rotation * direction);
        if (!exit_has_room(exited)) return false;
    }
    for (auto m = met.begin(); m != portal; ++m) {
        const int index = m->element.index;
        const bool entering = glm::dot(m->triangle->normal, direction) < 0;
        if (scene_.regions[index].warps_light()) {
            if (entering) {
                body.warped_region = index;
            } else if (body.warped_region == index) {
                body.warped_region = -1;
            }
        } else {
            auto& inside = body.body_regions;
            auto found = std::find(inside.begin(), inside.end(), index);
            if (entering && found == inside.end()) inside.push_back(index);
            if (!entering && found != inside.end()) inside.erase(found);
        }
        result.crossings.push_back({entering ? Crossing::Kind::EnterRegion : Crossing::Kind::LeaveRegion, index, fraction});
    }
    if (portal == met.end()) {
        standing_on.insert(standing_on.end(), at_point.begin(), at_point.end());
        return true;
    }
    body = exited;
    // On the exit: the twin's triangle there, and whatever lies on it.
    body.standing_on.clear();
    for (std::size_t e = 0; e < elements_.size(); ++e)
        if (passes_through(elements_[e].triangle, body.eye)) body.standing_on.push_back(int(e));
    result.crossings.push_back({Crossing::Kind::Portal, portal->element.index, fraction});
    return true;
}

MoveResult BodySpace::move(BodyState& body, const glm::dvec3& local_direction, double distance) const {
    MoveResult result;
    glm::dvec3 local = body.mode == MoveMode::Walk ? glm::dvec3(local_direction.x, 0, local_direction.z) : local_direction;
    if (distance <= 0 || glm::length(local) == 0) return result;
    local = glm::normalize(local);

    double remaining = distance;
    bool stalled = false;  // the last chord met a wall without moving

    for (int events = 0; remaining > 0;) {
        if (events == kEventLimit) {
            result.stop = MoveStop::EventLimit;
            break;
        }
        std::erase_if(body.standing_on, [&](int on) { return !passes_through(elements_[on].triangle, body.eye); });
        const Slide slide = slide_along_contacts(body.eye, radius(body), velocity_for(body, local));
        if (!(glm::length(slide.velocity) > 0)) break;  // pressed into a wall or corner: nowhere left to go
        Chord chord = next_chord(body, local, slide, remaining);
        if (!(chord.speed > 0)) break;

        // What ends the chord first: a solid, the ceiling, a crossing, or its end.
        enum class Event { None, Wall, Ceiling, Crossing } event = Event::None;
        double t = chord.length;
        const bool scaling = chord.log_scale_rate != 0;
        if (scaling) {
            // The sphere changes size as it goes: the contact is solved for along the chord.
            if (auto contact = first_scaling_contact(body, chord); contact && *contact <= t) t = *contact, event = Event::Wall;
            if (auto ceiling = ceiling_distance(body, chord); ceiling && *ceiling < t) t = *ceiling, event = Event::Ceiling;
        } else if (auto contact = first_contact(body.eye, chord.direction, t, radius(body)); contact && contact->t <= t) {
            t = contact->t, event = Event::Wall;
        }
        // A surface reached at the chord's end is crossed there, so that a tick ending on it
        // crosses it as a longer move does: from on it, its hit at t = 0 would be rounding, as
        // often behind as ahead. Its hit may round a few ULPs past the end.
        const glm::dvec3 reach = glm::abs(body.eye) + chord.length;
        const double rounding = 64 * std::numeric_limits<double>::epsilon() * std::max({reach.x, reach.y, reach.z});
        const ElementHit crossing = first_element_crossing(body.eye, chord.direction, chord.length + rounding, body.standing_on);
        if (crossing.element && crossing.t <= t + rounding) t = crossing.t, event = Event::Crossing;
        if (event == Event::Crossing && chord.own > 0 && t < chord.length) {
            chord = secant_to(body, local, slide, chord, t, crossing.element->triangle);
            t = chord.length;
        }
        if (event == Event::Wall && !scaling) t = std::max(0.0, t - kSkin * radius(body));

        const BodyState before = body;
        advance(body, chord, t);
        const double used = own_length(t, chord.speed, before.scale, chord.log_scale_rate);
        remaining = (event != Event::None || chord.partial) ? std::max(0.0, remaining - used) : 0;

        if (event == Event::Ceiling) {
            result.stop = MoveStop::Ceiling;  // the eye at the ceiling: too large to go on
            break;
        }
        if (event == Event::Wall) {
            ++events;
            // A second contact without moving means the sliding found no way on; growing, the
            // body is too large to go on.
            if (t == 0 && stalled) {
                if (chord.log_scale_rate > 0) result.stop = MoveStop::Ceiling;
                break;
            }
            stalled = t == 0;
            continue;  // the next chord slides along what it met
        }
        stalled = false;
        if (event != Event::Crossing) continue;
        ++events;
        const glm::dvec3 point = before.eye + chord.direction * t;
        if (!cross(body, *crossing.element, point, chord.direction, 1 - remaining / distance, result)) {
            // No room on the other side: the door stops the body as a wall does, a skin short of
            // it (back by as much, if it arrived nearer).
            body = before;
            advance(body, chord, t - kSkin * radius(body));
            result.stop = MoveStop::BlockedExit;
            break;
        }
    }
    body.frame = glm::normalize(body.frame);
    return result;
}

}  // namespace bolyai
