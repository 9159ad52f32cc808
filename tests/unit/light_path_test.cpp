// Rays of light through portals and warped regions, against closed forms.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <random>

#include "scene/load.h"
#include "scene/mesh.h"
#include "space/laws.h"
#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "render/packet_paths.h"
#include "stress.h"

namespace bolyai {
namespace {

struct Fixture {
    Scene scene;
    std::unique_ptr<RayScene> rays;
    void build() { rays = std::make_unique<RayScene>(scene); }
    PathEnd trace(glm::vec3 origin, glm::vec3 direction, int max_crossings = 16) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        return trace_light_path(scene, *rays, {origin, glm::normalize(direction), warped_region_at(scene, origin), 1},
                                max_crossings, context);
    }
};

Scene with_material() {
    Scene scene;
    scene.materials.push_back({});
    return scene;
}

TEST(LightPath, PacketOfRaysMeetsAnAvatarWhereTheClosedFormSays) {
    // A sphere of radius 1 ten units ahead: a ray meets it if it passes within 1 of the centre
    // (10 x / sqrt(x^2 + 100) for direction (x, 0, -10)) and its hit at 9 lies before t_max.
    const Avatar avatar{{0, 0, -10}, 1};
    struct Ray {
        glm::vec3 direction;
        float t_max;
        bool meets;
    };
    const float inf = std::numeric_limits<float>::infinity();
    const Ray rays[kAvatarTestLanes] = {
        {{0, 0, -1}, inf, true},     {{0, 0, -1}, 8.9f, false},    {{0, 0, -1}, 9.1f, true},
        {{0.99f, 0, -10}, inf, true}, {{1.01f, 0, -10}, inf, false}, {{0, -0.99f, -10}, inf, true},
        {{0, 1.01f, -10}, inf, false}, {{0, 0, 1}, inf, false},     {{1, 0, 0}, inf, false},
        {{0.7f, 0.7f, -10}, inf, true}, {{0.72f, 0.72f, -10}, inf, false}, {{0, 0, -1}, 0, false},
        {{0, 0, -1}, inf, true},     {{0, 0, -1}, inf, true},      {{0, 0, -1}, inf, true},
        {{0, 0, -1}, inf, true}};
    float dx[kAvatarTestLanes], dy[kAvatarTestLanes], dz[kAvatarTestLanes], t_max[kAvatarTestLanes];
    for (int k = 0; k < kAvatarTestLanes; ++k) {
        glm::vec3 d = glm::normalize(rays[k].direction);
        dx[k] = d.x, dy[k] = d.y, dz[k] = d.z, t_max[k] = rays[k].t_max;
    }
    int nearest[kAvatarTestLanes];
    float t[kAvatarTestLanes];
    avatars_before(std::span(&avatar, 1), {0, 0, 0}, dx, dy, dz, t_max, nearest, t);
    for (int k = 0; k < kAvatarTestLanes; ++k) {
        EXPECT_EQ(nearest[k], rays[k].meets ? 0 : -1) << "ray " << k;
        // Where it meets the sphere, the point at t is on it.
        const glm::vec3 point = t[k] * glm::vec3(dx[k], dy[k], dz[k]);
        if (rays[k].meets) {
            EXPECT_NEAR(glm::length(point - avatar.centre), avatar.radius, 1e-4f) << "ray " << k;
        }
    }

    // Of two in a row, the nearer.
    const Avatar row[] = {{avatar.centre * 2.0f, avatar.radius}, avatar};
    avatars_before(row, {0, 0, 0}, dx, dy, dz, t_max, nearest, t);
    for (int k = 0; k < kAvatarTestLanes; ++k)
        if (rays[k].meets && rays[k].direction == glm::vec3(0, 0, -1)) {
            EXPECT_EQ(nearest[k], 1) << "ray " << k;
        }

    // From inside the sphere no ray meets it, and with no avatars none meets anything.
    avatars_before(std::span(&avatar, 1), avatar.centre, dx, dy, dz, t_max, nearest, t);
    for (int k = 0; k < kAvatarTestLanes; ++k) EXPECT_EQ(nearest[k], -1) << "ray " << k;
    avatars_before({}, {0, 0, 0}, dx, dy, dz, t_max, nearest, t);
    for (int k = 0; k < kAvatarTestLanes; ++k) EXPECT_EQ(nearest[k], -1) << "ray " << k;
}

TEST(LightPath, ThesisPortalShiftsTheRayByExitMinusCentre) {
    Fixture f{with_material(), {}};
    Portal portal;
    portal.mesh = make_quad({-50, -50, -100}, {50, 50, -100}, 2, true, 0);
    portal.transform.translation = glm::dvec3(10000, -25, 0) - glm::dvec3(0, -25, -400);
    f.scene.portals.push_back(portal);
    // A wall at the exit side, 300 units beyond where the ray comes out.
    f.scene.objects.push_back({"wall", make_quad({9000, -500, -100}, {11000, 500, -100}, 2, true, 0), 0});
    f.build();
    glm::vec3 direction = glm::normalize(glm::vec3(0.1f, 0.05f, -1));
    PathEnd end = f.trace({0, 0, 0}, direction);
    ASSERT_EQ(end.kind, PathEnd::Kind::Solid);
    EXPECT_EQ(end.portal_crossings, 1);
    // Crossing at H = t*d with t = 100/|d.z|; out at H + (10000, 0, 400); then on to z = -100.
    glm::vec3 h = direction * (100 / -direction.z);
    glm::vec3 expected = h + glm::vec3(10000, 0, 400) + direction * (400 / -direction.z);
    EXPECT_NEAR(glm::length(end.position - expected), 0, 1e-2);
    EXPECT_NEAR(end.intended_distance, 500 / -direction.z, 1e-2);
}

TEST(LightPath, RotatedTwoWayPortalTurnsTheRayAndSkipsItsTwin) {
    Fixture f{with_material(), {}};
    Portal door;
    door.mesh = make_quad({-50, -50, -100}, {50, 50, -100}, 2, true, 0);
    // Out of a ceiling far below, now heading straight down: -90 degrees about x turns -z into -y.
    door.transform.rotation = glm::angleAxis(glm::radians(-90.0), glm::dvec3(1, 0, 0));
    door.transform.translation = {0, -1100, 0};
    door.twin = 1;
    Portal twin;
    twin.mesh = door.mesh;
    for (auto& v : twin.mesh.positions) v = glm::vec3(door.transform.apply_point(glm::dvec3(v)));
    twin.transform = door.transform.inverse();
    twin.twin = 0;
    f.scene.portals = {door, twin};
    f.scene.objects.push_back({"ground", make_quad({-500, -1500, -500}, {500, -1500, 500}, 1, true, 0), 0});
    f.build();
    PathEnd end = f.trace({0, 0, 0}, {0, 0, -1});
    ASSERT_EQ(end.kind, PathEnd::Kind::Solid);
    EXPECT_EQ(end.portal_crossings, 1);
    // (0, 0, -100) maps to (0, -100, 0) + (0, -1100, 0), 300 above the ground.
    EXPECT_NEAR(end.direction.y, -1, 1e-6);
    EXPECT_NEAR(end.position.y, -1500, 1e-3);
    EXPECT_NEAR(end.intended_distance, 100 + 300, 1e-2);
}

TEST(LightPath, ScalingPortalScalesTheRemainingDistance) {
    Fixture f{with_material(), {}};
    Portal door;
    door.mesh = make_quad({-50, -50, -100}, {50, 50, -100}, 2, true, 0);
    door.transform.scale = 10;
    door.transform.translation = {0, 0, 0};  // x -> 10x: (0, 0, -100) goes to (0, 0, -1000)
    f.scene.portals.push_back(door);
    f.scene.objects.push_back({"far wall", make_quad({-5000, -5000, -3000}, {5000, 5000, -3000}, 2, true, 0), 0});
    f.build();
    PathEnd end = f.trace({0, 0, 0}, {0, 0, -1});
    ASSERT_EQ(end.kind, PathEnd::Kind::Solid);
    EXPECT_NEAR(end.position.z, -3000, 1e-2);
    EXPECT_FLOAT_EQ(end.scale, 10);
    // 2000 world units at scale 10 look like 200: 100 + 200 apparent.
    EXPECT_NEAR(end.apparent_distance, 300, 1e-2);
}

TEST(LightPath, FacingPortalsEndExhaustedAfterTheCrossingLimit) {
    Fixture f{with_material(), {}};
    Portal front, back;
    front.mesh = make_quad({-50, -50, -100}, {50, 50, -100}, 2, true, 0);
    front.transform.translation = {0, 0, 190};  // to z = 90, just before the back portal
    back.mesh = make_quad({-50, -50, 100}, {50, 50, 100}, 2, true, 0);
    back.transform.translation = {0, 0, -190};
    f.scene.portals = {front, back};
    f.build();
    PathEnd end = f.trace({0, 0, 0}, {0, 0, -1}, 7);
    EXPECT_EQ(end.kind, PathEnd::Kind::Exhausted);
    EXPECT_EQ(end.portal_crossings, 7);
    PathEnd none = f.trace({0, 0, 0}, {0, 0, -1}, 0);
    EXPECT_EQ(none.kind, PathEnd::Kind::Exhausted);
}

Region warped_box(glm::vec3 min, glm::vec3 max, bool compressed, double intensity) {
    Region region{};
    region.kind = Region::Kind::Warped;
    region.mesh = make_box(min, max, {}, Facing::Outward, 0);
    region.warped = {{0, 0, -1}, intensity, compressed};
    return region;
}

// Light meets only the regions that bend it: a rotating region's boundary, which bodies meet in
// BodySpace, would only be in the way of every ray near it.
TEST(RayScene, HoldsTheRegionsThatActOnLightAndNoOthers) {
    Fixture f{with_material(), {}};
    Region scaling = warped_box({-100, -100, -300}, {100, 100, -100}, true, 1);
    scaling.kind = Region::Kind::Scaling;
    scaling.scaling = {{0, 0, -1}, 2, 200, 1000};
    f.scene.regions.push_back(scaling);
    // Rolling about the path's own direction: the path turns its frame but keeps its way.
    Region rotating = warped_box({-100, -100, -650}, {100, 100, -350}, true, 1);
    rotating.kind = Region::Kind::Rotating;
    rotating.rotating = {{0, 0, -1}, 180, {0, 0, 1}, 300};
    f.scene.regions.push_back(rotating);
    f.scene.regions.push_back(warped_box({-100, -100, -1000}, {100, 100, -700}, true, 3));
    f.scene.objects.push_back({"end wall", make_quad({-500, -500, -1100}, {500, 500, -1100}, 2, true, 0), 0});
    f.build();
    ASSERT_EQ(f.rays->geometry_count(), 3u);
    for (unsigned g = 0; g < 3; ++g) {
        const Surface& surface = f.rays->surface(g);
        const bool the_wall = surface.kind == SurfaceKind::Object && surface.index == 0;
        const bool a_region_acting_on_light = surface.kind == SurfaceKind::Region && (surface.index == 1 || surface.index == 2);
        EXPECT_TRUE(the_wall || a_region_acting_on_light) << "geometry " << g;
    }
    EXPECT_TRUE(f.rays->turns_light());
    // Through the scaling region as if it were not there, straight through the rotating one,
    // then compressed by the warped one.
    PathEnd end = f.trace({0, 0, 0}, {0, 0, -1});
    ASSERT_EQ(end.kind, PathEnd::Kind::Solid);
    EXPECT_NEAR(end.intended_distance, 700 + 300.0 / 4 + 100, 1e-2);
    EXPECT_EQ(end.boundary_crossings, 4);
}

TEST(LightPath, CompressedRegionShortensTheIntendedDistanceAlongItsAxis) {
    for (bool compressed : {true, false}) {
        double i = compressed ? 3 : 0.8;
        Fixture f{with_material(), {}};
        f.scene.regions.push_back(warped_box({-100, -100, -600}, {100, 100, -100}, compressed, i));
        f.scene.objects.push_back({"end wall", make_quad({-500, -500, -700}, {500, 500, -700}, 2, true, 0), 0});
        f.build();
        PathEnd end = f.trace({0, 0, 0}, {0, 0, -1});
        ASSERT_EQ(end.kind, PathEnd::Kind::Solid);
        double sigma = compressed ? 1 : -1;
        EXPECT_NEAR(end.intended_distance, 100 + 500 / (1 + sigma * i) + 100, 1e-2) << (compressed ? "compressed" : "stretched");
        EXPECT_NEAR(end.position.z, -700, 1e-3);
        // From inside, primary rays start warped.
        PathEnd inside = f.trace({0, 0, -200}, {0, 0, -1});
        EXPECT_NEAR(inside.intended_distance, 400 / (1 + sigma * i) + 100, 1e-2);
    }
}

TEST(LightPath, ObliqueRayBendsInsideAndResumesItsDirection) {
    Fixture f{with_material(), {}};
    f.scene.regions.push_back(warped_box({-1000, -1000, -600}, {1000, 1000, -100}, true, 3));
    f.scene.objects.push_back({"end wall", make_quad({-5000, -5000, -700}, {5000, 5000, -700}, 2, true, 0), 0});
    f.build();
    glm::vec3 r = glm::normalize(glm::vec3(1, 0, -1));
    PathEnd end = f.trace({0, 0, 0}, r);
    ASSERT_EQ(end.kind, PathEnd::Kind::Solid);
    EXPECT_NEAR(glm::length(end.direction - r), 0, 1e-6);
    // Inside, W r = (1, 0, -4)/sqrt 2: x advances 500/4 while z crosses 500. Each surface the
    // path leaves moves it 256 float ULPs off that surface (the robust offset): 0.016 at 600.
    EXPECT_NEAR(end.position.x, 100 + 125 + 100, 0.05);
}


// ---- Stress: rays at the elements' edges and corners, and along surfaces ----------------------

const std::filesystem::path kScenes = std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes";
const std::filesystem::path kTestScenes = std::filesystem::path(BOLYAI_SOURCE_DIR) / "tests/data/scenes";

// Edges used by one triangle only: a planar portal's rim (a quad's diagonal is not one).
std::vector<std::pair<glm::vec3, glm::vec3>> rim_edges(const TriangleMesh& mesh) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (const auto& tri : mesh.triangles)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
            ++uses[{std::min(a, b), std::max(a, b)}];
        }
    std::vector<std::pair<glm::vec3, glm::vec3>> rim;
    for (const auto& [edge, count] : uses)
        if (count == 1) rim.push_back({mesh.positions[edge.first], mesh.positions[edge.second]});
    return rim;
}

