// Surfaces lying on one another (space/coincident.h): thesis scene 8's two rotating regions over
// one box, warped regions sharing a face, portals on a region's face and exits onto one. Each
// crossing is applied for every element there, for bodies and light alike, against closed forms,
// whatever the order of the scene's lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>

#include <nlohmann/json.hpp>

#include "scene/load.h"
#include "scene/mesh.h"
#include "sim/simulation.h"
#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "angles.h"
#include "body_world.h"

namespace bolyai {
namespace {

const std::filesystem::path kSource = BOLYAI_SOURCE_DIR;
const double kTickRates[] = {10, 30, 60, 144, 1000};

struct World : BodyWorld {
    using BodyWorld::BodyWorld;
    PathEnd trace(const glm::vec3& origin, const glm::vec3& direction) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        return trace_light_path(scene, *rays, {origin, glm::normalize(direction), warped_region_at(scene, origin), 1},
                                scene.max_portal_depth, context);
    }
};


// The scene as given, and with each of its lists of elements reversed.
std::vector<Scene> in_every_order(const Scene& scene) {
    Scene reversed = scene;
    std::reverse(reversed.regions.begin(), reversed.regions.end());
    std::reverse(reversed.portals.begin(), reversed.portals.end());
    for (Portal& portal : reversed.portals)
        if (portal.twin >= 0) portal.twin = int(scene.portals.size()) - 1 - portal.twin;
    return {scene, reversed};
}

std::vector<InputEvent> keys(std::initializer_list<std::tuple<double, char, bool>> presses) {
    std::vector<InputEvent> events;
    for (auto [time, key, down] : presses) events.push_back({InputEvent::Type::Key, time, key, down});
    return events;
}

// ---- Scene 8: two rotating regions over one box ------------------------------------------------

// Yaw of a frame turned about y alone (degrees); fails if it is turned about anything else.
double yaw_deg(const glm::dquat& frame) {
    EXPECT_NEAR(frame.x, 0, 1e-12);
    EXPECT_NEAR(frame.z, 0, 1e-12);
    return glm::degrees(2 * std::atan2(frame.y, frame.w));
}

// Both regions yaw the body about its up axis by k = 300 degrees per 590 units of axial distance,
// along -z and along -x. Walking forward at yaw psi, the heading is (-sin psi, 0, -cos psi): the
// axial distances grow at cos psi and sin psi, so dpsi/ds = k (cos psi + sin psi)
// = sqrt2 k sin(psi + pi/4), whose solution is tan((psi + pi/4) / 2) = tan((psi0 + pi/4) / 2) e^(sqrt2 k s).
double scene8_yaw_deg(double psi0_deg, double s) {
    const double k = glm::radians(300.0) / 590, x0 = (glm::radians(psi0_deg) + std::numbers::pi / 4) / 2;
    double x = std::atan(std::tan(x0) * std::exp(std::sqrt(2.0) * k * s));
    if (x0 > std::numbers::pi / 2) x += std::numbers::pi;  // the branch the start is on
    return glm::degrees(2 * x - std::numbers::pi / 4);
}

TEST(StackedRegions, Scene8WalkedInFromEitherEndTurnsByBothAndWalkedOutByNone) {
    struct End {
        const char* name;
        glm::dvec3 start;
        double yaw_deg, face_z;
    };
    // 105 units from the tunnel's open end (z = 0) or its far end (z = -600) to the regions' face.
    const End ends[] = {{"open end", {750, 0, 100}, 0, -5}, {"far end", {750, 0, -700}, 180, -595}};
    const double speed = 200, inside = 100, to_face = 105;
    for (const Scene& order : in_every_order(thesis_scene("8-rotating-tunnel-2.json"))) {
        World world(order);
        for (const End& end : ends) {
            BodyState start = world.space->at(end.start, end.yaw_deg, 0);
            ASSERT_TRUE(start.body_regions.empty());
            const double in = (to_face + inside) / speed, back = in + (inside + to_face) / speed, strafed = back + 1;
            // In, 100 units inside; back out the way it came (walking backwards retraces the curve);
            // then 200 units sideways outside.
            auto events = keys({{0, 'w', true}, {in, 'w', false}, {in, 's', true}, {back, 's', false}, {back, 'a', true},
                                {strafed, 'a', false}});
            const double expected = scene8_yaw_deg(end.yaw_deg, inside);
            for (double hz : kTickRates) {
                SCOPED_TRACE(std::string(end.name) + " at " + std::to_string(hz) + " Hz, regions " + order.regions[0].name +
                             " first");
                Simulation walked_in = replay(world.scene, *world.space, events, hz, in, &start);
                ASSERT_EQ(walked_in.body().body_regions.size(), 2u);
                ASSERT_EQ(walked_in.crossings().size(), 2u);
                for (const TimedCrossing& crossing : walked_in.crossings()) {
                    EXPECT_EQ(crossing.crossing.kind, Crossing::Kind::EnterRegion);
                    EXPECT_NEAR(crossing.time, to_face / speed, 1e-12);
                }
                EXPECT_NEAR(yaw_deg(walked_in.body().frame), expected, 1e-9);

                Simulation walked_out = replay(world.scene, *world.space, events, hz, back, &start);
                EXPECT_TRUE(walked_out.body().body_regions.empty());
                ASSERT_EQ(walked_out.crossings().size(), 4u);
                EXPECT_EQ(walked_out.crossings()[2].crossing.kind, Crossing::Kind::LeaveRegion);
                EXPECT_EQ(walked_out.crossings()[3].crossing.kind, Crossing::Kind::LeaveRegion);
                EXPECT_NEAR(angle_between(walked_out.body().frame, start.frame), 0, 1e-9);
                EXPECT_LT(glm::length(walked_out.body().eye - start.eye), 1e-9);

                // Outside, nothing turns it.
                Simulation strafing = replay(world.scene, *world.space, events, hz, strafed, &start);
                EXPECT_EQ(strafing.crossings().size(), 4u);
                EXPECT_NEAR(angle_between(strafing.body().frame, walked_out.body().frame), 0, 1e-12);
                EXPECT_NEAR(glm::length(strafing.body().eye - walked_out.body().eye), speed, 1e-9);
            }
        }
    }
}

// ---- Warped regions sharing a face, portals on a region's face -------------------------------

Region warped_box(const char* name, const glm::vec3& min, const glm::vec3& max, bool compressed, double intensity) {
    Region region{};
    region.kind = Region::Kind::Warped;
    region.name = name;
    region.mesh = make_box(min, max, {}, Facing::Outward, 0);
    region.warped = {{0, 0, -1}, intensity, compressed};
    return region;
}

Scene with_end_wall() {
    Scene scene;
    scene.materials.push_back({});
    scene.objects.push_back({"end wall", make_quad({-2000, -1000, -700}, {2000, 1000, -700}, 2, true, 0), 0});
    return scene;
}

// Along -z: compressed by 3 over z -100..-300, stretched by 0.5 over -300..-500, sharing z = -300.
Scene adjacent_warped_regions() {
    Scene scene = with_end_wall();
    scene.regions = {warped_box("compressed", {-200, -200, -300}, {200, 200, -100}, true, 3),
                     warped_box("stretched", {-200, -200, -500}, {200, 200, -300}, false, 0.5)};
    return scene;
}

Portal shifted_quad(const char* name, const glm::vec3& min, const glm::vec3& max, const glm::dvec3& shift) {
    Portal portal;
    portal.name = name;
    portal.mesh = make_quad(min, max, 2, true, 0);
    portal.transform.translation = shift;
    return portal;
}

// A door on the entry face (z = -100) of a compressed region, opening 1000 units to the side,
// where nothing is warped; and one far away, so that there is an order of portals to change.
Scene portal_on_a_region_face() {
    Scene scene = with_end_wall();
    scene.regions = {warped_box("compressed", {-200, -200, -300}, {200, 200, -100}, true, 3),
                     warped_box("far region", {-200, -200, -5000}, {200, 200, -4000}, true, 2)};
    scene.portals = {shifted_quad("door", {-50, -50, -100}, {50, 50, -100}, {1000, 0, 0}),
                     shifted_quad("far door", {-1950, -50, -100}, {-1850, 50, -100}, {0, 0, 300})};
    return scene;
}

// A door at z = -100 whose exit lies on the entry face of a compressed region 1000 units aside.
Scene exit_onto_a_region_face() {
    Scene scene = portal_on_a_region_face();
    scene.regions[0] = warped_box("compressed", {800, -200, -300}, {1200, 200, -100}, true, 3);
    return scene;
}

// The ends of sixteen paths from origin, stepped as the renderer steps them: in the packet while
// it can, by a LightPath from where it hands a lane over.
std::vector<PathEnd> packet_ends(const World& world, const glm::vec3& origin, const std::vector<glm::vec3>& directions) {
    constexpr int kLanes = LightPathPacket::kLanes;
    const LightPathPacket::Tables tables(world.scene, *world.rays);
    const int depth = world.scene.max_portal_depth;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];
    for (int k = 0; k < kLanes; ++k) dx[k] = directions[k].x, dy[k] = directions[k].y, dz[k] = directions[k].z;
    LightPathPacket packet;
    packet.clear();
    packet.start(kAllLanes, origin, dx, dy, dz, warped_region_at(world.scene, origin), depth, tables);
    std::vector<std::optional<PathEnd>> ends(kLanes);
    while (packet.active()) {
        alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], vx[kLanes], vy[kLanes], vz[kLanes];
        packet.segments(origin, dx, dy, dz, ox, oy, oz, vx, vy, vz);
        alignas(64) int active[kLanes];
        for (int k = 0; k < kLanes; ++k) active[k] = packet.active() >> k & 1u ? -1 : 0;
        PacketHits hits;
        intersect_packet(active, world.rays->handle(), context, {ox, oy, oz, vx, vy, vz}, kLightMask, hits);
        const std::uint32_t handed = packet.advance(hits, tables);
        for (int k = 0; k < kLanes; ++k) {
            if (!(handed >> k & 1u)) continue;
            LightPath path(world.scene, *world.rays, packet.state(k), depth, {});
            if (hits.geometry[k] != RTC_INVALID_GEOMETRY_ID && path.skips(hits.geometry[k], hits.primitive[k]))
                path.advance_single(context);
            else
                path.advance(hits.geometry[k], hits.primitive[k], hits.u[k], hits.v[k], hits.t[k]);
            while (!path.done()) path.advance_single(context);
            ends[k] = path.end();
        }
    }
    LightPathPacket::Ends packet_ends;
    packet.ends(packet_ends);
    std::vector<PathEnd> out;
    for (int k = 0; k < kLanes; ++k) {
        if (!ends[k]) {
            PathEnd end;
            end.kind = PathEndKind(packet_ends.kind[k]);
            end.intended_distance = packet_ends.intended_distance[k];
            end.portal_crossings = packet_ends.portal_crossings[k];
            end.direction = {packet_ends.dx[k], packet_ends.dy[k], packet_ends.dz[k]};
            ends[k] = end;
        }
        out.push_back(*ends[k]);
    }
    return out;
}

