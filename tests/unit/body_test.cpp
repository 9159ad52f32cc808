// Bodies through the elements, against closed forms; light and bodies agree; tick independence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <random>

#include "scene/load.h"
#include "scene/mesh.h"
#include "sim/simulation.h"
#include "space/laws.h"
#include "space/ray_path.h"
#include "angles.h"
#include "body_world.h"
#include "stress.h"

namespace bolyai {
namespace {

const std::filesystem::path kSource = BOLYAI_SOURCE_DIR;
const glm::dvec3 kForward(0, 0, -1), kBackward(0, 0, 1);

// A scene with its Embree scene and body space, loaded once per test.
struct World : BodyWorld {
    using BodyWorld::BodyWorld;
    static World thesis(const std::string& name) { return World(thesis_scene(name)); }
};

TEST(Body, ThesisPortalMovesTheBodyByExitMinusCentre) {
    World world = World::thesis("1-3d-portal.json");
    BodyState body = world.space->at({-150, 0, 400}, 0, 0);
    MoveResult moved = world.space->move(body, kForward, 600);
    ASSERT_EQ(moved.crossings.size(), 1u);
    EXPECT_EQ(moved.crossings[0].kind, Crossing::Kind::Portal);
    EXPECT_NEAR(moved.crossings[0].fraction, 200.0 / 600, 1e-12);
    // 600 units along -z, shifted by e - c = (0, 0, -550).
    EXPECT_NEAR(glm::length(body.eye - glm::dvec3(-150, 0, 400 - 600 - 550)), 0, 1e-9);
    EXPECT_NEAR(angle_between(body.frame, glm::dquat(1, 0, 0, 0)), 0, 1e-9);
}

// Two rooms joined by a two-way portal that turns 90 degrees about y and doubles sizes.
Scene turning_portal_scene() {
    Scene scene;
    scene.materials.push_back({});
    scene.objects.push_back({"floor", make_quad({-3000, -200, -3000}, {3000, -200, 3000}, 1, true, 0), 0});
    Portal door;
    door.name = "door";
    door.mesh = make_quad({-60, -100, -300}, {60, 100, -300}, 2, true, 0);
    door.transform.rotation = glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0));
    door.transform.scale = 2;
    door.transform.translation = {1000, 0, 0};
    door.twin = 1;
    Portal back;
    back.name = "back";
    back.mesh = door.mesh;
    for (auto& v : back.mesh.positions) v = glm::vec3(door.transform.apply_point(glm::dvec3(v)));
    back.transform = door.transform.inverse();
    back.twin = 0;
    scene.portals = {door, back};
    return scene;
}

TEST(Body, RotatedScalingPortalTurnsScalesAndReturns) {
    World world(turning_portal_scene());
    const Similarity& m = world.scene.portals[0].transform;
    BodyState start = world.space->at({10, 0, 0}, 0, 0);
    BodyState body = start;
    MoveResult through = world.space->move(body, kForward, 500);
    ASSERT_EQ(through.crossings.size(), 1u);
    // 300 units to the door, then 200 own units at scale 2 = 400 world units along R(-z).
    glm::dvec3 expected = m.apply_point({10, 0, -300}) + (m.rotation * kForward) * 400.0;
    EXPECT_NEAR(glm::length(body.eye - expected), 0, 1e-9);
    EXPECT_NEAR(body.scale, 2, 1e-12);
    EXPECT_NEAR(angle_between(body.frame, m.rotation), 0, 1e-9);
    // Turn round, walk back through the twin and turn round again: back at the start.
    world.space->turn(body, 180, 0);
    MoveResult back = world.space->move(body, kForward, 500);
    ASSERT_EQ(back.crossings.size(), 1u);
    EXPECT_EQ(back.crossings[0].index, 1);
    world.space->turn(body, 180, 0);
    EXPECT_NEAR(glm::length(body.eye - start.eye), 0, 1e-9);
    EXPECT_NEAR(body.scale, 1, 1e-12);
    EXPECT_NEAR(angle_between(body.frame, start.frame), 0, 1e-6);
}