bool planar(const TriangleMesh& mesh) {
    const auto& t = mesh.triangles[0];
    glm::dvec3 a(mesh.positions[t.x]), n = glm::normalize(glm::cross(glm::dvec3(mesh.positions[t.y]) - a,
                                                                      glm::dvec3(mesh.positions[t.z]) - a));
    for (const auto& p : mesh.positions)
        if (std::abs(glm::dot(glm::dvec3(p) - a, n)) > 1e-6 * glm::length(a)) return false;
    return true;
}

struct RayStats {
    long rays = 0, non_finite = 0, past_bound = 0, through_frame = 0, holes = 0, checked_frame = 0, checked_hole = 0;
};

// Follows one path step by step, at most as many steps as its bounds allow, and checks its end.
struct PathChecker {
    const Scene& scene;
    const RayScene& rays;
    RayStats& stats;
    int max_crossings;

    // The end, or nothing if the path needed more steps than its bounds allow.
    std::optional<PathEnd> follow(LightPath& path, RTCIntersectContext& context) {
        const long step_bound =
            long(max_crossings + 1) * (2 * long(scene.regions.size()) + 2) + max_crossings + 1 + LightPath::kMaxChords;
        for (long step = 0; !path.done(); ++step) {
            if (step > step_bound) return std::nullopt;
            path.advance_single(context);
            if (!path.done() && !(std::isfinite(path.origin().x + path.origin().y + path.origin().z) &&
                                  std::isfinite(path.velocity().x + path.velocity().y + path.velocity().z)))
                return std::nullopt;
        }
        return path.end();
    }

