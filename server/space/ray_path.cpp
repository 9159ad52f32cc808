#include "space/ray_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "scene/mesh.h"
#include "space/coincident.h"
#include "space/laws.h"
#include "space/ray_offset.h"

namespace bolyai {
namespace {

template <typename T>
struct Segment {
    Vec3<T> from;                // where the segment starts, on the surface it leaves
    Vec3<T> origin;              // where its ray starts: just off that surface
    Vec3<T> velocity;            // world displacement per unit of intended distance
};

Triangle triangle_of(const TriangleMesh& mesh, unsigned t) {
    const auto& tri = mesh.triangles[t];
    return {glm::dvec3(mesh.positions[tri.x]), glm::dvec3(mesh.positions[tri.y]), glm::dvec3(mesh.positions[tri.z])};
}

// Where the segment meets the triangle Embree found. In float, from Embree's barycentrics; in
// double, where the segment's own line, from the point it left (not the ray's origin, offset off
// that surface by float ULPs), meets the triangle's plane: the barycentrics are those of the float
// ray Embree traced, and the offset, up to 1e-2 units at 700 from the origin, would shift the
// path across its way at every crossing.
template <typename T>
Vec3<T> hit_point(const Surface& surface, unsigned primitive, float u, float v, const Vec3<T>& origin, const Vec3<T>& velocity) {
    const auto& tri = surface.mesh->triangles[primitive];
    const auto& p = surface.mesh->positions;
    const Vec3<T> a(p[tri.x]), b(p[tri.y]), c(p[tri.z]);
    const Vec3<T> on_triangle = (T(1) - T(u) - T(v)) * a + T(u) * b + T(v) * c;
    if constexpr (std::is_same_v<T, double>) {
        const Vec3<T> normal = glm::cross(b - a, c - a);
        const T along = glm::dot(normal, velocity);
        if (along != 0) {
            const Vec3<T> on_line = origin + velocity * (glm::dot(normal, a - origin) / along);
            // Embree's answer stands where the line runs (nearly) in the plane.
            if (glm::length(on_line - on_triangle) < T(1e-3) * (T(1) + glm::length(on_triangle))) return on_line;
        }
    }
    return on_triangle;
}

// Start just off the surface on the side the path continues to, by the scale-aware offset. The
// offset is in float ULPs whatever T is: it guards against Embree's float intersection.
template <typename T>
Vec3<T> leave_surface(const Vec3<T>& point, const glm::vec3& surface_normal, const Vec3<T>& velocity) {
    glm::vec3 side = glm::dot(Vec3<T>(surface_normal), velocity) >= 0 ? surface_normal : -surface_normal;
    return Vec3<T>(offset_ray_origin(glm::vec3(point), side));
}

template <typename T>
struct AvatarHit {
    int index;
    T t;
};

// The nearest sphere the segment's ray enters before t_max (in the ray's own units).
template <typename T>
std::optional<AvatarHit<T>> nearest_avatar(std::span<const Avatar> avatars, const Segment<T>& segment, T t_max) {
    std::optional<AvatarHit<T>> nearest;
    const Vec3<T>& d = segment.velocity;
    T a = glm::dot(d, d);
    for (std::size_t i = 0; i < avatars.size(); ++i) {
        Vec3<T> m = segment.origin - Vec3<T>(avatars[i].centre);
        T radius = avatars[i].radius;
        T b = glm::dot(m, d), c = glm::dot(m, m) - radius * radius;
        if (c > 0 && b > 0) continue;  // outside and moving away
        T discriminant = b * b - a * c;
        if (discriminant < 0) continue;
        T t = (-b - std::sqrt(discriminant)) / a;
        if (t < 0) continue;  // starting inside one: seen from within, it is not drawn
        T limit = nearest ? nearest->t : t_max;
        if (t < limit) nearest = AvatarHit<T>{int(i), t};
    }
    return nearest;
}

}  // namespace

int boundary_crossing_limit(int regions, int max_portal_crossings) {
    return (max_portal_crossings + 1) * (2 * regions + 2);
}

void avatars_before(std::span<const Avatar> avatars, const float* ox, const float* oy, const float* oz, const float* dx,
                    const float* dy, const float* dz, const float* t_max, int* nearest, float* t_hit) {
    constexpr int n = kAvatarTestLanes;
    alignas(64) float a[n];
    #pragma omp simd
    for (int k = 0; k < n; ++k) {
        nearest[k] = -1, t_hit[k] = t_max[k];
        a[k] = dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k];
    }
    for (std::size_t i = 0; i < avatars.size(); ++i) {
        // nearest_avatar's test.
        const Avatar& avatar = avatars[i];
        const float cx = avatar.centre.x, cy = avatar.centre.y, cz = avatar.centre.z, r2 = avatar.radius * avatar.radius;
        const int index = int(i);
        #pragma omp simd
        for (int k = 0; k < n; ++k) {
            float mx = ox[k] - cx, my = oy[k] - cy, mz = oz[k] - cz;
            float b = mx * dx[k] + my * dy[k] + mz * dz[k];
            float c = mx * mx + my * my + mz * mz - r2;
            float discriminant = b * b - a[k] * c;
            float t = (-b - std::sqrt(std::max(discriminant, 0.0f))) / a[k];
            bool nearer = !((c > 0) & (b > 0)) & (discriminant >= 0) & (t >= 0) & (t < t_hit[k]);
            nearest[k] = nearer ? index : nearest[k];
            t_hit[k] = nearer ? t : t_hit[k];
        }
    }
}

