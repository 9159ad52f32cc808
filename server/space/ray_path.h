// The path of a ray of light through the space: straight segments between surfaces, crossing
// portals and the boundaries of warped regions by the laws of space/laws.h, until it meets a
// solid, leaves the scene, or runs out of portal crossings.
#pragma once

#include <span>

#include <embree3/rtcore.h>

#include "scene/scene.h"
#include "space/ray_scene.h"

namespace bolyai {

struct RayStart {
    glm::vec3 origin;
    glm::vec3 direction;      // unit: the intended direction (outside any warped region)
    int warped_region = -1;   // the warped region the origin lies in, or -1
    float scale = 1;
};

// Another viewer's body as light sees it: a sphere, met wherever paths go, through portals too.
struct Avatar {
    glm::vec3 centre;
    float radius;
    glm::vec3 colour{0.8f};  // for shading; light paths only meet it
};

struct PathEnd {
    enum class Kind { Solid, Avatar, Sky, Exhausted } kind = Kind::Sky;
    glm::vec3 position{0};    // Solid: the hit point, from the triangle's own coordinates
    glm::vec3 direction{0};   // unit direction of travel at the end (sky lookup, shading)
    unsigned geometry = RTC_INVALID_GEOMETRY_ID, primitive = 0;
    int avatar = -1;          // Avatar: which one
    glm::vec3 normal{0};      // Avatar: the sphere's outward normal at the hit
    float u = 0, v = 0;       // barycentrics of the hit
    // Distance as it appears to the viewer: world length of each segment divided by the ray's
    // scale on it, times the final scale, gives the world size of a pixel's footprint.
    float apparent_distance = 0;
    float scale = 1;
    // Sum of the segments' lengths in intended units (inside a warped region a unit of intended
    // distance moves the ray by W r): what a body walking the same path would have to cover.
    float intended_distance = 0;
    int portal_crossings = 0;
};

// The index of the warped region containing the point, or -1 (regions that bend rays do not
// overlap, so there is at most one).
int warped_region_at(const Scene& scene, const glm::vec3& point);

// Whether the ray origin + t*direction (t < t_max) meets one of the avatars.
bool avatar_before(std::span<const Avatar> avatars, const glm::vec3& origin, const glm::vec3& direction, float t_max);

// One ray's path, step by step, so that many can be advanced together: ask it for its current
// segment, find the segment's nearest hit (in 16-wide packets or one by one), hand the hit back.
class LightPath {
public:
    LightPath() = default;
    LightPath(const Scene& scene, const RayScene& rays, const RayStart& start, int max_portal_crossings,
              std::span<const Avatar> avatars);

    bool done() const { return done_; }
    const PathEnd& end() const { return end_; }
    // The current segment's ray: origin + t * velocity (t in intended units).
    const glm::vec3& origin() const { return origin_; }
    const glm::vec3& velocity() const { return velocity_; }
    // The triangle the segment starts on, which its hit must not be (retrace beyond it).
    bool skips(unsigned geometry, unsigned primitive) const;
    // The segment's nearest hit (geometry RTC_INVALID_GEOMETRY_ID: none): crosses a portal or a
    // region boundary by the element laws, or ends the path.
    void advance(unsigned geometry, unsigned primitive, float u, float v, float t);
    // Finds the nearest hit itself, with one rtcIntersect1.
    void advance_single(RTCIntersectContext& context);

private:
    glm::vec3 velocity_in(int region) const;
    void finish(PathEnd::Kind kind);

    const Scene* scene_ = nullptr;
    const RayScene* rays_ = nullptr;
    std::span<const Avatar> avatars_;
    glm::vec3 from_{0};      // where the segment starts, on the surface it leaves
    glm::vec3 origin_{0};    // where its ray starts: just off that surface
    glm::vec3 velocity_{0};  // world displacement per unit of intended distance
    glm::vec3 intended_{0};  // the direction outside any warped region
    int region_ = -1;
    float scale_ = 1, apparent_ = 0;
    int max_portal_crossings_ = 0, boundary_limit_ = 0, boundary_crossings_ = 0;
    unsigned skip_geometry_ = RTC_INVALID_GEOMETRY_ID, skip_primitive_ = 0;
    PathEnd end_;
    bool done_ = false;
};

PathEnd trace_light_path(const Scene& scene, const RayScene& rays, const RayStart& start, int max_portal_crossings,
                         RTCIntersectContext& context, std::span<const Avatar> avatars = {});

}  // namespace bolyai