// Walking the infinite tunnel (scene 3) in moves shorter than one lap, so each crosses at most
// once: the far portal at z = -1150 puts the body back at z = 330, so after walking D from z = 0
// the body is at z = -D + 1480 n, n = 1 + floor((D - 1150) / 1480) crossings (none before 1150).
TEST(StressPortalCrossings, InfiniteTunnelMatchesTheClosedForm) {
    World world = World::thesis("3-infinite-tunnel.json");
    const long crossings_wanted = stress_count(10000, 100000);
    const double step = 1000, lap = 1480, first = 1150, scene_size = 1500;
    BodyState body = world.space->at({0, 0, 0}, 0, 0);
    double walked = 0, worst_position = 0, worst_norm = 0;
    long crossed = 0;
    while (crossed < crossings_wanted) {
        MoveResult moved = world.space->move(body, kForward, step);
        ASSERT_EQ(moved.stop, MoveStop::None) << "after " << crossed << " crossings";
        ASSERT_LE(moved.crossings.size(), 1u);
        crossed += long(moved.crossings.size());
        walked += step;
        long laps = walked < first ? 0 : 1 + long(std::floor((walked - first) / lap));
        ASSERT_EQ(crossed, laps) << "after walking " << walked;
        glm::dvec3 expected(0, 0, -walked + lap * double(laps));
        worst_position = std::max(worst_position, glm::length(body.eye - expected));
        worst_norm = std::max(worst_norm, std::abs(glm::length(body.frame) - 1));
    }
    std::printf("[ stress ] %ld tunnel crossings: position error %.3g, |frame| - 1 %.3g\n", crossed, worst_position,
                worst_norm);
    EXPECT_LT(worst_position, 1e-6 * scene_size);
    EXPECT_LT(worst_norm, 1e-9);
    EXPECT_NEAR(body.scale, 1, 1e-12);
    EXPECT_NEAR(angle_between(body.frame, glm::dquat(1, 0, 0, 0)), 0, 1e-9);
}

// Through a portal that turns 90 degrees and doubles sizes and straight back through its twin,
// again and again, without turning round (walking backwards): every round trip must return the
// body to where it started, at scale 1, facing the same way.
TEST(StressPortalCrossings, TurningScalingPairBackAndForth) {
    World world(turning_portal_scene());
    const long round_trips = stress_count(5000, 50000);
    const double room = 1000;  // the distances walked
    BodyState start = world.space->at({10, 0, 0}, 0, 0);
    BodyState body = start;
    double worst_position = 0, worst_norm = 0, worst_angle = 0, worst_scale = 0;
    for (long trip = 0; trip < round_trips; ++trip) {
        MoveResult there = world.space->move(body, kForward, 500);
        MoveResult back = world.space->move(body, kBackward, 500);
        ASSERT_EQ(there.crossings.size(), 1u) << "trip " << trip;
        ASSERT_EQ(back.crossings.size(), 1u) << "trip " << trip;
        ASSERT_EQ(back.crossings[0].index, 1) << "trip " << trip;
        worst_position = std::max(worst_position, glm::length(body.eye - start.eye));
        worst_norm = std::max(worst_norm, std::abs(glm::length(body.frame) - 1));
        worst_angle = std::max(worst_angle, angle_between(body.frame, start.frame));
        worst_scale = std::max(worst_scale, std::abs(body.scale - 1));
    }
    std::printf("[ stress ] %ld crossings of a turning, scaling pair: position error %.3g, |frame| - 1 %.3g, "
                "angle %.3g deg, scale %.3g\n",
                2 * round_trips, worst_position, worst_norm, worst_angle, worst_scale);
    EXPECT_LT(worst_position, 1e-6 * room);
    EXPECT_LT(worst_norm, 1e-9);
    EXPECT_LT(worst_angle, glm::degrees(1e-9));  // 1e-9 rad
    EXPECT_LT(worst_scale, 1e-12);
}

