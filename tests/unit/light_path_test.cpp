// Rays of light through portals and warped regions, against closed forms.
#include <gtest/gtest.h>

#include "scene/mesh.h"
#include "space/ray_path.h"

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

}  // namespace
}  // namespace bolyai