// Sixteen directions about -z, a tenth of a radian apart.
std::vector<glm::vec3> fan() {
    std::vector<glm::vec3> directions;
    for (int k = 0; k < LightPathPacket::kLanes; ++k)
        directions.push_back(glm::normalize(glm::vec3(0.1f * float(k % 4 - 1.5f), 0.1f * float(k / 4 - 1.5f), -1)));
    return directions;
}

// Both the path alone and the packet's, every ray of the fan: the warps act along z alone, so a
// ray from the origin along d meets the end wall (z = -700) after the intended distance
// intended_along_axis / |d.z|, at x = x_shift + that distance times d.x.
void expect_light(const World& world, double intended_along_axis, double x_shift, int boundaries, int portals) {
    const std::vector<glm::vec3> directions = fan();
    const std::vector<PathEnd> packet = packet_ends(world, {0, 0, 0}, directions);
    for (int k = 0; k < LightPathPacket::kLanes; ++k) {
        SCOPED_TRACE("ray " + std::to_string(k));
        const glm::vec3 d = directions[k];
        const PathEnd alone = world.trace({0, 0, 0}, d);
        ASSERT_EQ(alone.kind, PathEndKind::Solid);
        EXPECT_NEAR(alone.intended_distance, intended_along_axis / -d.z, 1e-2);
        EXPECT_NEAR(alone.position.z, -700, 1e-2);
        EXPECT_NEAR(alone.position.x, x_shift + intended_along_axis * d.x / -d.z, 2e-2);
        EXPECT_EQ(alone.boundary_crossings, boundaries);
        EXPECT_EQ(alone.portal_crossings, portals);
        EXPECT_EQ(packet[k].kind, PathEndKind::Solid);
        EXPECT_NEAR(packet[k].intended_distance, alone.intended_distance, 1e-3);
        EXPECT_EQ(packet[k].portal_crossings, portals);
    }
}