TEST(Body, CompressedAndStretchedTunnelsAgreeWithLight) {
    for (const char* name : {"4-compressed-tunnel.json", "5-expanded-tunnel.json"}) {
        SCOPED_TRACE(name);
        World world = World::thesis(name);
        const Region& region = world.scene.regions[0];
        double sigma = region.warped.compressed ? 1 : -1, i = region.warped.intensity;
        const double length = 590, speed = world.scene.walk_speed;
        BodyState start = world.space->at({650, 0, 100}, 0, 0);
        std::vector<InputEvent> walk = {{InputEvent::Type::Key, 0, 'w', true}};
        double expected_inside = length / ((1 + sigma * i) * speed);
        Simulation simulation = replay(world.scene, *world.space, walk, 120, 105 / speed + expected_inside + 0.1, &start);
        ASSERT_GE(simulation.crossings().size(), 2u);
        double entered = simulation.crossings()[0].time, left = simulation.crossings()[1].time;
        EXPECT_NEAR(entered, 105 / speed, 1e-9);
        EXPECT_NEAR(left - entered, expected_inside, 1e-9);

        // Light cast along the axis from just inside reaches the far end after the intended
        // distance the body needs to get there: the same law.
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        glm::vec3 inside(650, 0, -6);
        PathEnd ray = trace_light_path(world.scene, *world.rays, {inside, {0, 0, -1}, warped_region_at(world.scene, inside), 1},
                                       16, context);
        EXPECT_EQ(ray.kind, PathEnd::Kind::Sky);  // level with the eye, out of the far end
        BodyState body = world.space->at(glm::dvec3(inside), 0, 0);
        ASSERT_EQ(body.warped_region, 0);
        const double needed = 589 / (1 + sigma * i);
        MoveResult moved = world.space->move(body, kForward, needed + 10);
        ASSERT_FALSE(moved.crossings.empty());
        double body_distance = moved.crossings[0].fraction * (needed + 10);
        EXPECT_NEAR(body_distance, needed, 1e-9);
        EXPECT_NEAR(ray.intended_distance, body_distance, 1e-4 * needed);  // float rays
    }
}

TEST(Body, ScalingRegionForwardBackAndTenThousandRoundTrips) {
    World world = World::thesis("6-shrinking-tunnel.json");
    const double f = 0.3;
    BodyState body = world.space->at({650, 0, 100}, 0, 0);
    // Shrinking on the way, the body needs (1 - 1/f) L / ln f = 755.9 own units for the 390
    // world units inside; 2000 take it through and 341 world units beyond, and back again.
    world.space->move(body, kForward, 2000);
    EXPECT_NEAR(body.scale, f, 1e-12);
    EXPECT_NEAR(body.eye.y, -200 + f * 200, 1e-9);
    world.space->move(body, kBackward, 2000);
    EXPECT_NEAR(body.scale, 1, 1e-12);
    EXPECT_NEAR(body.eye.z, 100, 1e-9);
    for (int trip = 0; trip < 10000; ++trip) {
        world.space->move(body, kForward, 2000);
        world.space->move(body, kBackward, 2000);
    }
    EXPECT_LT(std::abs(body.scale - 1), 1e-12);
    EXPECT_NEAR(body.eye.y, 0, 1e-9);
    EXPECT_NEAR(body.eye.z, 100, 1e-6);
}

// Scene 6 walked from its narrow end back towards the mouth: the body grows until its sphere
// meets the roof. In walk mode the eye is s * 200 above the floor (y = -200) and the sphere's
// radius s * 20, so its top -200 + 220 s meets the roof's underside (y = 200) at s = 400/220; the
// scale is f^(d/L) of the axial distance d, so that happens d = L ln(400/220) / ln(1/f) into the
// region from its far face (z = -395). The body stops there, a skin (1e-9 of the radius) short,
// at every tick rate.
TEST(Body, GrowingIntoTheRoofStopsAtTheContactAtEveryTickRate) {
    World world = World::thesis("6-shrinking-tunnel.json");
    const double f = 0.3, length = 390, contact = 400.0 / 220;
    const glm::dvec3 expected(650, -200 + 200 * contact, -395 + length * std::log(contact) / std::log(1 / f));
    const BodyState start = world.space->at({650, 0, -500}, 180, 0);
    std::vector<InputEvent> walk = {{InputEvent::Type::Key, 0, 'w', true}};
    std::optional<glm::dvec3> first;
    for (double hz : {10.0, 30.0, 60.0, 144.0, 1000.0}) {
        Simulation walked = replay(world.scene, *world.space, walk, hz, 3, &start);
        const BodyState& body = walked.body();
        std::printf("[ contact ] %6g Hz: scale - 400/220 = %.3g, eye off the closed form by %.3g\n", hz,
                    body.scale - contact, glm::length(body.eye - expected));
        EXPECT_NEAR(body.scale, contact, 1e-9) << hz << " Hz";
        EXPECT_LT(glm::length(body.eye - expected), 1e-6) << hz << " Hz";
        if (!first) first = body.eye;
        EXPECT_LT(glm::length(body.eye - *first), 1e-9) << hz << " Hz";
        // Stopped: pressing on moves it no further.
        BodyState pressed = body;
        EXPECT_EQ(world.space->move(pressed, kForward, 100).stop, MoveStop::Ceiling);
        EXPECT_LT(glm::length(pressed.eye - body.eye), 1e-12);
        EXPECT_FALSE(world.space->overlaps_solid(body.eye, world.space->radius(body)));
    }
}

