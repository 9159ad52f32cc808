// Primary rays without Embree (render/primary_visibility.h) against Embree's own answers for the
// same rays, and against gaps between triangles that share an edge.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "render/camera.h"
#include "render/eye_views.h"
#include "render/primary_visibility.h"
#include "scene/load.h"
#include "scene/mesh.h"
#include "space/laws.h"
#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {
namespace {

// One frame's primary rays, packet by packet, as the renderer makes them (pixel centres, or
// jittered within the pixel), warped by the region the eye is in.
struct Frame {
    PrimaryVisibility::Eye eye;
    Warp<float> warp;
    bool warped;
    float jitter;
};

struct PacketRaysOf {
    alignas(64) int valid[kLanes];
    alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes];
};

PacketRaysOf packet_rays(const Frame& frame, int bx, int by, std::mt19937& random) {
    std::uniform_real_distribution<float> within(-frame.jitter, frame.jitter);
    PacketRaysOf rays;
    for (int k = 0; k < kLanes; ++k) {
        const int x = bx + k % kPacketSide, y = by + k / kPacketSide;
        rays.valid[k] = x < frame.eye.width && y < frame.eye.height ? -1 : 0;
        const glm::vec3 c = camera_ray_direction(float(x) + 0.5f + within(random), float(y) + 0.5f + within(random),
                                                 frame.eye.width, frame.eye.height, frame.eye.tan_half_fov);
        glm::vec3 d = glm::normalize(frame.eye.to_world * c);
        if (frame.warped) d = frame.warp(d);
        rays.ox[k] = frame.eye.origin.x, rays.oy[k] = frame.eye.origin.y, rays.oz[k] = frame.eye.origin.z;
        rays.dx[k] = d.x, rays.dy[k] = d.y, rays.dz[k] = d.z;
    }
    return rays;
}

Frame frame_at(const Scene& scene, const glm::vec3& eye, double yaw_deg, double pitch_deg, int width, int height, float jitter) {
    const int region = warped_region_at(scene, eye);
    const Warp<float> warp(region >= 0 ? scene.regions[region].warped : WarpedRegion{});
    Frame frame{{eye, glm::mat3_cast(glm::quat(orientation_from_yaw_pitch(yaw_deg, pitch_deg))), glm::mat3(1), width, height,
                 float(std::tan(glm::radians(scene.fov_deg) / 2))},
                warp, region >= 0, jitter};
    if (frame.warped)
        for (int axis = 0; axis < 3; ++axis) frame.eye.warp[axis] = warp(frame.eye.warp[axis]);
    return frame;
}

// Whether the ray's point at t lies within a few float roundings of an edge of the triangle: at
// a convex solid's silhouette, Embree's rounding and ours may put such a ray on either side, so
// that one meets the solid and the other the surface behind it.
bool grazes_an_edge(const RayScene& rays, unsigned geometry, unsigned primitive, const PacketRaysOf& r, int k, float t) {
    const TriangleMesh& mesh = *rays.surface(geometry).mesh;
    const glm::dvec3 origin(r.ox[k], r.oy[k], r.oz[k]), point = origin + double(t) * glm::dvec3(r.dx[k], r.dy[k], r.dz[k]);
    // Float coordinates round to about 6e-8 of their size: a few dozen roundings.
    const double within = 2e-6 * (glm::length(origin) + glm::length(point - origin));
    for (int edge = 0; edge < 3; ++edge) {
        const glm::dvec3 from(mesh.positions[mesh.triangles[primitive][edge]]),
            to(mesh.positions[mesh.triangles[primitive][(edge + 1) % 3]]);
        const double along = std::clamp(glm::dot(point - from, to - from) / glm::dot(to - from, to - from), 0.0, 1.0);
        if (glm::length(point - (from + along * (to - from))) <= within) return true;
    }
    return false;
}

struct Agreement {
    int rays = 0, other_triangle = 0, served = 0, packets = 0;
};

