// The path of a ray of light through the space: straight segments between surfaces, crossing
// portals and the boundaries of warped regions by the laws of space/laws.h, until it meets a
// solid, leaves the scene, or runs out of portal crossings. The path's state is kept in T:
// float for interactive frames, double for references (each segment goes to Embree as a float ray).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#include <embree3/rtcore.h>

#include "scene/scene.h"
#include "space/laws.h"
#include "space/ray_packet.h"
#include "space/ray_scene.h"
#include "util/lanes.h"

namespace bolyai {

// How closely a path in a rotating region follows its curve, by straight chords (each a segment
// Embree traces): a chord turns the path by at most max_turn (radians), and strays from the curve
// by at most max_stray_per_distance times the distance the viewer sees it at (in world units: a
// pixel's footprint, times the pixels the bound allows). Defaults: a third of a pixel of a
// 600-row, 90-degree view, and 20 degrees.
struct ChordBound {
    double max_turn = 0.349;
    double max_stray_per_distance = 1.1e-3;
    // The bound of a view `height` pixels high seeing fov_deg vertically: pixels of stray, and
    // degrees of turn.
    static ChordBound for_view(double pixels, double turn_deg, double fov_deg, int height) {
        return {glm::radians(turn_deg), pixels * 2 * std::tan(glm::radians(fov_deg) / 2) / height};
    }
};

template <typename T>
struct BasicRayStart {
    Vec3<T> origin;
    Vec3<T> direction;        // unit: the intended direction (outside any warped region)
    int warped_region = -1;   // the warped region the origin lies in, or -1
    T scale = 1;
    // Where rotating regions turn the path: the viewer's frame's up axis (the frame without
    // pitch; a camera's, or a body's), and the rotating regions the origin lies in.
    Vec3<T> up{0, 1, 0};
    TurningRegions turning{};
    ChordBound chords{};
};
using RayStart = BasicRayStart<float>;

// What a path did, step by step, for `bolyai probe` and the tests: where each segment ends and why.
struct PathEvent {
    enum class Kind { Chord, EnterRegion, LeaveRegion, Portal, Solid, Avatar, Sky, Exhausted } kind;
    glm::dvec3 point;  // the segment's end (for the sky: its start)
    int index = -1;    // the region, portal, or the object met; the avatar
};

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
    int boundary_crossings = 0;  // of warped regions' boundaries, each of those lying on one another counted

    // The same end in another precision (a double path's end shaded by the float shading law).
    template <typename U>
    explicit operator BasicPathEnd<U>() const {
        return {kind, Vec3<U>(position), Vec3<U>(direction), geometry, primitive, avatar, Vec3<U>(normal), u, v,
                U(apparent_distance), U(scale), U(intended_distance), portal_crossings, boundary_crossings};
    }
};
using PathEnd = BasicPathEnd<float>;

// The index of the warped region containing the point, or -1 (regions that bend rays do not
// overlap, so there is at most one).
int warped_region_at(const Scene& scene, const glm::vec3& point);

// For a packet of rays, sixteen at a time, in loops the compiler vectorises: nearest[k] is the
// avatar that ray k, (ox, oy, oz)[k] + t * (dx, dy, dz)[k] for t < t_max[k], enters first (from
// outside: seen from within, one is not drawn), at t = t_hit[k], or -1 where it enters none. The
// second form for rays from one origin (a camera's primary rays).
inline constexpr int kAvatarTestLanes = kLanes;
void avatars_before(std::span<const Avatar> avatars, const float* ox, const float* oy, const float* oz, const float* dx,
                    const float* dy, const float* dz, const float* t_max, int* nearest, float* t_hit);
void avatars_before(std::span<const Avatar> avatars, const glm::vec3& origin, const float* dx, const float* dy,
                    const float* dz, const float* t_max, int* nearest, float* t_hit);