// The same tunnel without its roof: now the eye meets the region's ceiling (y = 205) first, at
// -200 + 200 s = 205, s = 405/200, and stops there.
TEST(Body, GrowingEyeStopsAtTheCeilingAtEveryTickRate) {
    auto loaded = load_scene(kSource / "scenes/thesis/6-shrinking-tunnel.json");
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    std::erase_if(loaded->objects, [](const SceneObject& object) { return object.name == "roof"; });
    World world(std::move(loaded.value()));
    const double f = 0.3, length = 390, ceiling = 405.0 / 200;
    const glm::dvec3 expected(650, 205, -395 + length * std::log(ceiling) / std::log(1 / f));
    const BodyState start = world.space->at({650, 0, -500}, 180, 0);
    std::vector<InputEvent> walk = {{InputEvent::Type::Key, 0, 'w', true}};
    for (double hz : {10.0, 30.0, 60.0, 144.0, 1000.0}) {
        Simulation walked = replay(world.scene, *world.space, walk, hz, 3, &start);
        std::printf("[ ceiling ] %6g Hz: scale - 405/200 = %.3g, eye off the closed form by %.3g\n", hz,
                    walked.body().scale - ceiling, glm::length(walked.body().eye - expected));
        EXPECT_NEAR(walked.body().scale, ceiling, 1e-9) << hz << " Hz";
        EXPECT_LT(glm::length(walked.body().eye - expected), 1e-9) << hz << " Hz";
    }
}

// A doorway that scales by 3 into a room where the grown body does not fit: under a slab, or in
// a scaling region whose ceiling lies below the exit's eye. Either way the door stops the body
// as a wall would, a skin (1e-9 of its radius) short of it, at every tick rate, and it can walk
// away again.
TEST(Body, AScalingPortalsExitWithoutRoomStopsTheBodyAtTheDoorAtEveryTickRate) {
    for (bool slab : {true, false}) {
        SCOPED_TRACE(slab ? "under a slab" : "below a ceiling");
        Scene scene;
        scene.materials.push_back({});
        Portal door;
        door.name = "door";
        door.mesh = make_quad({-60, -200, -300}, {60, 100, -300}, 2, true, 0);
        door.transform.scale = 3;
        door.transform.translation = {5000, 400, 900};  // the eye at (0, 0, -300) comes out at (5000, 400, 0)
        scene.portals.push_back(door);
        if (slab) {
            // 3 * 20 = 60 is the grown radius: a slab 40 above the exit's eye.
            scene.objects.push_back({"slab", make_box({4800, 440, -200}, {5200, 480, 200}, {}, Facing::Outward, 0), 0});
        } else {
            Region low{};
            low.kind = Region::Kind::Scaling;
            low.name = "low room";
            low.mesh = make_box({4800, -300, -200}, {5200, 1000, 200}, {}, Facing::Outward, 0);
            low.scaling = {{0, 0, -1}, 0.5, 300, 390};  // ceiling below the exit's eye at 400
            scene.regions.push_back(low);
        }
        World world(std::move(scene));
        const BodyState start = world.space->at({0, 0, 0}, 0, 0);
        std::vector<InputEvent> walk = {{InputEvent::Type::Key, 0, 'w', true}};
        const double stop = -300 + 1e-9 * world.scene.body_radius;
        for (double hz : {10.0, 30.0, 60.0, 144.0, 1000.0}) {
            Simulation walked = replay(world.scene, *world.space, walk, hz, 3, &start);
            std::printf("[ door ] %6g Hz: eye off the door less the skin by %.3g\n", hz, walked.body().eye.z - stop);
            EXPECT_TRUE(walked.crossings().empty()) << hz << " Hz";
            EXPECT_NEAR(walked.body().eye.z, stop, 1e-12) << hz << " Hz";
            EXPECT_NEAR(walked.body().eye.x, 0, 1e-12);
            EXPECT_EQ(walked.body().scale, 1);
            BodyState body = walked.body();
            EXPECT_EQ(world.space->move(body, kForward, 10).stop, MoveStop::BlockedExit);
            EXPECT_NEAR(body.eye.z, stop, 1e-12);
            world.space->move(body, kBackward, 100);
            EXPECT_NEAR(body.eye.z, stop + 100, 1e-9);
        }
    }
}