// Every packet of the frame both ways: the same triangle with the same u, v and t, or, at an edge
// both triangles share a point of, another triangle at the same t, or, where one of the two
// grazes a solid's edge, the surface behind it.
Agreement compare_with_embree(const RayScene& rays, const PrimaryVisibility& visibility, const Frame& frame, std::mt19937& random) {
    PrimaryVisibility::View view;
    visibility.prepare(frame.eye, view);
    EXPECT_TRUE(view.serves());
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    Agreement agreement;
    for (int by = 0; by < frame.eye.height; by += kPacketSide) {
        for (int bx = 0; bx < frame.eye.width; bx += kPacketSide) {
            const PacketRaysOf r = packet_rays(frame, bx, by, random);
            PacketHits ours, embree;
            ++agreement.packets;
            if (!visibility.intersect(view, bx, by, r.valid, r.dx, r.dy, r.dz, ours)) continue;
            ++agreement.served;
            intersect_packet(r.valid, rays.handle(), context, {r.ox, r.oy, r.oz, r.dx, r.dy, r.dz}, kLightMask, embree);
            for (int k = 0; k < kLanes; ++k) {
                SCOPED_TRACE(testing::Message() << "packet (" << bx << ", " << by << ") lane " << k);
                if (!r.valid[k]) {
                    EXPECT_EQ(ours.geometry[k], RTC_INVALID_GEOMETRY_ID);
                    EXPECT_EQ(ours.t[k], -std::numeric_limits<float>::infinity());
                    continue;
                }
                ++agreement.rays;
                // Embree leaves the primitive of a ray that met nothing as it was.
                const bool same = ours.geometry[k] == embree.geometry[k] &&
                                  (ours.geometry[k] == RTC_INVALID_GEOMETRY_ID || ours.primitive[k] == embree.primitive[k]);
                // Surfaces lying on one another (scene 8's two regions over one box) are met
                // together, whichever of them a traversal finds first.
                bool stacked = false;
                if (!same && ours.geometry[k] != RTC_INVALID_GEOMETRY_ID && embree.geometry[k] != RTC_INVALID_GEOMETRY_ID)
                    for (const SurfaceTriangle& other : rays.stacked_on(ours.geometry[k], ours.primitive[k]))
                        stacked = stacked || (other.geometry == embree.geometry[k] && other.primitive == embree.primitive[k]);
                if (!same && !stacked) ++agreement.other_triangle;
                auto grazes = [&](const PacketHits& hits) {
                    return hits.geometry[k] != RTC_INVALID_GEOMETRY_ID &&
                           grazes_an_edge(rays, hits.geometry[k], hits.primitive[k], r, k, hits.t[k]);
                };
                if (!same && (grazes(ours) || grazes(embree))) continue;
                if (embree.geometry[k] == RTC_INVALID_GEOMETRY_ID || ours.geometry[k] == RTC_INVALID_GEOMETRY_ID) {
                    EXPECT_TRUE(same) << "one of the two met nothing: ours " << ours.geometry[k] << ", Embree " << embree.geometry[k];
                    continue;
                }
                const float t = embree.t[k];
                EXPECT_NEAR(ours.t[k], t, 1e-4f * t) << (same ? "same triangle" : "another triangle");
                if (!same) continue;
                EXPECT_NEAR(ours.u[k], embree.u[k], 1e-4f);
                EXPECT_NEAR(ours.v[k], embree.v[k], 1e-4f);
            }
        }
    }
    return agreement;
}