    void trace(const glm::vec3& origin, const glm::vec3& direction) {
        ++stats.rays;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        LightPath path(scene, rays, {origin, direction, warped_region_at(scene, origin), 1}, max_crossings, {});
        auto end = follow(path, context);
        if (!end) {
            ++stats.past_bound;
            return;
        }
        float sum = end->position.x + end->position.y + end->position.z + end->direction.x + end->direction.y +
                    end->direction.z + end->apparent_distance + end->intended_distance + end->scale;
        if (!std::isfinite(sum)) ++stats.non_finite;
        if (end->portal_crossings > max_crossings) ++stats.past_bound;
    }

    // A ray from origin to target, a point of the portal's plane just outside its rim (must not
    // cross it: no light through the frame) or just inside (must cross it unless something
    // nearer stops the ray: no hole).
    void aim_at_rim(int portal, float size, const glm::vec3& origin, const glm::vec3& target, bool inside) {
        ++stats.rays;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        glm::vec3 direction = glm::normalize(target - origin);
        LightPath path(scene, rays, {origin, direction, warped_region_at(scene, origin), 1}, max_crossings, {});
        path.advance_single(context);
        // Crossed this portal at the target: the next segment starts at its image (off the
        // surface by the ray offset, a few hundred ULPs of the exit's coordinates).
        const Similarity& m = scene.portals[portal].transform;
        bool crossed_it = !path.done() && path.end().portal_crossings == 1 &&
                          glm::length(glm::vec3(portal_point(m, target)) - path.origin()) < 1e-2f * float(m.scale) * size;
        if (!inside) {
            ++stats.checked_frame;
            if (crossed_it) ++stats.through_frame;
            return;
        }
        // A solid met no farther than the portal's plane (up to float rounding of the distance)
        // stands in front of it or frames it at the rim; a hole lets the ray on beyond the plane.
        float to_plane = glm::length(target - origin);
        bool stopped_before = path.done() && path.end().kind != PathEnd::Kind::Sky &&
                              glm::length(path.end().position - origin) <= to_plane * (1 + 1e-5f);
        bool crossed_before = !path.done() && !crossed_it && glm::length(path.origin() - origin) <= to_plane * (1 + 1e-5f);
        if (stopped_before || crossed_before) return;
        ++stats.checked_hole;
        if (!crossed_it) ++stats.holes;
    }
};