TEST(Body, RotatingTunnelRollsHalfATurn) {
    World world = World::thesis("7-rotating-tunnel.json");
    BodyState body = world.space->at({650, 0, 100}, 0, 0);
    world.space->move(body, kForward, 800);
    glm::dquat expected = glm::angleAxis(glm::radians(180.0), glm::dvec3(0, 0, 1));
    EXPECT_NEAR(angle_between(body.frame, expected), 0, 1e-6);
    EXPECT_NEAR(body.eye.z, 100 - 800, 1e-6);  // rolling about the heading keeps it
}

TEST(Body, RotatingTunnel2YawsThreeHundredDegreesPerRegion) {
    World world = World::thesis("8-rotating-tunnel-2.json");
    ASSERT_EQ(world.scene.regions.size(), 2u);
    // Turning changes the heading, so the body curves and slides along the tunnel's walls; the
    // law ties the turn to axial distance whatever the path: 300 degrees per 590 units along each
    // region's axis, both about the body's own y axis, so the two add.
    BodyState body = world.space->at({750, 0, -300}, 0, 0);
    const glm::dvec3 start = body.eye;
    const glm::dquat start_frame = body.frame;
    for (int leg = 0; leg < 8; ++leg) {
        world.space->move(body, leg % 2 ? glm::dvec3(1, 0, 0) : kForward, 60);
        ASSERT_EQ(body.body_regions.size(), 2u) << "left the regions on leg " << leg;
        glm::dvec3 d = body.eye - start;
        double along_first = glm::dot(glm::dvec3(0, 0, -1), d), along_second = glm::dot(glm::dvec3(-1, 0, 0), d);
        double expected_deg = 300 * along_first / 590 + 300 * along_second / 590;
        glm::dquat expected = start_frame * glm::angleAxis(glm::radians(expected_deg), glm::dvec3(0, 1, 0));
        EXPECT_NEAR(angle_between(body.frame, expected), 0, 1e-6) << "leg " << leg;
    }
    // A whole region length along one axis alone is exactly the stated turn.
    const Region& first = world.scene.regions[0];
    glm::dquat turned = turn_after(first.rotating, glm::dquat(1, 0, 0, 0), 590);
    EXPECT_NEAR(angle_between(turned, glm::angleAxis(glm::radians(300.0), glm::dvec3(0, 1, 0))), 0, 1e-9);
}

}  // namespace
}  // namespace bolyai