// Along each scene's benchmark path, frames looking ahead and turned, their rays jittered within
// their pixels: the hits are Embree's, but for at most one ray in ten thousand, met at an edge
// (where Embree, with its own rounding, may pick the triangle on the edge's other side). Rays
// through pixel centres are left out: on these paths many pass exactly through an edge (a tunnel's
// roof at z = 0 seen from z = 145.45... on pixel row 37.5), where either side is right.
TEST(PrimaryVisibility, MeetsWhatEmbreeMeetsInEveryThesisAndShowcaseScene) {
    struct Path {
        const char* scene;
        glm::vec3 from, to;
    };
    const Path paths[] = {
        {"thesis/1-3d-portal.json", {-150, 0, 700}, {-150, 0, 300}},
        {"thesis/2-simple-portal.json", {0, 0, 0}, {0, 0, -300}},
        {"thesis/3-infinite-tunnel.json", {0, 0, 0}, {0, 0, -600}},
        {"thesis/4-compressed-tunnel.json", {650, 0, 400}, {650, 0, -300}},
        {"thesis/5-expanded-tunnel.json", {650, 0, 400}, {650, 0, -300}},
        {"thesis/6-shrinking-tunnel.json", {650, 0, 400}, {650, 0, -200}},
        {"thesis/7-rotating-tunnel.json", {650, 0, 400}, {650, 0, -300}},
        {"thesis/8-rotating-tunnel-2.json", {750, 0, 400}, {750, 0, -300}},
        {"showcase/door-onto-ceiling.json", {0, 0, 300}, {0, 0, -300}},
        {"showcase/small-door-giant-room.json", {0, 0, 400}, {0, 0, -200}},
        {"showcase/bigger-inside.json", {0, 0, 400}, {0, 0, -500}},
    };
    std::mt19937 random(11);
    for (const Path& path : paths) {
        SCOPED_TRACE(path.scene);
        auto loaded = load_scene(std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes" / path.scene);
        ASSERT_TRUE(loaded.ok()) << loaded.error();
        const Scene& scene = loaded.value();
        const RayScene rays(scene);
        const PrimaryVisibility visibility(rays);
        ASSERT_TRUE(visibility.serves());
        Agreement all;
        bool eye_warped = false;
        for (int step = 0; step < 5; ++step) {
            const glm::vec3 eye = glm::vec3(glm::dvec3(path.from + (path.to - path.from) * (float(step) / 4)) - scene.anchor);
            for (const auto& [yaw, pitch] : {std::pair{0.0, 0.0}, {35.0, -20.0}}) {
                const Frame frame = frame_at(scene, eye, yaw, pitch, 160, 120, 0.5f);
                eye_warped = eye_warped || frame.warped;
                const Agreement one = compare_with_embree(rays, visibility, frame, random);
                all.rays += one.rays, all.other_triangle += one.other_triangle, all.served += one.served,
                    all.packets += one.packets;
            }
        }
        EXPECT_LE(all.other_triangle, all.rays / 10000) << "of " << all.rays << " rays";
        EXPECT_GT(all.served, all.packets / 2) << "packets left to Embree";
        if (scene.regions.size() == 1 && scene.regions[0].warps_light() && scene.portals.empty()) {
            EXPECT_TRUE(eye_warped) << "the path was to reach the warped region";
        }
    }
}

// Segments beyond a face: how many rays went on, met what Embree met (and were compared), or met
// another triangle.
struct BeyondCount {
    int rays = 0, compared = 0, other_triangle = 0;
};

// Lane k of our hits beyond a face (next: the rays from the view's eye, starting at t_min) against
// Embree's (from: traced from kBeyond past the crossing): the same triangle at the same point, or
// another one only where either ray grazes an edge. Whether both met the same solid, from which
// the path goes on.
bool meets_what_embree_meets(const RayScene& rays, const PacketHits& ours, const PacketHits& embree, const PacketRaysOf& next,
                             const PacketRaysOf& from, const float* t_min, float beyond, int k, BeyondCount& count) {
    ++count.rays;
    const bool same = ours.geometry[k] == embree.geometry[k] &&
                      (ours.geometry[k] == RTC_INVALID_GEOMETRY_ID || ours.primitive[k] == embree.primitive[k]);
    if (!same) {
        ++count.other_triangle;
        const bool grazing =
            (ours.geometry[k] != RTC_INVALID_GEOMETRY_ID && grazes_an_edge(rays, ours.geometry[k], ours.primitive[k], next, k, ours.t[k])) ||
            (embree.geometry[k] != RTC_INVALID_GEOMETRY_ID &&
             grazes_an_edge(rays, embree.geometry[k], embree.primitive[k], from, k, embree.t[k]));
        EXPECT_TRUE(grazing) << "ours " << ours.geometry[k] << "/" << ours.primitive[k] << " at " << ours.t[k] - t_min[k]
                             << ", Embree " << embree.geometry[k] << "/" << embree.primitive[k] << " at " << embree.t[k];
        return false;
    }
    if (ours.geometry[k] == RTC_INVALID_GEOMETRY_ID) return false;
    ++count.compared;
    EXPECT_NEAR(ours.t[k] - t_min[k], embree.t[k] + beyond, 1e-4f * ours.t[k]);
    EXPECT_NEAR(ours.u[k], embree.u[k], 1e-3f);
    EXPECT_NEAR(ours.v[k], embree.v[k], 1e-3f);
    return true;
}

// The packet's segments beyond a face: ours from the view's eye along next's rays beyond t_min,
// Embree's from from's origins along the same directions. The lanes whose segments met a solid
// both agree on, where the path goes on; ours in hits.
std::uint32_t segments_beyond(const RayScene& rays, const PrimaryVisibility& visibility, const PrimaryVisibility::View& view,
                              int bx, int by, int crossing, const PacketRaysOf& next, PacketRaysOf from, const float* t_min,
                              float beyond, RTCIntersectContext& context, PacketHits& ours, BeyondCount& count) {
    std::copy_n(next.valid, kLanes, from.valid);
    std::copy_n(next.dx, kLanes, from.dx), std::copy_n(next.dy, kLanes, from.dy), std::copy_n(next.dz, kLanes, from.dz);
    PacketHits embree;
    const bool served = visibility.intersect(view, bx, by, next.valid, next.dx, next.dy, next.dz, ours, t_min);
    EXPECT_TRUE(served) << "packet (" << bx << ", " << by << ")";
    if (!served) return 0;
    intersect_packet(from.valid, rays.handle(), context, {from.ox, from.oy, from.oz, from.dx, from.dy, from.dz}, kLightMask, embree);
    std::uint32_t going_on = 0;
    for (int k = 0; k < kLanes; ++k) {
        if (!next.valid[k]) continue;
        SCOPED_TRACE(testing::Message() << "packet (" << bx << ", " << by << ") lane " << k << " crossing " << crossing);
        if (meets_what_embree_meets(rays, ours, embree, next, from, t_min, beyond, k, count)) going_on |= 1u << k;
    }
    return going_on;
}

// Rays that cross a warped region's face square to its axis, entering the tunnel of scenes 4 and
// 5 through its mouth and leaving it through its far end (or, from inside, leaving it): the
// views beyond (render/eye_views.h) meet what Embree meets along the same segments, traced from
// the crossing points with the velocities the law gives there.
TEST(PrimaryVisibility, BeyondASquareFaceMeetsWhatEmbreeMeetsFromTheCrossing) {
    for (const char* name : {"thesis/4-compressed-tunnel.json", "thesis/5-expanded-tunnel.json"}) {
        SCOPED_TRACE(name);
        auto loaded = load_scene(std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes" / name);
        ASSERT_TRUE(loaded.ok()) << loaded.error();
        const Scene& scene = loaded.value();
        const RayScene rays(scene);
        const PrimaryVisibility visibility(rays);
        const ViewFaces faces(scene, rays);
        const Warp<float> tunnel_warp(scene.regions[0].warped);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        std::mt19937 random(7);
        BeyondCount count;
        for (const float z : {400.0f, 150.0f, -200.0f}) {
            for (const auto& [yaw, pitch] : {std::pair{0.0, 0.0}, {20.0, -10.0}}) {
                const Frame frame = frame_at(scene, glm::vec3(650, 0, z) - glm::vec3(scene.anchor), yaw, pitch, 160, 120, 0.5f);
                EyeViews views;
                views.prepare(visibility, faces, frame.eye, frame.warped ? 0 : -1);
                ASSERT_NE(views.view(0), nullptr);
                for (int by = 0; by < frame.eye.height; by += kPacketSide) {
                    for (int bx = 0; bx < frame.eye.width; bx += kPacketSide) {
                        const PacketRaysOf r = packet_rays(frame, bx, by, random);
                        PacketHits hits;
                        if (!visibility.intersect(*views.view(0), bx, by, r.valid, r.dx, r.dy, r.dz, hits)) continue;
                        std::uint32_t lanes = 0;
                        for (int k = 0; k < kLanes; ++k) lanes |= (r.valid[k] ? 1u : 0u) << k;
                        int view = 0;
                        bool inside = frame.warped;
                        // Across up to two faces: into the tunnel and out of it again.
                        for (int crossing = 0; crossing < 2; ++crossing) {
                            view = views.beyond(faces, view, hits, lanes);
                            if (view < 0) break;
                            inside = !inside;
                            // Each lane's t in the view where its segment starts, its velocity
                            // beyond (its intended direction, warped inside the region), and the
                            // crossing point: Embree traces from a hair beyond it.
                            alignas(64) float t_min[kLanes] = {};
                            PacketRaysOf next = r, from;
                            constexpr float kBeyond = 1e-3f;
                            for (int k = 0; k < kLanes; ++k) {
                                next.valid[k] = -int(lanes >> k & 1u);
                                glm::vec3 intended(r.dx[k], r.dy[k], r.dz[k]);
                                if (frame.warped) intended = glm::normalize(glm::inverse(frame.eye.warp) * intended);
                                const glm::vec3 velocity = inside ? tunnel_warp(intended) : intended;
                                next.dx[k] = velocity.x, next.dy[k] = velocity.y, next.dz[k] = velocity.z;
                                t_min[k] = next.valid[k] ? hits.t[k] : 0.0f;
                                const glm::vec3 point = glm::vec3(views.eye(view)) + (t_min[k] + kBeyond) * velocity;
                                next.ox[k] = float(views.eye(view).x), next.oy[k] = float(views.eye(view).y),
                                next.oz[k] = float(views.eye(view).z);
                                from.ox[k] = point.x, from.oy[k] = point.y, from.oz[k] = point.z;
                            }
                            PacketHits ours;
                            const std::uint32_t going_on = segments_beyond(rays, visibility, *views.view(view), bx, by, crossing,
                                                                           next, from, t_min, kBeyond, context, ours, count);
                            hits = ours;
                            lanes = going_on;
                        }
                    }
                }
            }
        }
        EXPECT_GT(count.compared, 20000) << "rays met something beyond a face";
        EXPECT_LE(count.other_triangle, count.rays / 10000 + 1) << "of " << count.rays << " rays";
    }
}

// Through a portal, rays from the eye E go on from k R E + c along R d, at k times their t:
// every segment beyond a portal of scenes 2, 3 and the small door (through two of scene 3's
// portals in a row), against Embree traced from a hair beyond each lane's exit point.
TEST(PrimaryVisibility, BeyondAPortalMeetsWhatEmbreeMeetsFromTheExit) {
    struct View {
        const char* scene;
        glm::vec3 eye;
    };
    for (const View& at : {View{"thesis/2-simple-portal.json", {0, 0, -100}}, View{"thesis/3-infinite-tunnel.json", {0, 0, -300}},
                           View{"showcase/small-door-giant-room.json", {0, 0, 100}}}) {
        SCOPED_TRACE(at.scene);
        auto loaded = load_scene(std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes" / at.scene);
        ASSERT_TRUE(loaded.ok()) << loaded.error();
        const Scene& scene = loaded.value();
        const RayScene rays(scene);
        const PrimaryVisibility visibility(rays);
        const ViewFaces faces(scene, rays);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        std::mt19937 random(11);
        BeyondCount count;
        int second_crossings = 0;
        const Frame frame = frame_at(scene, at.eye - glm::vec3(scene.anchor), 0, 0, 160, 120, 0.5f);
        EyeViews views;
        views.prepare(visibility, faces, frame.eye, -1);
        ASSERT_NE(views.view(0), nullptr);
        for (int by = 0; by < frame.eye.height; by += kPacketSide) {
            for (int bx = 0; bx < frame.eye.width; bx += kPacketSide) {
                PacketRaysOf r = packet_rays(frame, bx, by, random);
                PacketHits hits;
                if (!visibility.intersect(*views.view(0), bx, by, r.valid, r.dx, r.dy, r.dz, hits)) continue;
                std::uint32_t lanes = 0;
                for (int k = 0; k < kLanes; ++k) lanes |= (r.valid[k] ? 1u : 0u) << k;
                int view = 0;
                alignas(64) float view_t[kLanes] = {};
                for (int crossing = 0; crossing < 2; ++crossing) {
                    const int from_view = view;
                    view = views.beyond(faces, view, hits, lanes);
                    if (view < 0) break;
                    second_crossings += crossing;
                    const Similarity& crossed = scene.portals[rays.surface(hits.geometry[std::countr_zero(lanes)]).index].transform;
                    // The next segment: from the view's eye along R d, beyond the exit at k t;
                    // Embree's from a hair beyond the exit point, mapped in double.
                    alignas(64) float t_min[kLanes] = {};
                    PacketRaysOf next = r, from;
                    constexpr float kBeyond = 1e-3f;
                    for (int k = 0; k < kLanes; ++k) {
                        next.valid[k] = -int(lanes >> k & 1u);
                        const glm::dvec3 d(r.dx[k], r.dy[k], r.dz[k]), turned = crossed.rotation * d;
                        const glm::dvec3 exit = crossed.apply_point(views.eye(from_view) + double(view_t[k] + hits.t[k]) * d);
                        t_min[k] = next.valid[k] ? views.scale(view) * (view_t[k] + hits.t[k]) : 0.0f;
                        next.dx[k] = float(turned.x), next.dy[k] = float(turned.y), next.dz[k] = float(turned.z);
                        const glm::dvec3 start = exit + double(kBeyond) * turned;
                        from.ox[k] = float(start.x), from.oy[k] = float(start.y), from.oz[k] = float(start.z);
                    }
                    EXPECT_NEAR(glm::distance(views.eye(view), crossed.apply_point(views.eye(from_view))), 0, 1e-6);
                    PacketHits ours;
                    const std::uint32_t going_on =
                        segments_beyond(rays, visibility, *views.view(view), bx, by, crossing, next, from, t_min, kBeyond, context, ours, count);
                    for (int k = 0; k < kLanes; ++k) view_t[k] = t_min[k];
                    hits = ours;
                    for (int k = 0; k < kLanes; ++k) hits.t[k] -= t_min[k];
                    lanes = going_on;
                    r = next;
                    for (int k = 0; k < kLanes; ++k) r.ox[k] = float(views.eye(view).x), r.oy[k] = float(views.eye(view).y), r.oz[k] = float(views.eye(view).z);
                }
            }
        }
        EXPECT_GT(count.compared, 150) << "rays met something beyond a portal";
        EXPECT_LE(count.other_triangle, count.rays / 1000 + 1) << "of " << count.rays << " rays";
        if (std::string(at.scene).find("3-infinite") != std::string::npos) {
            EXPECT_GT(second_crossings, 0) << "packets through both ends of the tunnel";
        }
    }
}

// A square of 2 x 3 x 3 triangles, seen from anywhere in front of it: rays aimed at points on the
// edges inside it, where two triangles meet, or at its inner corners, where six do, meet one of
// them: none slips between.
TEST(PrimaryVisibility, NoRayPassesBetweenTrianglesThatShareAnEdge) {
    Scene scene;
    scene.materials.push_back({});
    TriangleMesh grid;
    constexpr int kCells = 3;
    for (int y = 0; y <= kCells; ++y)
        for (int x = 0; x <= kCells; ++x) grid.positions.push_back({float(x) / kCells * 2 - 1, float(y) / kCells * 2 - 1, 0.0f});
    auto corner = [](int x, int y) { return unsigned(y * (kCells + 1) + x); };
    for (int y = 0; y < kCells; ++y)
        for (int x = 0; x < kCells; ++x) {
            grid.triangles.push_back({corner(x, y), corner(x + 1, y), corner(x + 1, y + 1)});
            grid.triangles.push_back({corner(x, y), corner(x + 1, y + 1), corner(x, y + 1)});
        }
    grid.uvs.assign(grid.positions.size(), glm::vec2(0));
    scene.objects.push_back({"grid", grid, 0});
    const RayScene rays(scene);
    const PrimaryVisibility visibility(rays);
    ASSERT_TRUE(visibility.serves());
    std::mt19937 random(5);
    std::uniform_real_distribution<float> sym(-1, 1), unit(0, 1);
    std::uniform_int_distribution<int> inner(1, kCells - 1), any(0, kCells - 1);
    int rays_aimed = 0;
    for (int view = 0; view < 2000; ++view) {
        // One packet, its image wide enough to hold the square: every triangle is a candidate.
        const PrimaryVisibility::Eye eye{{0.9f * sym(random), 0.9f * sym(random), 1.5f + sym(random)}, glm::mat3(1),
                                         glm::mat3(1), kPacketSide, kPacketSide, 10.0f};
        PrimaryVisibility::View seen;
        visibility.prepare(eye, seen);
        alignas(64) int valid[kLanes];
        alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];
        for (int k = 0; k < kLanes; ++k) {
            // A point on an inner line of the grid (across it, along it or on a diagonal), or an
            // inner corner, where six triangles meet.
            const float along = unit(random), at = float(inner(random)) / kCells * 2 - 1, cell = float(any(random));
            glm::vec3 point;
            switch (k % 4) {
                case 0: point = {at, along * 2 - 1, 0}; break;
                case 1: point = {along * 2 - 1, at, 0}; break;
                case 2: point = {(cell + along) / kCells * 2 - 1, (float(any(random)) + along) / kCells * 2 - 1, 0}; break;
                default: point = {at, float(inner(random)) / kCells * 2 - 1, 0}; break;
            }
            const glm::vec3 d = point - eye.origin;
            valid[k] = -1, dx[k] = d.x, dy[k] = d.y, dz[k] = d.z;
        }
        PacketHits hits;
        ASSERT_TRUE(visibility.intersect(seen, 0, 0, valid, dx, dy, dz, hits));
        for (int k = 0; k < kLanes; ++k) {
            ++rays_aimed;
            EXPECT_NE(hits.geometry[k], RTC_INVALID_GEOMETRY_ID) << "view " << view << " lane " << k;
            EXPECT_NEAR(hits.t[k], 1.0f, 1e-5f) << "aimed at a point one direction's length away";
        }
    }
    EXPECT_EQ(rays_aimed, 2000 * kLanes);
}

// A box, and the same box as six separate faces listed the other way round (open surfaces,
// so that none is left out as facing away): rays aimed at points on its edges, where two faces
// are met at one distance, meet the same face in both, one that faces them.
TEST(PrimaryVisibility, AtAnEdgeTheFaceMetIsTheSameWhateverTheSceneLists) {
    const glm::vec3 low(-0.5f, -0.5f, -2), high(0.5f, 0.5f, -1);
    Scene closed, faces;
    closed.materials.push_back({}), faces.materials.push_back({});
    closed.objects.push_back({"box", make_box(low, high, {}, Facing::Outward, 0), 0});
    for (int face = 5; face >= 0; --face) {
        BoxFaces only;
        only.present.fill(false);
        only.present[face] = true;
        faces.objects.push_back({"face", make_box(low, high, only, Facing::Outward, 0), 0});
    }
    const RayScene closed_rays(closed), face_rays(faces);
    const PrimaryVisibility closed_visibility(closed_rays), face_visibility(face_rays);
    auto normal_met = [](const RayScene& rays, const PacketHits& hits, int k) {
        const TriangleMesh& mesh = *rays.surface(hits.geometry[k]).mesh;
        const glm::uvec3 triangle = mesh.triangles[hits.primitive[k]];
        return glm::normalize(glm::cross(mesh.positions[triangle.y] - mesh.positions[triangle.x],
                                         mesh.positions[triangle.z] - mesh.positions[triangle.x]));
    };
    std::mt19937 random(3);
    std::uniform_real_distribution<float> across(-1.5f, 1.5f), unit(0, 1);
    std::uniform_int_distribution<int> corner(0, 7), axis(0, 2);
    for (int view = 0; view < 500; ++view) {
        const PrimaryVisibility::Eye eye{{across(random), across(random), unit(random)}, glm::mat3(1), glm::mat3(1), kPacketSide,
                                         kPacketSide, 10.0f};
        PrimaryVisibility::View closed_view, face_view;
        closed_visibility.prepare(eye, closed_view);
        face_visibility.prepare(eye, face_view);
        alignas(64) int valid[kLanes];
        alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];
        for (int k = 0; k < kLanes; ++k) {
            // A point on an edge: from a corner, part of the way along one axis.
            const int from = corner(random), along = axis(random);
            glm::vec3 point(from & 1 ? high.x : low.x, from & 2 ? high.y : low.y, from & 4 ? high.z : low.z);
            point[along] = low[along] + unit(random) * (high[along] - low[along]);
            const glm::vec3 d = point - eye.origin;
            valid[k] = -1, dx[k] = d.x, dy[k] = d.y, dz[k] = d.z;
        }
        PacketHits closed_hits, face_hits;
        ASSERT_TRUE(closed_visibility.intersect(closed_view, 0, 0, valid, dx, dy, dz, closed_hits));
        ASSERT_TRUE(face_visibility.intersect(face_view, 0, 0, valid, dx, dy, dz, face_hits));
        for (int k = 0; k < kLanes; ++k) {
            SCOPED_TRACE(testing::Message() << "view " << view << " lane " << k);
            ASSERT_NE(closed_hits.geometry[k], RTC_INVALID_GEOMETRY_ID);
            ASSERT_NE(face_hits.geometry[k], RTC_INVALID_GEOMETRY_ID);
            const glm::vec3 normal = normal_met(closed_rays, closed_hits, k);
            EXPECT_EQ(normal, normal_met(face_rays, face_hits, k));
            EXPECT_LT(glm::dot(normal, glm::vec3(dx[k], dy[k], dz[k])), 0) << "met from behind";
            EXPECT_NEAR(closed_hits.t[k], face_hits.t[k], 1e-5f * closed_hits.t[k]);
        }
    }
}

}  // namespace
}  // namespace bolyai