void avatars_before(std::span<const Avatar> avatars, const glm::vec3& origin, const float* dx, const float* dy,
                    const float* dz, const float* t_max, int* nearest, float* t_hit) {
    alignas(64) float ox[kAvatarTestLanes], oy[kAvatarTestLanes], oz[kAvatarTestLanes];
    std::fill_n(ox, kAvatarTestLanes, origin.x), std::fill_n(oy, kAvatarTestLanes, origin.y),
        std::fill_n(oz, kAvatarTestLanes, origin.z);
    avatars_before(avatars, ox, oy, oz, dx, dy, dz, t_max, nearest, t_hit);
}

int warped_region_at(const Scene& scene, const glm::vec3& point) {
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
        const Region& region = scene.regions[r];
        if (!region.warps_light()) continue;
        Bounds bounds = mesh_bounds(region.mesh);
        if (glm::any(glm::lessThan(point, bounds.min)) || glm::any(glm::greaterThan(point, bounds.max))) continue;
        if (point_inside_closed(point, region.mesh)) return int(r);
    }
    return -1;
}

template <typename T>
BasicLightPath<T>::BasicLightPath(const Scene& scene, const RayScene& rays, const BasicRayStart<T>& start,
                                  int max_portal_crossings, std::span<const Avatar> avatars)
    : scene_(&scene), rays_(&rays), avatars_(avatars), intended_(start.direction), scale_(start.scale), max_portal_crossings_(max_portal_crossings),
      boundary_limit_(boundary_crossing_limit(int(scene.regions.size()), max_portal_crossings)), up_(start.up),
      turning_(start.turning), chords_(start.chords) {
    from_ = origin_ = start.origin;
    move_into(start.warped_region);
    if (turning()) {
        looking_ = LookingFrame::along(glm::dvec3(intended_), glm::dvec3(up_)), turned_at_ = glm::dvec3(from_);
        settle_turn();
    }
}

template <typename T>
BasicLightPath<T>::BasicLightPath(const Scene& scene, const RayScene& rays, const PathState& state, int max_portal_crossings,
                                  std::span<const Avatar> avatars) requires std::is_same_v<T, float>
    : BasicLightPath(scene, rays, RayStart{state.origin, state.intended, state.region, state.scale, state.up, {}, state.chords},
                     max_portal_crossings, avatars) {
    from_ = state.from;
    apparent_ = state.apparent_distance;
    end_.intended_distance = state.intended_distance;
    end_.portal_crossings = state.portal_crossings;
    end_.boundary_crossings = state.boundary_crossings;
    skip_geometry_ = state.skip_geometry;
    skip_primitive_ = state.skip_primitive;
}

template <typename T>
void BasicLightPath<T>::move_into(int region) {
    region_ = region;
    velocity_ = region < 0 ? intended_ : warped_velocity(scene_->regions[region].warped, intended_);
    // Worked out once a segment: cover() would otherwise wait on a square root and a division.
    intended_per_world_ = 1 / glm::length(velocity_);
}

template <typename T>
void BasicLightPath<T>::cover(T world_length) {
    T intended = world_length * intended_per_world_;
    end_.intended_distance += intended;
    // The footprint grows with the shorter of the two lengths. Rays a pixel apart part across a
    // warped region's axis by the intended length and along it by the world one; an isotropic
    // footprint cannot be both, and the smaller one errs towards aliasing, which more samples per
    // pixel average away, rather than towards blur, which none undo.
    apparent_ += std::min(world_length, intended) / scale_;
}

template <typename T>
void BasicLightPath<T>::finish(PathEndKind kind) {
    if (kind == PathEndKind::Exhausted) note(PathEvent::Kind::Exhausted, from_);
    end_.kind = kind;
    end_.direction = velocity_ * intended_per_world_;
    end_.apparent_distance = apparent_;
    end_.scale = scale_;
    done_ = true;
}