class StressLightPaths : public ::testing::TestWithParam<const char*> {};

TEST_P(StressLightPaths, EdgesCornersAndGrazingRays) {
    auto loaded = load_scene(kScenes / GetParam());
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const Scene& scene = loaded.value();
    RayScene rays(scene);
    RayStats stats;
    PathChecker checker{scene, rays, stats, scene.max_portal_depth};
    const long per_kind = stress_count(10000, 1000000) / 4;  // per scene: 10^5 / 10^7 over the 11 scenes
    std::mt19937 random(6);
    std::uniform_real_distribution<float> unit(0, 1), sym(-1, 1);
    auto random_direction = [&] {
        glm::vec3 d(sym(random), sym(random), sym(random));
        return glm::length(d) > 1e-3f ? glm::normalize(d) : glm::vec3(0, 0, -1);
    };
    // The scale of an element: its bounds' diagonal.
    auto size_of = [](const TriangleMesh& mesh) {
        Bounds b = mesh_bounds(mesh);
        return glm::length(b.max - b.min);
    };

    // 1. Portal rims and corners, from either side, and (planar portals) just outside and inside.
    for (std::size_t p = 0; p < scene.portals.size(); ++p) {
        const TriangleMesh& mesh = scene.portals[p].mesh;
        auto rim = rim_edges(mesh);
        const float size = size_of(mesh);
        glm::vec3 centre = (mesh_bounds(mesh).min + mesh_bounds(mesh).max) * 0.5f;
        bool flat = planar(mesh);
        glm::vec3 normal = glm::normalize(glm::cross(mesh.positions[mesh.triangles[0].y] - mesh.positions[mesh.triangles[0].x],
                                                     mesh.positions[mesh.triangles[0].z] - mesh.positions[mesh.triangles[0].x]));
        for (long i = 0; i < per_kind / long(scene.portals.size()); ++i) {
            const auto& [a, b] = rim[i % rim.size()];
            float t = i % 5 == 0 ? 0.0f : unit(random);  // every fifth exactly at a corner
            glm::vec3 on_rim = a + t * (b - a);
            glm::vec3 origin = on_rim + random_direction() * (size * (0.05f + unit(random)));
            checker.trace(origin, glm::normalize(on_rim - origin));
            if (!flat) continue;
            // In the portal's plane, across the rim: away from the centre (frame side) or towards it.
            glm::vec3 across = on_rim - centre;
            across -= glm::dot(across, normal) * normal;
            if (glm::length(across) == 0) continue;
            across = glm::normalize(across);
            float margin = 1e-5f * size;
            float side = (i / 5) % 2 ? 1.0f : -1.0f;
            glm::vec3 from = on_rim + normal * (side * size * (0.1f + unit(random))) + sym(random) * size * 0.3f * across;
            checker.aim_at_rim(int(p), size, from, on_rim + across * margin, false);
            checker.aim_at_rim(int(p), size, from, on_rim - across * margin, true);
        }
    }
    // 2. Region corners and edges.
    for (const Region& region : scene.regions) {
        if (!region.warps_light() && !region.turns_light()) continue;
        const TriangleMesh& mesh = region.mesh;
        const float size = size_of(mesh);
        for (long i = 0; i < per_kind / long(scene.regions.size()); ++i) {
            const auto& tri = mesh.triangles[i % mesh.triangles.size()];
            glm::vec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y];
            glm::vec3 target = i % 3 == 0 ? a : a + unit(random) * (b - a);
            glm::vec3 origin = target + random_direction() * (size * (0.05f + unit(random)));
            checker.trace(origin, glm::normalize(target - origin));
        }
    }
    // 3. Exactly along surfaces: from a point of a triangle, in its plane; objects and elements.
    std::vector<const TriangleMesh*> meshes;
    for (const auto& object : scene.objects) meshes.push_back(&object.mesh);
    for (const auto& portal : scene.portals) meshes.push_back(&portal.mesh);
    for (const auto& region : scene.regions) meshes.push_back(&region.mesh);
    for (long i = 0; i < 2 * per_kind; ++i) {
        const TriangleMesh& mesh = *meshes[i % meshes.size()];
        const auto& tri = mesh.triangles[std::size_t(unit(random) * float(mesh.triangles.size())) % mesh.triangles.size()];
        glm::vec3 a = mesh.positions[tri.x], b = mesh.positions[tri.y], c = mesh.positions[tri.z];
        float u = unit(random), v = unit(random);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        if (i % 4 == 0) v = 0;  // on an edge
        glm::vec3 origin = a + u * (b - a) + v * (c - a);
        glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
        glm::vec3 tangent = random_direction();
        tangent -= glm::dot(tangent, n) * n;
        if (glm::length(tangent) < 1e-3f) continue;
        checker.trace(origin, glm::normalize(tangent));
    }
    std::printf("[ stress ] %s: %ld rays, %ld non-finite, %ld past the bound, %ld of %ld through a frame, %ld of %ld "
                "holes\n",
                GetParam(), stats.rays, stats.non_finite, stats.past_bound, stats.through_frame, stats.checked_frame,
                stats.holes, stats.checked_hole);
    EXPECT_EQ(stats.non_finite, 0);
    EXPECT_EQ(stats.past_bound, 0);
    EXPECT_EQ(stats.through_frame, 0);
    EXPECT_EQ(stats.holes, 0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, StressLightPaths,
                         ::testing::Values("thesis/1-3d-portal.json", "thesis/2-simple-portal.json",
                                           "thesis/3-infinite-tunnel.json", "thesis/4-compressed-tunnel.json",
                                           "thesis/5-expanded-tunnel.json", "thesis/6-shrinking-tunnel.json",
                                           "thesis/7-rotating-tunnel.json", "thesis/8-rotating-tunnel-2.json",
                                           "showcase/door-onto-ceiling.json", "showcase/small-door-giant-room.json",
                                           "showcase/bigger-inside.json"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                             std::string stem = std::filesystem::path(info.param).stem().string();
                             std::replace(stem.begin(), stem.end(), '-', '_');
                             return stem;
                         });

