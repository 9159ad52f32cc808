// Light obeys rotating regions as bodies do (SPEC 3.4): a body flying from the eye along a
// pixel's direction, with the pixel's yaw and pitch, ends where the pixel's light path ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "body_world.h"
#include "render/probe.h"
#include "scene/load.h"
#include "space/body.h"
#include "space/ray_scene.h"

namespace bolyai {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes";

// Tight enough (chords of 0.02 degrees, straying a fiftieth of a pixel) that the comparison is
// of the laws, not of the chords: at 0.1 degrees scene 8's ends are 1.2e-3 off.
ChordBound tight_chords(const Camera& camera, int height) {
    return ChordBound::for_view(0.02, 0.02, camera.fov_deg, height);
}

Camera camera_at(const Scene& scene, const glm::dvec3& eye, double yaw_deg, double pitch_deg) {
    Camera camera;
    camera.position = eye;
    camera.orientation = orientation_from_yaw_pitch(yaw_deg, pitch_deg);
    camera.fov_deg = scene.fov_deg;
    return camera;
}

struct Pose {
    const char* scene;
    glm::dvec3 eye;
    double yaw_deg, pitch_deg;
};

class FlyingAlongAPixel : public ::testing::TestWithParam<Pose> {};

TEST_P(FlyingAlongAPixel, BodyEndsWhereThePixelsLightPathEnds) {
    const Pose& pose = GetParam();
    Scene scene = load_scene(kScenes / pose.scene).value();
    // A point, nearly: it stops a radius short of what light meets, which at a grazing angle a is
    // radius / sin(a) along its way.
    scene.body_radius = 1e-6;
    BodyWorld world(std::move(scene));
    const Camera camera = camera_at(world.scene, pose.eye, pose.yaw_deg, pose.pitch_deg);
    constexpr int kWidth = 160, kHeight = 120;
    int compared = 0, turned = 0;
    for (int py = 5; py < kHeight; py += 22)
        for (int px = 5; px < kWidth; px += 22) {
            const PixelProbe probe = probe_pixel(world.scene, *world.rays, camera, px + 0.5, py + 0.5, kWidth, kHeight,
                                                 tight_chords(camera, kHeight), world.scene.max_portal_depth);
            if (probe.end.kind != PathEndKind::Solid) continue;
            SCOPED_TRACE("pixel " + std::to_string(px) + " " + std::to_string(py));
            ++compared;
            turned += glm::dot(probe.end.direction, probe.direction) < 0.99;
            // Flown in ticks of two sizes: where it ends does not depend on them.
            for (double tick : {1.0 / 60, 1.0 / 7}) {
                BodyState body = world.space->at(pose.eye, 0, 0);
                body.frame = probe.looking.frame;
                body.pitch_deg = glm::degrees(probe.looking.pitch);
                body.mode = MoveMode::Fly;
                const double step = world.scene.walk_speed * tick;
                for (double left = probe.end.intended_distance; left > 0; left -= step)
                    world.space->move(body, {0, 0, -1}, std::min(step, left));
                EXPECT_LT(glm::length(body.eye - probe.end.position), 1e-3) << "tick " << tick;
            }
        }
    std::printf("[ flying ] %s: %d pixels' paths met a solid, %d of them turned by more than 8 degrees\n", pose.scene, compared,
                turned);
    EXPECT_GT(compared, 10);
}

INSTANTIATE_TEST_SUITE_P(Scenes, FlyingAlongAPixel,
                         ::testing::Values(Pose{"thesis/8-rotating-tunnel-2.json", {750, 0, 400}, 0, 0},
                                           Pose{"thesis/8-rotating-tunnel-2.json", {750, 0, -100}, 0, -10},
                                           Pose{"showcase/round-the-corner.json", {0, 0, 700}, 0, 0},
                                           Pose{"showcase/round-the-corner.json", {-100, -30, -300}, 30, 0},
                                           Pose{"thesis/7-rotating-tunnel.json", {650, 0, 400}, 0, 0},
                                           Pose{"thesis/7-rotating-tunnel.json", {650, -50, -100}, 20, 5}),
                         [](const ::testing::TestParamInfo<Pose>& info) {
                             std::string stem = std::filesystem::path(info.param.scene).stem().string();
                             std::replace(stem.begin(), stem.end(), '-', '_');
                             return stem + (info.index % 2 ? "_inside" : "_at_the_door");
                         });

// The corner's corridor is built along the way a body walking in down its middle takes: it
// comes out heading -x, turned by the region's whole 90 degrees, at the middle's end
// (800 / sqrt(2) along -z), whatever the tick.
TEST(TurningLight, AWalkDownTheCornersMiddleTurnsByNinetyDegrees) {
    BodyWorld world(load_scene(kScenes / "showcase/round-the-corner.json").value());
    for (double tick : {1.0 / 60, 1.0 / 144, 1.0 / 10}) {
        BodyState body = world.space->start();
        for (double walked = 0; walked < 2200; walked += world.scene.walk_speed * tick)
            world.space->move(body, {0, 0, -1}, world.scene.walk_speed * tick);
        const glm::dvec3 heading = body.frame * glm::dvec3(0, 0, -1);
        EXPECT_NEAR(glm::degrees(std::atan2(-heading.x, -heading.z)), 90, 1e-4) << "tick " << tick;
        EXPECT_NEAR(body.eye.z, -800 / std::sqrt(2.0), 1e-2) << "tick " << tick;
    }
}

// Scene 7 rolls about the body's forward axis: a path along the tunnel's axis turns its frame
// but keeps its direction, and goes straight through.
TEST(TurningLight, RollLeavesAPathAlongTheTunnelStraight) {
    const Scene scene = load_scene(kScenes / "thesis/7-rotating-tunnel.json").value();
    RayScene rays(scene);
    const Camera camera = camera_at(scene, {650, -50, 400}, 0, 0);
    const PixelProbe probe = probe_pixel(scene, rays, camera, 0.5, 0.5, 1, 1, tight_chords(camera, 600), scene.max_portal_depth);
    ASSERT_EQ(probe.direction, glm::dvec3(0, 0, -1));
    int inside = 0;
    for (const PathEvent& event : probe.events) {
        inside += event.kind == PathEvent::Kind::EnterRegion;
        EXPECT_NEAR(event.point.x, 650, 1e-9);
        EXPECT_NEAR(event.point.y, -50, 1e-9);
    }
    EXPECT_EQ(inside, 1);
    EXPECT_LT(glm::length(probe.end.direction - probe.direction), 1e-12);
}

// The same pixel's path with the renderer's default bound ends within the pixel the bound
// allows (a third, here asked to hold to one, seen from where the path has come) of where the
// tight bound's ends.
TEST(TurningLight, DefaultChordsEndWithinAPixelOfTightOnes) {
    const Scene scene = load_scene(kScenes / "thesis/8-rotating-tunnel-2.json").value();
    RayScene rays(scene);
    const Camera camera = camera_at(scene, {750, 0, 400}, 0, 0);
    constexpr int kWidth = 800, kHeight = 600;
    const double footprint = 2 * std::tan(glm::radians(camera.fov_deg) / 2) / kHeight;
    int compared = 0;
    for (int py = 150; py < 450; py += 50)
        for (int px = 200; px < 600; px += 50) {
            const PixelProbe tight = probe_pixel(scene, rays, camera, px + 0.5, py + 0.5, kWidth, kHeight,
                                                 tight_chords(camera, kHeight), scene.max_portal_depth);
            const PixelProbe fast = probe_pixel(scene, rays, camera, px + 0.5, py + 0.5, kWidth, kHeight, ChordBound{},
                                                scene.max_portal_depth);
            if (tight.end.kind != PathEndKind::Solid || fast.end.kind != PathEndKind::Solid) continue;
            ++compared;
            // Across the way the light arrives: along it, a surface met at a grazing angle moves
            // the point far for a small stray, as the pixel's footprint there stretches too.
            const glm::dvec3 moved = fast.end.position - tight.end.position;
            const glm::dvec3 across = moved - glm::dot(moved, tight.end.direction) * tight.end.direction;
            EXPECT_LT(glm::length(across), footprint * tight.end.apparent_distance) << "pixel " << px << " " << py;
        }
    EXPECT_GT(compared, 20);
}

}  // namespace
}  // namespace bolyai