template <typename T>
bool BasicLightPath<T>::meets_avatar_before(T t_max) {
    auto avatar = avatars_.empty() ? std::nullopt : nearest_avatar(avatars_, Segment<T>{from_, origin_, velocity_}, t_max);
    if (!avatar) return false;
    Vec3<T> point = origin_ + velocity_ * avatar->t;
    cover(glm::length(point - from_));
    if (turning()) turn_to(point);
    end_.avatar = avatar->index;
    end_.position = point;
    end_.normal = glm::normalize(point - Vec3<T>(avatars_[avatar->index].centre));
    note(PathEvent::Kind::Avatar, point, avatar->index);
    finish(PathEndKind::Avatar);
    return true;
}

template <typename T>
void BasicLightPath<T>::advance(unsigned geometry, unsigned primitive, float u, float v, float t) {
    if (meets_avatar_before(geometry == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<T>::infinity() : T(t))) return;
    if (geometry == RTC_INVALID_GEOMETRY_ID) {
        note(PathEvent::Kind::Sky, origin_);
        return finish(PathEndKind::Sky);
    }

    const Surface& surface = rays_->surface(geometry);
    const Vec3<T> point = hit_point<T>(surface, primitive, u, v, from_, velocity_);
    // Measured from the surface left, not the offset origin, so offsets do not add up.
    cover(glm::length(point - from_));
    if (turning()) turn_to(point);
    const glm::vec3 normal = surface.normals[primitive];
    if (surface.kind == SurfaceKind::Object) {
        end_.position = point;
        end_.geometry = geometry;
        end_.primitive = primitive;
        end_.u = u, end_.v = v;
        note(PathEvent::Kind::Solid, point, surface.index);
        return finish(PathEndKind::Solid);
    }
    // What lies on the triangle at the point is crossed with it (space/coincident.h): region
    // boundaries first, in the scene's order, then the portal of lowest index.
    const std::span<const SurfaceTriangle> stacked = rays_->stacked_on(geometry, primitive);
    if (stacked.empty()) {
        if (surface.kind == SurfaceKind::Portal) return cross_portal(surface.index, primitive, point, normal);
        if (cross_boundary(surface.index, normal, velocity_, point)) go_on_from(point, normal, geometry, primitive);
        return;
    }
    struct Met {
        StackedElement element;
        SurfaceTriangle triangle;
    };
    std::vector<Met> met{{{surface.kind == SurfaceKind::Portal, surface.index}, {geometry, primitive}}};
    for (const SurfaceTriangle& other : stacked) {
        const Surface& on = rays_->surface(other.geometry);
        if (passes_through(triangle_of(*on.mesh, other.primitive), glm::dvec3(point)))
            met.push_back({{on.kind == SurfaceKind::Portal, on.index}, other});
    }
    std::stable_sort(met.begin(), met.end(), [](const Met& a, const Met& b) { return a.element < b.element; });
    met.erase(std::unique(met.begin(), met.end(), [](const Met& a, const Met& b) { return a.element == b.element; }), met.end());
    const Vec3<T> arrival = velocity_;
    for (const Met& crossed : met) {
        const glm::vec3& crossed_normal = rays_->surface(crossed.triangle.geometry).normals[crossed.triangle.primitive];
        if (crossed.element.portal) return cross_portal(crossed.element.index, crossed.triangle.primitive, point, crossed_normal);
        if (!cross_boundary(crossed.element.index, crossed_normal, arrival, point)) return;
    }
    go_on_from(point, normal, geometry, primitive);
}

template <typename T>
void BasicLightPath<T>::cross_portal(int index, unsigned primitive, const Vec3<T>& point, const glm::vec3& normal) {
    if (end_.portal_crossings == max_portal_crossings_) return finish(PathEndKind::Exhausted);
    ++end_.portal_crossings;
    const Portal& portal = scene_->portals[index];
    note(PathEvent::Kind::Portal, point, index);
    Vec3<T> exit = portal_point(portal.transform, point);
    intended_ = portal_direction(portal.transform, intended_);
    up_ = portal_direction(portal.transform, up_);
    scale_ = T(portal_scale(portal.transform, scale_));
    // Where the exit lies decides the regions the path continues in.
    move_into(warped_region_beyond(*scene_, glm::dvec3(exit), glm::dvec3(intended_)));
    if (rays_->turns_light()) {
        turning_ = rotating_regions_beyond(*scene_, glm::dvec3(exit), glm::dvec3(intended_));
        if (turning()) {
            looking_ = LookingFrame::along(glm::dvec3(intended_), glm::dvec3(up_)), turned_at_ = glm::dvec3(exit);
            settle_turn();
        }
    }
    from_ = exit;
    origin_ = leave_surface(exit, portal_direction(portal.transform, normal), velocity_);
    // The twin's triangles mirror ours.
    skip_geometry_ = portal.twin >= 0 ? rays_->portal_geometry(portal.twin) : RTC_INVALID_GEOMETRY_ID;
    skip_primitive_ = primitive;
}