// Where a path stands between two segments, as LightPathPacket hands a lane over to a LightPath.
struct PathState {
    glm::vec3 from{0}, origin{0};  // as BasicLightPath's from_ and origin_
    glm::vec3 intended{0};         // unit
    int region = -1;
    float scale = 1;
    float apparent_distance = 0, intended_distance = 0;
    int boundary_crossings = 0, portal_crossings = 0;
    unsigned skip_geometry = RTC_INVALID_GEOMETRY_ID, skip_primitive = 0;
    glm::vec3 up{0, 1, 0};  // the frame's, as BasicRayStart's (a packet's lanes have crossed no portal)
    ChordBound chords{};
};

// Region boundaries are crossed at most twice per region per straight segment, so a path has
// at most this many boundary crossings in all; beyond it, something is degenerate (or a curved
// path circles in and out) and the path ends as exhausted rather than looping.
int boundary_crossing_limit(int regions, int max_portal_crossings);

// One ray's path, step by step, so that many can be advanced together: ask it for its current
// segment, find the segment's nearest hit (in 16-wide packets or one by one), hand the hit back.
template <typename T>
class BasicLightPath {
public:
    BasicLightPath() = default;
    BasicLightPath(const Scene& scene, const RayScene& rays, const BasicRayStart<T>& start, int max_portal_crossings,
                   std::span<const Avatar> avatars);

    // Takes on a path another stepper brought this far.
    BasicLightPath(const Scene& scene, const RayScene& rays, const PathState& state, int max_portal_crossings,
                   std::span<const Avatar> avatars) requires std::is_same_v<T, float>;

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
    // Finds the nearest hit itself, with one rtcIntersect1; inside rotating regions, along the
    // next chord of the curve.
    void advance_single(RTCIntersectContext& context);
    // Inside a rotating region the path is curved: it traces its chords itself, with
    // advance_single, until it leaves or ends.
    bool turning() const { return turning_.count > 0; }
    // A path that circles in one for this many chords (a whole turn takes 2 pi / max_turn of
    // them) is taken as exhausted.
    static constexpr int kMaxChords = 1 << 14;
    // Keeps what the path does in events (null: nothing), until the path is gone.
    void record(std::vector<PathEvent>* events) { events_ = events; }

private:
    // Continues in the region (-1: none): its velocity there, and what follows from it.
    void move_into(int region);
    void cover(T world_length);  // the segment just travelled, from from_
    void cross_portal(int portal, unsigned primitive, const Vec3<T>& point, const glm::vec3& normal);
    // Crosses the boundary of the region (normal: the triangle's outward one) arriving with the
    // given velocity; false if that was one crossing too many (the path then ends exhausted).
    bool cross_boundary(int region, const glm::vec3& normal, const Vec3<T>& arrival, const Vec3<T>& point);
    // Ends the path on the nearest avatar the segment's ray enters before t_max, if any.
    bool meets_avatar_before(T t_max);
    void go_on_from(const Vec3<T>& point, const glm::vec3& normal, unsigned geometry, unsigned primitive);
    void finish(PathEndKind kind);
    void note(PathEvent::Kind kind, const Vec3<T>& point, int index = -1) const {
        if (events_) events_->push_back({kind, glm::dvec3(point), index});
    }
    // Rotating regions (space/turning_path.cpp).
    bool cross_rotating_boundary(int region, bool entering, const Vec3<T>& point);
    void turn_to(const Vec3<T>& point);  // the frame turned for the way from turned_at_
    // The turn's constants for the regions the path is now in, from looking_ at turned_at_.
    void settle_turn();
    // looking_.frame as the path has turned since (the one-axis turn keeps it only at its start).
    void catch_up_frame();
    struct Chord {
        Vec3<T> direction;  // unit
        T length;           // infinite where the curve is straight
        bool traced;        // false: the curve up to the chord's end meets nothing (free space)
        // At most how long a chord that crosses a portal or a region boundary may be: where it
        // crosses is where the turn goes on from, and a stray there turns all the path beyond.
        double crossing_length;
    };
    // How far along its curve, from where it stands, nothing can meet the path.
    double free_reach() const;
    // The next chord, given that reach.
    Chord next_chord(double free_reach) const;
    // Where the regions turn the frame about different axes: the curve's way for that length.
    glm::dvec3 way_in_steps(double length, double turn_rate) const;
    void end_chord(T length);  // the chord met nothing: on from its end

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
    int max_portal_crossings_ = 0, boundary_limit_ = 0;
    unsigned skip_geometry_ = RTC_INVALID_GEOMETRY_ID, skip_primitive_ = 0;
    BasicPathEnd<T> end_;
    bool done_ = false;
    // The state of a flying body looking along the path: its up axis outside rotating regions;
    // inside, the regions, the frame and where it was last turned to, and the chords so far.
    Vec3<T> up_{0, 1, 0};
    TurningRegions turning_;
    LookingFrame looking_;
    glm::dvec3 turned_at_{0};
    // Where every region the path is in turns the frame about one axis b of its own (one region;
    // scene 8's two), that axis stays fixed in the world, u = frame b, and the direction turns
    // about it by theta = k . (x - start), k the regions' axes weighted by their rates: the
    // curve's constants in the world, worked out when the path enters or leaves a region.
    struct TurnAboutOneAxis {
        bool holds = false;
        glm::dvec3 u{0}, k{0}, start{0};  // start: where theta = 0
        glm::dquat frame{1, 0, 0, 0};     // looking_.frame at theta = 0
        glm::dvec3 on_axis{0}, across{0}, aside{0};     // the direction at theta = 0, about u
        glm::dvec3 up_on_axis{0}, up_across{0}, up_aside{0};  // the frame's up axis likewise
        double rate_on_axis = 0, rate_across = 0, rate_aside = 0;  // k . on_axis, across, aside
        double bend = 0;  // |b x looking(pitch)|: the curvature per unit of theta's rate
    };
    TurnAboutOneAxis one_axis_;
    double cos_theta_ = 1, sin_theta_ = 0, theta_ = 0;
    // The length chords keep to since one crossed a portal or boundary while longer than that
    // allows (until the path takes the crossing).
    double crossing_cap_ = std::numeric_limits<double>::infinity();
    ChordBound chords_;
    int chord_count_ = 0;
    std::vector<PathEvent>* events_ = nullptr;
};
using LightPath = BasicLightPath<float>;

