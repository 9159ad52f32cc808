#include "space/ray_path.h"

#include <algorithm>
#include <limits>
#include <optional>

#include "space/ray_offset.h"
#include "scene/mesh.h"
#include "space/laws.h"

namespace bolyai {
namespace {

// Region boundaries are crossed at most twice per region per straight segment, so a path has
// at most that many boundary crossings between two portal crossings; beyond it, something is
// degenerate and the path ends as exhausted rather than looping.
int boundary_crossing_limit(const Scene& scene, int max_portal_crossings) {
    return (max_portal_crossings + 1) * (2 * int(scene.regions.size()) + 2);
}

template <typename T>
struct Segment {
    Vec3<T> from;                // where the segment starts, on the surface it leaves
    Vec3<T> origin;              // where its ray starts: just off that surface
    Vec3<T> velocity;            // world displacement per unit of intended distance
};

template <typename T>
Vec3<T> hit_point(const Surface& surface, unsigned primitive, float u, float v) {
    const auto& tri = surface.mesh->triangles[primitive];
    const auto& p = surface.mesh->positions;
    return (T(1) - T(u) - T(v)) * Vec3<T>(p[tri.x]) + T(u) * Vec3<T>(p[tri.y]) + T(v) * Vec3<T>(p[tri.z]);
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

void avatars_before(std::span<const Avatar> avatars, const glm::vec3& origin, const float* dx, const float* dy,
                    const float* dz, const float* t_max, int* meets) {
    constexpr int n = kAvatarTestLanes;
    for (int k = 0; k < n; ++k) meets[k] = 0;
    for (const Avatar& avatar : avatars) {
        // nearest_avatar's test, with what the rays share (their origin) worked out once.
        const glm::vec3 m = origin - avatar.centre;
        const float c = glm::dot(m, m) - avatar.radius * avatar.radius;
        #pragma omp simd
        for (int k = 0; k < n; ++k) {
            float a = dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k];
            float b = m.x * dx[k] + m.y * dy[k] + m.z * dz[k];
            float discriminant = b * b - a * c;
            float t = (-b - std::sqrt(std::max(discriminant, 0.0f))) / a;
            bool meets_it = !((c > 0) & (b > 0)) & (discriminant >= 0) & (t >= 0) & (t < t_max[k]);
            meets[k] = meets_it ? -1 : meets[k];
        }
    }
}

int warped_region_at(const Scene& scene, const glm::vec3& point) {
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
        const Region& region = scene.regions[r];
        if (!region.affects_rays()) continue;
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
      boundary_limit_(boundary_crossing_limit(scene, max_portal_crossings)) {
    from_ = origin_ = start.origin;
    move_into(start.warped_region);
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
    end_.kind = kind;
    end_.direction = velocity_ * intended_per_world_;
    end_.apparent_distance = apparent_;
    end_.scale = scale_;
    done_ = true;
}

template <typename T>
void BasicLightPath<T>::advance(unsigned geometry, unsigned primitive, float u, float v, float t) {
    T surface_t = geometry == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<T>::infinity() : T(t);
    auto avatar = avatars_.empty() ? std::nullopt : nearest_avatar(avatars_, Segment<T>{from_, origin_, velocity_}, surface_t);
    if (avatar) {
        Vec3<T> point = origin_ + velocity_ * avatar->t;
        cover(glm::length(point - from_));
        end_.avatar = avatar->index;
        end_.position = point;
        end_.normal = glm::normalize(point - Vec3<T>(avatars_[avatar->index].centre));
        return finish(PathEndKind::Avatar);
    }
    if (geometry == RTC_INVALID_GEOMETRY_ID) return finish(PathEndKind::Sky);

    const Surface& surface = rays_->surface(geometry);
    const Vec3<T> point = hit_point<T>(surface, primitive, u, v);
    // Measured from the surface left, not the offset origin, so offsets do not add up.
    cover(glm::length(point - from_));
    const glm::vec3 normal = surface.normals[primitive];
    if (surface.kind == SurfaceKind::Object) {
        end_.position = point;
        end_.geometry = geometry;
        end_.primitive = primitive;
        end_.u = u, end_.v = v;
        return finish(PathEndKind::Solid);
    }
    if (surface.kind == SurfaceKind::Portal) {
        if (end_.portal_crossings == max_portal_crossings_) return finish(PathEndKind::Exhausted);
        ++end_.portal_crossings;
        const Portal& portal = scene_->portals[surface.index];
        Vec3<T> exit = portal_point(portal.transform, point);
        intended_ = portal_direction(portal.transform, intended_);
        scale_ = T(portal_scale(portal.transform, scale_));
        // Where the exit lies decides the region the path continues in.
        move_into(warped_region_at(*scene_, exit));
        from_ = exit;
        origin_ = leave_surface(exit, portal_direction(portal.transform, normal), velocity_);
        // The twin's triangles mirror ours.
        skip_geometry_ = portal.twin >= 0 ? rays_->portal_geometry(portal.twin) : RTC_INVALID_GEOMETRY_ID;
        skip_primitive_ = primitive;
        return;
    }
    // A warped region's boundary: entering when moving against its outward normal.
    if (++boundary_crossings_ > boundary_limit_) return finish(PathEndKind::Exhausted);
    const bool entering = glm::dot(Vec3<T>(normal), velocity_) < 0;
    const int region = int(surface.index);
    move_into(entering ? region : region_ == region ? -1 : region_);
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
    RTCRayHit query;
    float tnear = 0;
    const glm::vec3 origin = this->origin(), velocity = this->velocity();
    // Ignore the one triangle the segment starts on: a straight ray cannot meet the plane it
    // leaves again, so any such hit is rounding.
    do {
        query = {};
        query.ray.org_x = origin.x, query.ray.org_y = origin.y, query.ray.org_z = origin.z;
        query.ray.dir_x = velocity.x, query.ray.dir_y = velocity.y, query.ray.dir_z = velocity.z;
        query.ray.tnear = tnear;
        query.ray.tfar = std::numeric_limits<float>::infinity();
        query.ray.mask = kLightMask;
        query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rays_->handle(), &context, &query);
        tnear = std::nextafter(query.ray.tfar, std::numeric_limits<float>::infinity());
    } while (query.hit.geomID != RTC_INVALID_GEOMETRY_ID && skips(query.hit.geomID, query.hit.primID));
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