namespace bolyai {
namespace {

struct ThesisPath {
    const char* scene;
    glm::dvec3 start;
    double yaw_deg;
    double seconds;
};

// Each path goes through its scene's elements; the inputs turn and strafe on the way.
const ThesisPath kThesisPaths[] = {
    {"1-3d-portal.json", {-150, 0, 400}, 0, 3},
    {"2-simple-portal.json", {0, 0, 0}, 0, 3},
    {"3-infinite-tunnel.json", {0, 0, 0}, 0, 10},
    {"4-compressed-tunnel.json", {650, 0, 300}, 0, 4},
    {"5-expanded-tunnel.json", {650, 0, 300}, 0, 6},
    {"6-shrinking-tunnel.json", {650, 0, 300}, 0, 6},
    {"7-rotating-tunnel.json", {650, 0, 300}, 0, 6},
    {"8-rotating-tunnel-2.json", {750, 0, 300}, 0, 6},
    {"../showcase/door-onto-ceiling.json", {0, 0, 300}, 0, 6},
    {"../showcase/small-door-giant-room.json", {0, 0, 100}, 0, 6},
    {"../showcase/bigger-inside.json", {0, 0, 400}, 0, 12},
};

std::vector<InputEvent> path_inputs(double seconds) {
    using T = InputEvent::Type;
    return {
        {T::Key, 0, 'w', true},
        {T::Mouse, 0.37 * seconds, 0, false, 15, 5},
        {T::Key, 0.5 * seconds, 'a', true},
        {T::Key, 0.6 * seconds, 'a', false},
        {T::Mouse, 0.71 * seconds, 0, false, -30, -5},
        {T::Key, seconds, 'w', false},
    };
}

TEST(Body, TickIndependenceOnPathsThroughEveryElement) {
    for (const ThesisPath& path : kThesisPaths) {
        SCOPED_TRACE(path.scene);
        World world = World::thesis(path.scene);
        BodyState start = world.space->at(path.start, path.yaw_deg, 0);
        auto inputs = path_inputs(path.seconds);
        Simulation reference = replay(world.scene, *world.space, inputs, 1000, -1, &start);
        EXPECT_FALSE(reference.crossings().empty()) << "the path should cross the element";
        const double scene_size = 2000;  // the thesis scenes' extent
        for (double hz : {10.0, 30.0, 60.0, 144.0}) {
            Simulation run = replay(world.scene, *world.space, inputs, hz, -1, &start);
            EXPECT_LT(glm::length(run.body().eye - reference.body().eye), 1e-6 * scene_size) << hz << " Hz";
            EXPECT_NEAR(run.body().scale, reference.body().scale, 1e-9) << hz << " Hz";
            EXPECT_LT(angle_between(run.body().frame, reference.body().frame), glm::degrees(1e-6)) << hz << " Hz";  // 1e-6 rad
            EXPECT_EQ(run.crossings().size(), reference.crossings().size()) << hz << " Hz";
        }
    }
}

class StressRandomSteps : public ::testing::TestWithParam<ThesisPath> {};

// Random moves of 1 to 500 ms at walking speed, turns and mode switches. Each move is also made
// as a run of shorter ticks (1 ms to the rest) from the same state: both must end at the same
// place, the tick independence the simulation relies on; the walk continues from the whole move.
TEST_P(StressRandomSteps, NeverInAWallNeverNaNAndTickIndependent) {
    const ThesisPath& path = GetParam();
    std::mt19937 random(12345);
    std::uniform_real_distribution<double> unit(-1, 1), tick(0.001, 0.5), chance(0, 1);
    World world = World::thesis(path.scene);
    const double scene_size = 2000;
    const long steps = stress_count(20000, 100000);
    BodyState body = world.space->at(path.start, path.yaw_deg, 0);
    double worst_split = 0;
    long compared = 0;
    for (long step = 0; step < steps; ++step) {
        if (chance(random) < 0.2) world.space->turn(body, 90 * unit(random), 30 * unit(random));
        if (chance(random) < 0.01) body.mode = body.mode == MoveMode::Walk ? MoveMode::Fly : MoveMode::Walk;
        glm::dvec3 direction(unit(random), unit(random), unit(random));
        if (glm::length(direction) == 0) continue;
        direction = glm::normalize(direction);
        double seconds = tick(random);
        BodyState split = body;
        MoveResult whole = world.space->move(body, direction, world.scene.walk_speed * seconds);
        ASSERT_TRUE(std::isfinite(body.eye.x + body.eye.y + body.eye.z + body.scale)) << "step " << step;
        ASSERT_NEAR(glm::length(body.frame), 1, 1e-12);
        // A shade under the radius: contacts stop the sphere a hair (1e-9 r) short.
        ASSERT_FALSE(world.space->overlaps_solid(body.eye, world.space->radius(body) * (1 - 1e-6))) << "step " << step;
        // Refused moves (a ceiling, an exit without room) end where they are refused, which the
        // pieces meet at different points of their own; only complete moves must agree.
        if (whole.stop != MoveStop::None) continue;
        bool complete = true;
        for (double left = seconds; left > 0 && complete;) {
            double piece = std::min(left, std::max(0.001, tick(random) * left));
            complete = world.space->move(split, direction, world.scene.walk_speed * piece).stop == MoveStop::None;
            left -= piece;
        }
        if (!complete) continue;
        ++compared;
        double gap = glm::length(split.eye - body.eye);
        worst_split = std::max(worst_split, gap);
        ASSERT_LT(gap, 1e-6 * scene_size) << "step " << step << ": " << seconds << " s as one move and in ticks";
        ASSERT_NEAR(split.scale, body.scale, 1e-9 * body.scale) << "step " << step;
    }
    std::printf("[ stress ] %ld random steps, %ld split into ticks: largest gap %.3g\n", steps, compared, worst_split);
}

INSTANTIATE_TEST_SUITE_P(ThesisScenes, StressRandomSteps, ::testing::ValuesIn(kThesisPaths),
                         [](const ::testing::TestParamInfo<ThesisPath>& info) {
                             std::string stem = std::filesystem::path(info.param.scene).stem().string();
                             std::replace(stem.begin(), stem.end(), '-', '_');
                             return stem;
                         });

}  // namespace
}  // namespace bolyai