// Sixteen light paths stepped together in structure-of-arrays loops that the compiler
// vectorises, for the steps most paths take: ending on a solid, an avatar or in the sky,
// crossing a portal or the boundary of a warped region, running out of crossings. Every other
// step (a triangle to look beyond, a portal whose exit may lie in a warped region) is
// LightPath's: the packet hands the lane over, with its state, and a LightPath takes the step
// and the rest of the path.
class LightPathPacket {
public:
    static constexpr int kLanes = bolyai::kLanes;

    // What the packet needs of a scene, flattened once, so that each lane's lookups are gathers:
    // per geometry its kind, and for portals and warped region boundaries their triangles'
    // corners and normals, how crossing them maps points and directions, and the region beyond;
    // per region (shifted by one: index 0 is "no region") its warp.
    class Tables {
    public:
        Tables(const Scene& scene, const RayScene& rays);

    private:
        friend class LightPathPacket;
        // What crossing a geometry does: points go to k R p + t, directions and normals to R d,
        // lengths to k l (k R and R stored row by row). A boundary's map is the identity.
        static constexpr int kPointMap = 0, kTranslation = 9, kRotation = 12, kScale = 21, kMapFloats = 22;
        std::vector<std::int32_t> step_;         // per geometry: what the packet does on meeting it
        std::vector<int> first_triangle_;        // per geometry, into corners_ and normals_
        std::vector<int> region_;                // per geometry: the region a boundary bounds, or a portal's exit lies in
        std::vector<unsigned> lands_on_;         // per geometry: whose triangle a crossing leaves it on (a portal's twin)
        std::vector<float> map_;                 // per geometry, kMapFloats
        std::vector<float> corners_, normals_;   // 9 and 3 floats per crossed triangle
        std::vector<float> warp_factor_, axis_x_, axis_y_, axis_z_;  // per region + 1: sigma * i, a
        int regions_ = 0;
    };