template <typename T>
bool BasicLightPath<T>::cross_boundary(int region, const glm::vec3& normal, const Vec3<T>& arrival, const Vec3<T>& point) {
    if (++end_.boundary_crossings > boundary_limit_) {
        finish(PathEndKind::Exhausted);
        return false;
    }
    // Entering when moving against its outward normal.
    const bool entering = glm::dot(Vec3<T>(normal), arrival) < 0;
    note(entering ? PathEvent::Kind::EnterRegion : PathEvent::Kind::LeaveRegion, point, region);
    if (scene_->regions[region].turns_light()) return cross_rotating_boundary(region, entering, point);
    move_into(entering ? region : region_ == region ? -1 : region_);
    return true;
}

template <typename T>
void BasicLightPath<T>::go_on_from(const Vec3<T>& point, const glm::vec3& normal, unsigned geometry, unsigned primitive) {
    from_ = point;
    origin_ = leave_surface(point, normal, velocity_);
    skip_geometry_ = geometry;
    skip_primitive_ = primitive;
}

template <typename T>
bool BasicLightPath<T>::skips(unsigned geometry, unsigned primitive) const {
    return geometry == skip_geometry_ && primitive == skip_primitive_;
}

template <typename T>
void BasicLightPath<T>::advance_single(RTCIntersectContext& context) {
    std::optional<Chord> chord;
    if (turning()) {
        if (++chord_count_ > kMaxChords) return finish(PathEndKind::Exhausted);
        chord = next_chord(free_reach());
        intended_ = chord->direction;
        move_into(region_);
        if (!chord->traced) return end_chord(chord->length);
    }
    RTCRayHit query;
    float tnear = 0;
    // A chord's ray reaches a little past its end, by the reach within which surfaces count as
    // met at one point (space/coincident.h): a surface through the end is met by this chord,
    // which Embree's rounding of t might otherwise leave to the next, whose ray starts on it.
    const float tfar = chord ? float(chord->length + T(coincidence_tolerance(glm::dvec3(from_)))) : std::numeric_limits<float>::infinity();
    const glm::vec3 origin = this->origin(), velocity = this->velocity();
    // Ignore the one triangle the segment starts on: a straight ray cannot meet the plane it
    // leaves again, so any such hit is rounding. Embree tests t against tnear before its last
    // rounding, so such a hit may come back a hair before tnear: each try starts past the
    // larger of the two, or it could ask the same question forever (it did, with AVX2 kernels).
    do {
        query = {};
        query.ray.org_x = origin.x, query.ray.org_y = origin.y, query.ray.org_z = origin.z;
        query.ray.dir_x = velocity.x, query.ray.dir_y = velocity.y, query.ray.dir_z = velocity.z;
        query.ray.tnear = tnear;
        query.ray.tfar = tfar;
        query.ray.mask = kLightMask;
        query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rays_->handle(), &context, &query);
        tnear = std::nextafter(std::max(query.ray.tfar, tnear), std::numeric_limits<float>::infinity());
    } while (query.hit.geomID != RTC_INVALID_GEOMETRY_ID && skips(query.hit.geomID, query.hit.primID) && tnear < tfar);
    if (query.hit.geomID != RTC_INVALID_GEOMETRY_ID && skips(query.hit.geomID, query.hit.primID)) query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID && chord && std::isfinite(chord->length)) return end_chord(chord->length);
    if (chord && query.hit.geomID != RTC_INVALID_GEOMETRY_ID && rays_->surface(query.hit.geomID).kind != SurfaceKind::Object &&
        double(chord->length) > 1.01 * chord->crossing_length) {  // (a chord cut to it, rounded, is not retraced)
        crossing_cap_ = chord->crossing_length;  // the crossing retraced by shorter chords
        return;
    }
    advance(query.hit.geomID, query.hit.primID, query.hit.u, query.hit.v, query.ray.tfar);
}

template <typename T>
BasicPathEnd<T> trace_light_path(const Scene& scene, const RayScene& rays, const std::type_identity_t<BasicRayStart<T>>& start,
                                 int max_portal_crossings, RTCIntersectContext& context, std::span<const Avatar> avatars) {
    BasicLightPath<T> path(scene, rays, start, max_portal_crossings, avatars);
    while (!path.done()) path.advance_single(context);
    return path.end();
}


template class BasicLightPath<float>;
template class BasicLightPath<double>;
template PathEnd trace_light_path<float>(const Scene&, const RayScene&, const RayStart&, int, RTCIntersectContext&,
                                         std::span<const Avatar>);
template BasicPathEnd<double> trace_light_path<double>(const Scene&, const RayScene&, const BasicRayStart<double>&, int,
                                                       RTCIntersectContext&, std::span<const Avatar>);
}  // namespace bolyai