namespace bolyai {
namespace {

// The thesis' extremes of warping (compressed i = 8, stretched i = 0.99), put into the tunnels
// of scenes 4 and 5, walked through at 10 Hz, where the thesis says its camera sync failed, and
// at 1000 Hz: crossing times agree with each other and with L / ((1 + sigma i) v), the body is
// never NaN and never stuck (every tick with a key held moves it).
struct WarpedExtreme {
    const char* scene;
    double intensity;
};

class StressWarpedExtremes : public ::testing::TestWithParam<WarpedExtreme> {};

TEST_P(StressWarpedExtremes, StableAtTenHertz) {
    auto loaded = load_scene(kSource / "scenes/thesis" / GetParam().scene);
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    loaded->regions[0].warped.intensity = GetParam().intensity;
    World world(std::move(loaded.value()));
    const WarpedRegion& warped = world.scene.regions[0].warped;
    const double sigma = warped.compressed ? 1 : -1, speed = world.scene.walk_speed, length = 590;
    const double inside = length / ((1 + sigma * warped.intensity) * speed);
    // Weaving slows the way along the axis (sliding, and by cos 8 degrees): a fifth more time.
    const double until = std::ceil(10 * (105 / speed + 1.2 * inside + 1)) / 10;  // whole 10 Hz ticks
    // Straight along the axis, then again with the mouse weaving, so it slides along the walls.
    using T = InputEvent::Type;
    std::vector<InputEvent> straight = {{T::Key, 0, 'w', true}};
    std::vector<InputEvent> weaving = straight;
    for (int k = 1; k * 0.25 < until; ++k) weaving.push_back({T::Mouse, k * 0.25, 0, false, k % 2 ? 80.0 : -80.0, 0});
    BodyState start = world.space->at({650, 0, 100}, 0, 0);
    for (const auto* inputs : {&straight, &weaving}) {
        SCOPED_TRACE(inputs == &straight ? "straight" : "weaving");
        Simulation fine = replay(world.scene, *world.space, *inputs, 1000, until, &start);
        Simulation coarse(world.scene, *world.space, start);
        std::size_t next = 0;
        for (int k = 1; k <= std::lround(10 * until); ++k) {
            glm::dvec3 before = coarse.body().eye;
            while (next < inputs->size() && (*inputs)[next].time <= k * 0.1) {
                coarse.advance_to((*inputs)[next].time);
                coarse.apply((*inputs)[next++]);
            }
            coarse.advance_to(k * 0.1);
            const BodyState& body = coarse.body();
            ASSERT_TRUE(std::isfinite(body.eye.x + body.eye.y + body.eye.z)) << "tick " << k;
            ASSERT_GT(glm::length(body.eye - before), 0) << "stuck at tick " << k;
        }
        ASSERT_GE(fine.crossings().size(), 2u);
        ASSERT_EQ(coarse.crossings().size(), fine.crossings().size());
        double worst = 0;
        for (std::size_t c = 0; c < fine.crossings().size(); ++c)
            worst = std::max(worst, std::abs(coarse.crossings()[c].time - fine.crossings()[c].time));
        std::printf("[ stress ] %s i = %g: inside %.6g s, 10 Hz against 1000 Hz crossing times within %.3g s\n",
                    GetParam().scene, warped.intensity, fine.crossings()[1].time - fine.crossings()[0].time, worst);
        EXPECT_LT(worst, 1e-9);
        EXPECT_LT(glm::length(coarse.body().eye - fine.body().eye), 1e-6 * 2000);
        if (inputs == &straight) {
            EXPECT_NEAR(fine.crossings()[1].time - fine.crossings()[0].time, inside, 1e-9 * inside);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(ThesisTunnels, StressWarpedExtremes,
                         ::testing::Values(WarpedExtreme{"4-compressed-tunnel.json", 8},
                                           WarpedExtreme{"5-expanded-tunnel.json", 0.99}),
                         [](const ::testing::TestParamInfo<WarpedExtreme>& info) {
                             return std::string(info.param.intensity > 1 ? "compressed_8" : "stretched_0_99");
                         });

}  // namespace
}  // namespace bolyai