// Out of the bigger-inside house's door, the exit point rounds to a ULP of the entry's z = -600,
// more than the offset that moves it off the exit near z = 0: the path starts a hair in front
// of the twin door and meets it at once, a hit skipped as rounding. Embree compares t with tnear
// before its last rounding, so it may hand the same hit back a hair before the tnear asked for;
// asking again from there never ended with Embree's AVX2 kernels (this ray, from make bench, in
// the scene as it was then: its hall stood on the plain at x = 10000, now it lies underground).
TEST(LightPath, SkippingTheSurfaceLeftEndsWhereEmbreeRoundsTheHitBeforeTnear) {
    setenv("BOLYAI_EMBREE_CONFIG", "max_isa=avx2", 1);  // the kernels it hung with, before the device exists
    auto loaded = load_scene(kTestScenes / "bigger-inside-hall-at-x10000.json");
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const Scene& scene = loaded.value();
    RayScene rays(scene);
    ASSERT_GE(scene.portals[0].twin, 0);
    PathState state;
    state.origin = {9995.0f, -48.3332977f, 4.57763672e-05f};
    state.from = {9995.0f, -48.3332977f, 6.10351562e-05f};
    state.intended = glm::normalize(glm::vec3(-0.0049941428f, -0.0482763276f, -0.998821557f));
    state.skip_geometry = rays.portal_geometry(scene.portals[0].twin);
    state.skip_primitive = 1;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    LightPath path(scene, rays, state, scene.max_portal_depth, {});
    for (int step = 0; step < 16 && !path.done(); ++step) path.advance_single(context);
    ASSERT_TRUE(path.done());
    // On into the hall, through its stretched back half, down to the floor.
    EXPECT_EQ(path.end().kind, PathEnd::Kind::Solid);
    EXPECT_NEAR(path.end().position.y, -200, 1e-2);
    EXPECT_LT(path.end().position.z, -1000);
}

