#include "space/ray_path.h"

#include <limits>
#include <optional>

#include "render/ray_offset.h"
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

struct Segment {
    glm::vec3 from;              // where the segment starts, on the surface it leaves
    glm::vec3 origin;            // where its ray starts: just off that surface
    glm::vec3 velocity;          // world displacement per unit of intended distance
    unsigned skip_geometry = RTC_INVALID_GEOMETRY_ID, skip_primitive = 0;
};

// Nearest surface along the segment, ignoring the one triangle the segment starts on: a straight
// ray cannot meet the plane it leaves again, so any such hit is rounding.
bool intersect(const RayScene& rays, const Segment& segment, RTCIntersectContext& context, RTCRayHit& query) {
    float tnear = 0;
    for (;;) {
        query = {};
        query.ray.org_x = segment.origin.x, query.ray.org_y = segment.origin.y, query.ray.org_z = segment.origin.z;
        query.ray.dir_x = segment.velocity.x, query.ray.dir_y = segment.velocity.y, query.ray.dir_z = segment.velocity.z;
        query.ray.tnear = tnear;
        query.ray.tfar = std::numeric_limits<float>::infinity();
        query.ray.mask = kLightMask;
        query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rays.handle(), &context, &query);
        if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        if (query.hit.geomID != segment.skip_geometry || query.hit.primID != segment.skip_primitive) return true;
        tnear = std::nextafter(query.ray.tfar, std::numeric_limits<float>::infinity());
    }
}

glm::vec3 hit_point(const Surface& surface, unsigned primitive, float u, float v) {
    const auto& tri = surface.mesh->triangles[primitive];
    const auto& p = surface.mesh->positions;
    return (1 - u - v) * p[tri.x] + u * p[tri.y] + v * p[tri.z];
}

// Start just off the surface on the side the path continues to, by the scale-aware offset.
glm::vec3 leave_surface(const glm::vec3& point, const glm::vec3& surface_normal, const glm::vec3& velocity) {
    return offset_ray_origin(point, glm::dot(surface_normal, velocity) >= 0 ? surface_normal : -surface_normal);
}

struct AvatarHit {
    int index;
    float t;
};

// The nearest sphere the segment's ray enters before t_max (in the ray's own units).
std::optional<AvatarHit> nearest_avatar(std::span<const Avatar> avatars, const Segment& segment, float t_max) {
    std::optional<AvatarHit> nearest;
    const glm::vec3& d = segment.velocity;
    float a = glm::dot(d, d);
    for (std::size_t i = 0; i < avatars.size(); ++i) {
        glm::vec3 m = segment.origin - avatars[i].centre;
        float b = glm::dot(m, d), c = glm::dot(m, m) - avatars[i].radius * avatars[i].radius;
        if (c > 0 && b > 0) continue;  // outside and moving away
        float discriminant = b * b - a * c;
        if (discriminant < 0) continue;
        float t = (-b - std::sqrt(discriminant)) / a;
        if (t < 0) continue;  // starting inside one: seen from within, it is not drawn
        float limit = nearest ? nearest->t : t_max;
        if (t < limit) nearest = AvatarHit{int(i), t};
    }
    return nearest;
}

}  // namespace

bool avatar_before(std::span<const Avatar> avatars, const glm::vec3& origin, const glm::vec3& direction, float t_max) {
    return nearest_avatar(avatars, Segment{origin, origin, direction}, t_max).has_value();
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

PathEnd trace_light_path(const Scene& scene, const RayScene& rays, const RayStart& start, int max_portal_crossings,
                         RTCIntersectContext& context, std::span<const Avatar> avatars) {
    PathEnd end;
    glm::vec3 intended = start.direction;
    int region = start.warped_region;
    float scale = start.scale, apparent = 0;
    auto velocity_in = [&](int r) {
        return r < 0 ? intended : warped_velocity(scene.regions[r].warped, intended);
    };
    Segment segment{start.origin, start.origin, velocity_in(region)};
    const int boundary_limit = boundary_crossing_limit(scene, max_portal_crossings);
    for (int boundary_crossings = 0;;) {
        RTCRayHit query;
        bool hit_surface = intersect(rays, segment, context, query);
        float surface_t = hit_surface ? query.ray.tfar : std::numeric_limits<float>::infinity();
        if (auto avatar = nearest_avatar(avatars, segment, surface_t)) {
            glm::vec3 point = segment.origin + segment.velocity * avatar->t;
            float length = glm::length(point - segment.from);
            apparent += length / scale;
            end.intended_distance += length / glm::length(segment.velocity);
            end.kind = PathEnd::Kind::Avatar;
            end.avatar = avatar->index;
            end.position = point;
            end.normal = glm::normalize(point - avatars[avatar->index].centre);
            end.direction = glm::normalize(segment.velocity);
            break;
        }
        if (!hit_surface) {
            end.kind = PathEnd::Kind::Sky;
            end.direction = glm::normalize(segment.velocity);
            break;
        }
        const Surface& surface = rays.surface(query.hit.geomID);
        const glm::vec3 point = hit_point(surface, query.hit.primID, query.hit.u, query.hit.v);
        // Measured from the surface left, not the offset origin, so offsets do not add up.
        float length = glm::length(point - segment.from);
        apparent += length / scale;
        end.intended_distance += length / glm::length(segment.velocity);
        const glm::vec3 normal = surface.normals[query.hit.primID];
        if (surface.kind == SurfaceKind::Object) {
            end.kind = PathEnd::Kind::Solid;
            end.position = point;
            end.direction = glm::normalize(segment.velocity);
            end.geometry = query.hit.geomID;
            end.primitive = query.hit.primID;
            end.u = query.hit.u, end.v = query.hit.v;
            break;
        }
        if (surface.kind == SurfaceKind::Portal) {
            if (end.portal_crossings == max_portal_crossings) {
                end.kind = PathEnd::Kind::Exhausted;
                break;
            }
            ++end.portal_crossings;
            const Portal& portal = scene.portals[surface.index];
            glm::vec3 exit = portal_point(portal.transform, point);
            intended = portal_direction(portal.transform, intended);
            scale = float(portal_scale(portal.transform, scale));
            // Where the exit lies decides the region the path continues in.
            region = warped_region_at(scene, exit);
            segment.velocity = velocity_in(region);
            glm::vec3 exit_normal = portal_direction(portal.transform, normal);
            segment.from = exit;
            segment.origin = leave_surface(exit, exit_normal, segment.velocity);
            if (portal.twin >= 0) {
                segment.skip_geometry = rays.portal_geometry(portal.twin);
                segment.skip_primitive = query.hit.primID;  // the twin's triangles mirror ours
            } else {
                segment.skip_geometry = RTC_INVALID_GEOMETRY_ID;
            }
            continue;
        }
        // A warped region's boundary: entering when moving against its outward normal.
        if (++boundary_crossings > boundary_limit) {
            end.kind = PathEnd::Kind::Exhausted;
            break;
        }
        bool entering = glm::dot(normal, segment.velocity) < 0;
        if (entering) {
            region = surface.index;
        } else if (region == surface.index) {
            region = -1;
        }
        segment.velocity = velocity_in(region);
        segment.from = point;
        segment.origin = leave_surface(point, normal, segment.velocity);
        segment.skip_geometry = query.hit.geomID;
        segment.skip_primitive = query.hit.primID;
    }
    end.apparent_distance = apparent;
    end.scale = scale;
    return end;
}

}  // namespace bolyai