    // Starts the paths of the lanes set in `lanes` from origin, lane k's along the unit
    // direction (dx, dy, dz)[k], in the warped region (-1: none), at scale 1, allowed
    // max_portal_crossings and the boundary crossing limit that goes with it in a LightPath.
    // Other lanes keep what they had; after clear(), they are inactive.
    void start(std::uint32_t lanes, const glm::vec3& origin, const float* dx, const float* dy, const float* dz,
               int warped_region, int max_portal_crossings, const Tables& tables);
    void clear() { active_ = ended_ = 0; }

    // Lanes whose path goes on in the packet, and those whose path has ended in it.
    std::uint32_t active() const { return active_; }
    std::uint32_t ended() const { return ended_; }
    // Every lane's ray for the next segment, as LightPath's origin() and velocity(): the active
    // lanes' current segments, and for the others the ray from idle_origin along idle_d (one
    // Embree accepts in the lanes it leaves out).
    void segments(const glm::vec3& idle_origin, const float* idle_dx, const float* idle_dy, const float* idle_dz, float* ox,
                  float* oy, float* oz, float* dx, float* dy, float* dz) const;

    // Takes the step of every active lane whose segment's nearest hit is in hits, or ends it on
    // the avatar avatar[k] at avatar_t[k] where it meets one first (avatars_before of the
    // segments, up to the hits; null where there are no avatars). Returns the lanes handed over:
    // they are no longer active, and state(lane) is where a LightPath with the same avatars takes
    // them on, with this same hit.
    std::uint32_t advance(const PacketHits& hits, const Tables& tables, const int* avatar = nullptr,
                          const float* avatar_t = nullptr);
    PathState state(int lane) const;
    // Where the ended lanes' paths end (other lanes': unused), all sixteen copied at once: read
    // one by one straight from the packet, they would wait on the vector stores that wrote them.
    struct Ends {
        alignas(64) int kind[kLanes];  // PathEndKind: Solid, Avatar, Sky or Exhausted
        alignas(64) int avatar[kLanes];
        alignas(64) float px[kLanes], py[kLanes], pz[kLanes];       // an avatar's hit
        alignas(64) unsigned geometry[kLanes], primitive[kLanes];
        alignas(64) float u[kLanes], v[kLanes];                     // a solid's hit (its position left out)
        alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];       // unit direction of travel at the end
        alignas(64) float apparent_distance[kLanes], intended_distance[kLanes];  // the first times the end's scale
        alignas(64) int portal_crossings[kLanes];
    };
    void ends(Ends& out) const;

private:
    std::uint32_t active_ = 0, ended_ = 0;
    alignas(64) float fx_[kLanes], fy_[kLanes], fz_[kLanes];  // from
    alignas(64) float ox_[kLanes], oy_[kLanes], oz_[kLanes];  // origin
    alignas(64) float vx_[kLanes], vy_[kLanes], vz_[kLanes];  // velocity
    alignas(64) float ix_[kLanes], iy_[kLanes], iz_[kLanes];  // intended
    alignas(64) float per_world_[kLanes], scale_[kLanes], apparent_[kLanes], intended_distance_[kLanes];
    alignas(64) int region_[kLanes], boundary_crossings_[kLanes], boundary_limit_[kLanes];
    alignas(64) int portal_crossings_[kLanes], portal_limit_[kLanes];
    alignas(64) unsigned skip_geometry_[kLanes], skip_primitive_[kLanes];
    alignas(64) int end_kind_[kLanes], end_avatar_[kLanes];
    alignas(64) float end_x_[kLanes], end_y_[kLanes], end_z_[kLanes];
    alignas(64) unsigned end_geometry_[kLanes], end_primitive_[kLanes];
    alignas(64) float end_u_[kLanes], end_v_[kLanes];
};

// T defaults to float and is never deduced, so a braced start is a float one.
template <typename T = float>
BasicPathEnd<T> trace_light_path(const Scene& scene, const RayScene& rays, const std::type_identity_t<BasicRayStart<T>>& start,
                                 int max_portal_crossings, RTCIntersectContext& context,
                                 std::span<const Avatar> avatars = {});

}  // namespace bolyai