// The packet's steps against LightPath's: sixteen rays at a time from eyes inside and outside
// the scene's elements, every other packet among avatars, each packet's paths followed to their
// ends by the renderer's driver (a LightPath taking over where the packet hands a lane over),
// against the same ray traced alone.
class PacketPaths : public ::testing::TestWithParam<const char*> {};

TEST_P(PacketPaths, EndWhereEachPathAloneEnds) {
    auto loaded = load_scene(kScenes / GetParam());
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const Scene& scene = loaded.value();
    RayScene rays(scene);
    const LightPathPacket::Tables tables(scene, rays);
    constexpr int kLanes = LightPathPacket::kLanes;
    const int depth = scene.max_portal_depth;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);

    // Eyes: random points of the scene's bounds (inside its regions too, where it has some).
    Bounds bounds = mesh_bounds(scene.objects[0].mesh);
    for (const auto& object : scene.objects) {
        Bounds b = mesh_bounds(object.mesh);
        bounds.min = glm::min(bounds.min, b.min), bounds.max = glm::max(bounds.max, b.max);
    }
    const float coordinate_ulp = std::max(glm::length(bounds.min), glm::length(bounds.max)) * std::numeric_limits<float>::epsilon();
    std::vector<Bounds> eye_boxes{bounds};
    for (const Region& region : scene.regions)
        if (region.warps_light()) eye_boxes.push_back(mesh_bounds(region.mesh));
    // And round each portal, a doorway's size away: the bounds of a scene whose far rooms lie in
    // a block of earth are mostly earth, whose eyes see no door.
    for (const Portal& portal : scene.portals) {
        Bounds near = mesh_bounds(portal.mesh);
        const glm::vec3 reach(glm::length(near.max - near.min));
        eye_boxes.push_back({near.min - reach, near.max + reach});
    }
    // Half the packets aim at a portal or region, where random directions would seldom go.
    std::vector<Bounds> targets;
    for (const Portal& portal : scene.portals) targets.push_back(mesh_bounds(portal.mesh));
    for (const Region& region : scene.regions)
        if (region.warps_light()) targets.push_back(mesh_bounds(region.mesh));
    std::mt19937 random(12);
    std::uniform_real_distribution<float> unit(0, 1), sym(-1, 1);
    int compared = 0, handed_over = 0, crossed = 0, on_avatars = 0, differing = 0;
    for (int packet_index = 0; packet_index < 400; ++packet_index) {
        const Bounds& box = eye_boxes[packet_index % eye_boxes.size()];
        const glm::vec3 eye = box.min + glm::vec3(unit(random), unit(random), unit(random)) * (box.max - box.min);
        std::vector<Avatar> avatars;
        for (int a = 0; a < 3 * (packet_index % 2); ++a) {
            const glm::vec3 centre = bounds.min + glm::vec3(unit(random), unit(random), unit(random)) * (bounds.max - bounds.min);
            avatars.push_back({centre, 0.05f * glm::length(bounds.max - bounds.min)});
        }
        const int region = warped_region_at(scene, eye);
        glm::vec3 aim(0, 0, -0.5f), spread(1);
        if (packet_index % 4 >= 2) {
            const Bounds& target = targets[std::size_t(packet_index / 4) % targets.size()];
            aim = glm::normalize(target.min + glm::vec3(unit(random), unit(random), unit(random)) * (target.max - target.min) - eye);
            spread = glm::vec3(0.1f);
        }
        alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];
        for (int k = 0; k < kLanes; ++k) {
            glm::vec3 d = glm::normalize(glm::vec3(sym(random), sym(random), sym(random)) * spread + aim);
            dx[k] = d.x, dy[k] = d.y, dz[k] = d.z;
        }
        // Through the renderer's own driver, with Embree finding every packet of segments' hits.
        bolyai::PacketPaths paths;  // the driver (this suite shares its name)
        paths.start({&scene, &rays, &tables, depth, avatars, &context}, kAllLanes, eye, dx, dy, dz, region);
        PacketHits hits;
        paths.follow(hits, [&](const bolyai::PacketPaths::Segments& segments, PacketHits& next) {
            intersect_packet(segments.active, rays.handle(), context, segments.rays(), kLightMask, next);
            const std::uint32_t in_packet = segments.lanes & ~segments.on_own_path;
            for (int k = 0; k < kLanes; ++k)
                if (in_packet >> k & 1u && next.geometry[k] != RTC_INVALID_GEOMETRY_ID &&
                    rays.surface(next.geometry[k]).kind != SurfaceKind::Object)
                    ++crossed;
        });
        handed_over += std::popcount(paths.on_own_paths());
        ASSERT_EQ(paths.ended_in_packet() | paths.on_own_paths(), kAllLanes) << "a lane neither ended nor was handed over";
        std::optional<PathEnd> ends[kLanes];
        paths.for_each_end(paths.ended_in_packet(), [&](int k, const PathEnd& end) { ends[k] = end; });
        for (int k = 0; k < kLanes; ++k) {
            const glm::vec3 d(dx[k], dy[k], dz[k]);
            const PathEnd alone = trace_light_path(scene, rays, {eye, d, region, 1}, depth, context, avatars);
            ++compared;
            on_avatars += alone.kind == PathEndKind::Avatar;
            // Embree's one-ray and sixteen-ray kernels may round a hit on an edge either way.
            if (ends[k]->kind != alone.kind || ends[k]->geometry != alone.geometry || ends[k]->avatar != alone.avatar) {
                ++differing;
                continue;
            }
            SCOPED_TRACE(std::string(GetParam()) + " lane " + std::to_string(k));
            EXPECT_LT(glm::length(ends[k]->direction - alone.direction), 1e-5f);
            // A solid's last point comes from Embree's t, not from its triangle: the two agree to a
            // few ULPs of the scene's coordinates, and the lengths to float rounding.
            const float tolerance = 1e-5f * alone.intended_distance + 16 * coordinate_ulp;
            EXPECT_NEAR(ends[k]->apparent_distance * ends[k]->scale, alone.apparent_distance * alone.scale, tolerance);
            EXPECT_NEAR(ends[k]->intended_distance, alone.intended_distance, tolerance);
            EXPECT_EQ(ends[k]->portal_crossings, alone.portal_crossings);
            if (alone.kind == PathEndKind::Avatar) {
                EXPECT_LT(glm::length(ends[k]->position - alone.position), tolerance);
            }
        }
    }
    std::printf("[ packet ] %s: %d paths, %d portal and boundary crossings in the packet, %d handed over, %d on avatars, "
                "%d ends differ\n",
                GetParam(), compared, crossed, handed_over, on_avatars, differing);
    EXPECT_LE(differing, compared / 1000);
    EXPECT_GT(crossed, compared / 50);
    EXPECT_GT(on_avatars, compared / 200);
}

INSTANTIATE_TEST_SUITE_P(Scenes, PacketPaths,
                         ::testing::Values("thesis/1-3d-portal.json", "thesis/2-simple-portal.json",
                                           "thesis/3-infinite-tunnel.json", "thesis/4-compressed-tunnel.json",
                                           "thesis/5-expanded-tunnel.json", "showcase/small-door-giant-room.json",
                                           "showcase/door-onto-ceiling.json", "showcase/bigger-inside.json"));

}  // namespace
}  // namespace bolyai
