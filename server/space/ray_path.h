// The path of a ray of light through the space: straight segments between surfaces, crossing
// portals and the boundaries of warped regions by the laws of space/laws.h, until it meets a
// solid, leaves the scene, or runs out of portal crossings. The path's state is kept in T:
// float for interactive frames, double for references (each segment goes to Embree as a float ray).
#pragma once

#include <span>
#include <type_traits>

#include <embree3/rtcore.h>

#include "scene/scene.h"
#include "space/laws.h"
#include "space/ray_scene.h"

namespace bolyai {

template <typename T>
struct BasicRayStart {
    Vec3<T> origin;
    Vec3<T> direction;        // unit: the intended direction (outside any warped region)
    int warped_region = -1;   // the warped region the origin lies in, or -1
    T scale = 1;
};
using RayStart = BasicRayStart<float>;

// Another viewer's body as light sees it: a sphere, met wherever paths go, through portals too.
struct Avatar {
    glm::vec3 centre;
    float radius;
    glm::vec3 colour{0.8f};  // for shading; light paths only meet it
};

enum class PathEndKind { Solid, Avatar, Sky, Exhausted };

template <typename T>
struct BasicPathEnd {
    using Kind = PathEndKind;
    Kind kind = Kind::Sky;
    Vec3<T> position{0};      // Solid: the hit point, from the triangle's own coordinates
    Vec3<T> direction{0};     // unit direction of travel at the end (sky lookup, shading)
    unsigned geometry = RTC_INVALID_GEOMETRY_ID, primitive = 0;
    int avatar = -1;          // Avatar: which one
    Vec3<T> normal{0};        // Avatar: the sphere's outward normal at the hit
    float u = 0, v = 0;       // barycentrics of the hit, as Embree found them
    // Distance as it appears to the viewer: the length of each segment (in a warped region the
    // shorter of its world and intended lengths) divided by the ray's scale on it; times the
    // final scale, it gives the world size of a pixel's footprint.
    T apparent_distance = 0;
    T scale = 1;
    // Sum of the segments' lengths in intended units (inside a warped region a unit of intended
    // distance moves the ray by W r): what a body walking the same path would have to cover.
    T intended_distance = 0;
    int portal_crossings = 0;

    // The same end in another precision (a double path's end shaded by the float shading law).
    template <typename U>
    explicit operator BasicPathEnd<U>() const {
        return {kind, Vec3<U>(position), Vec3<U>(direction), geometry, primitive, avatar, Vec3<U>(normal), u, v,
                U(apparent_distance), U(scale), U(intended_distance), portal_crossings};
    }
};
using PathEnd = BasicPathEnd<float>;

// The index of the warped region containing the point, or -1 (regions that bend rays do not
// overlap, so there is at most one).
int warped_region_at(const Scene& scene, const glm::vec3& point);

// For a packet of rays from one origin (a camera's primary rays), sixteen at a time, in loops the
// compiler vectorises: meets[k] is -1 where ray k, origin + t * (dx[k], dy[k], dz[k]) for
// t < t_max[k], enters one of the avatars (from outside: seen from within, one is not drawn), else 0.
inline constexpr int kAvatarTestLanes = 16;
void avatars_before(std::span<const Avatar> avatars, const glm::vec3& origin, const float* dx, const float* dy,
                    const float* dz, const float* t_max, int* meets);

// One ray's path, step by step, so that many can be advanced together: ask it for its current
// segment, find the segment's nearest hit (in 16-wide packets or one by one), hand the hit back.
template <typename T>
class BasicLightPath {
public:
    BasicLightPath() = default;
    BasicLightPath(const Scene& scene, const RayScene& rays, const BasicRayStart<T>& start, int max_portal_crossings,
                   std::span<const Avatar> avatars);

    bool done() const { return done_; }
    const BasicPathEnd<T>& end() const { return end_; }
    // The current segment's ray as Embree traces it: origin + t * velocity (t in intended units).
    glm::vec3 origin() const { return glm::vec3(origin_); }
    glm::vec3 velocity() const { return glm::vec3(velocity_); }
    // The triangle the segment starts on, which its hit must not be (retrace beyond it).
    bool skips(unsigned geometry, unsigned primitive) const;
    // The segment's nearest hit (geometry RTC_INVALID_GEOMETRY_ID: none): crosses a portal or a
    // region boundary by the element laws, or ends the path.
    void advance(unsigned geometry, unsigned primitive, float u, float v, float t);
    // Finds the nearest hit itself, with one rtcIntersect1.
    void advance_single(RTCIntersectContext& context);

private:
    // Continues in the region (-1: none): its velocity there, and what follows from it.
    void move_into(int region);
    void cover(T world_length);  // the segment just travelled, from from_
    void finish(PathEndKind kind);

    const Scene* scene_ = nullptr;
    const RayScene* rays_ = nullptr;
    std::span<const Avatar> avatars_;
    Vec3<T> from_{0};      // where the segment starts, on the surface it leaves
    Vec3<T> origin_{0};    // where its ray starts: just off that surface
    Vec3<T> velocity_{0};  // world displacement per unit of intended distance
    T intended_per_world_ = 1;  // 1 / |velocity_|
    Vec3<T> intended_{0};  // the direction outside any warped region
    int region_ = -1;
    T scale_ = 1, apparent_ = 0;
    int max_portal_crossings_ = 0, boundary_limit_ = 0, boundary_crossings_ = 0;
    unsigned skip_geometry_ = RTC_INVALID_GEOMETRY_ID, skip_primitive_ = 0;
    BasicPathEnd<T> end_;
    bool done_ = false;
};
using LightPath = BasicLightPath<float>;

// T defaults to float and is never deduced, so a braced start is a float one.
template <typename T = float>
BasicPathEnd<T> trace_light_path(const Scene& scene, const RayScene& rays, const std::type_identity_t<BasicRayStart<T>>& start,
                                 int max_portal_crossings, RTCIntersectContext& context,
                                 std::span<const Avatar> avatars = {});

}  // namespace bolyai