std::string crossing_name(const Scene& scene, const Crossing& crossing) {
    const bool portal = crossing.kind == Crossing::Kind::Portal;
    const std::string name = portal ? scene.portals[crossing.index].name : scene.regions[crossing.index].name;
    return (portal ? "through " : crossing.kind == Crossing::Kind::EnterRegion ? "into " : "out of ") + name;
}

// A body walking -z from the origin at 200 units/s: what it crosses when, against closed forms.
void expect_walk(const World& world, double seconds, const std::vector<std::pair<double, std::string>>& expected) {
    const BodyState start = world.space->at({0, 0, 0}, 0, 0);
    for (double hz : kTickRates) {
        SCOPED_TRACE(std::to_string(hz) + " Hz");
        Simulation walked = replay(world.scene, *world.space, keys({{0, 'w', true}}), hz, seconds, &start);
        std::vector<std::pair<double, std::string>> crossed;
        for (const TimedCrossing& c : walked.crossings()) crossed.push_back({c.time, crossing_name(world.scene, c.crossing)});
        // Crossings at one instant in any order: the lists' order changes which comes first.
        auto by_time_then_name = [](const auto& a, const auto& b) {
            return std::abs(a.first - b.first) > 1e-9 ? a.first < b.first : a.second < b.second;
        };
        std::sort(crossed.begin(), crossed.end(), by_time_then_name);
        auto wanted = expected;
        std::sort(wanted.begin(), wanted.end(), by_time_then_name);
        ASSERT_EQ(crossed.size(), wanted.size());
        for (std::size_t c = 0; c < crossed.size(); ++c) {
            EXPECT_EQ(crossed[c].second, wanted[c].second);
            EXPECT_NEAR(crossed[c].first, wanted[c].first, 1e-9) << wanted[c].second;
        }
    }
}

TEST(StackedRegions, LightAndBodiesLeaveOneWarpedRegionForTheNextWhereTheyShareAFace) {
    for (const Scene& order : in_every_order(adjacent_warped_regions())) {
        World world(order);
        // Along the axis: 100 outside, 200 compressed by 1 + 3, 200 stretched by 1 - 0.5, 200
        // outside. Four boundaries, the shared face counted for each region.
        expect_light(world, 100 + 200 / 4.0 + 200 / 0.5 + 200, 0, 4, 0);
        // Walking at 200 units/s, through each in a quarter and twice the time it looks.
        const double speed = 200, in_a = 0.5, in_b = in_a + 200 / (4 * speed), out = in_b + 200 / (0.5 * speed);
        expect_walk(world, out + 0.1,
                    {{in_a, "into compressed"}, {in_b, "out of compressed"}, {in_b, "into stretched"}, {out, "out of stretched"}});
    }
}

TEST(StackedRegions, APortalOnARegionsFaceIsCrossedAfterTheBoundary) {
    for (const Scene& order : in_every_order(portal_on_a_region_face())) {
        World world(order);
        // Into the compressed region at the face, then through the door lying on it: out 1000
        // units aside, where nothing is warped.
        expect_light(world, 700, 1000, 1, 1);
        expect_walk(world, 1.0, {{0.5, "into compressed"}, {0.5, "through door"}});
        BodyState body = world.space->at({0, 0, 0}, 0, 0);
        world.space->move(body, {0, 0, -1}, 200);
        EXPECT_EQ(body.warped_region, -1);
        EXPECT_NEAR(body.eye.x, 1000, 1e-9);
        EXPECT_NEAR(body.eye.z, -200, 1e-9);
    }
}

TEST(StackedRegions, AnExitOntoARegionsFaceGoesOnInsideIt) {
    for (const Scene& order : in_every_order(exit_onto_a_region_face())) {
        World world(order);
        // Out of the door onto the compressed region's face and on inside it: 100, then 200
        // compressed by 4, then 400; one boundary, the far one.
        expect_light(world, 100 + 200 / 4.0 + 400, 1000, 1, 1);
        expect_walk(world, 1.0, {{0.5, "through door"}, {0.5 + 200 / (4 * 200.0), "out of compressed"}});
    }
}

// Sharing a face is not overlapping: scene 4 with its tunnel's region cut in two at z = -300,
// compressed before and stretched after, loads; moved into each other by a unit, it does not.
TEST(StackedRegions, CheckAcceptsWarpedRegionsSharingAFaceAndRejectsOverlappingOnes) {
    std::ifstream original(kSource / "scenes/thesis/4-compressed-tunnel.json");
    nlohmann::json scene = nlohmann::json::parse(original);
    const nlohmann::json region = scene["regions"][0];
    auto halves = [&](double second_max_z) {
        nlohmann::json first = region, second = region;
        first["mesh"]["box"]["min"][2] = -300;
        second["mesh"]["box"]["max"][2] = second_max_z;
        second["mode"] = "stretched", second["intensity"] = 0.5;
        scene["regions"] = {first, second};
        const std::filesystem::path file = std::filesystem::temp_directory_path() / "bolyai-adjacent-regions.json";
        std::ofstream(file) << scene.dump();
        auto loaded = load_scene(file);
        std::filesystem::remove(file);
        return loaded;
    };
    auto adjacent = halves(-300);
    EXPECT_TRUE(adjacent.ok()) << adjacent.error();
    auto overlapping = halves(-299);
    ASSERT_FALSE(overlapping.ok());
    EXPECT_NE(overlapping.error().find("/regions/1: this warped region overlaps the warped region at /regions/0"),
              std::string::npos)
        << overlapping.error();
}

}  // namespace
}  // namespace bolyai
