// The showcase scenes' far rooms, which their doors lead to, lie in a block of earth under the
// plain: from anywhere outside the earth, light reaches them only through a door.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "scene/load.h"
#include "scene/mesh.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes/showcase";

struct FarRoom {
    const char* scene;
    std::set<std::string> objects;  // the room's, all of them under the plain
};

class ShowcaseFarRooms : public ::testing::TestWithParam<FarRoom> {};

bool inside(const Bounds& box, const glm::vec3& p) {
    return glm::all(glm::greaterThan(p, box.min)) && glm::all(glm::lessThan(p, box.max));
}

constexpr int kRays = 20000;

struct Sightings {
    int in_sight = 0;       // rays that end on one of the objects looked for
    int through_doors = 0;  // of those, the rays that crossed a portal first
};

// Traces kRays light paths, ray k from start_of(k), and counts those that end on the objects named.
template <typename StartOf>
Sightings sightings(const Scene& scene, const std::set<std::string>& objects, StartOf start_of) {
    RayScene rays(scene);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    Sightings seen;
    for (int ray = 0; ray < kRays; ++ray) {
        const PathEnd end = trace_light_path(scene, rays, start_of(ray), scene.max_portal_depth, context);
        if (end.kind != PathEndKind::Solid) continue;
        const Surface& surface = rays.surface(end.geometry);
        if (surface.kind != SurfaceKind::Object || !objects.count(scene.objects[surface.index].name)) continue;
        ++seen.in_sight;
        if (end.portal_crossings > 0) ++seen.through_doors;
    }
    return seen;
}

TEST_P(ShowcaseFarRooms, ShowOnlyThroughTheirDoors) {
    const FarRoom& room = GetParam();
    auto loaded = load_scene(kScenes / room.scene);
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const Scene& scene = loaded.value();

    const SceneObject* earth = nullptr;
    for (const SceneObject& object : scene.objects)
        if (object.name == "earth") earth = &object;
    ASSERT_NE(earth, nullptr);
    const Bounds ground = mesh_bounds(earth->mesh);
    for (const SceneObject& object : scene.objects)
        if (room.objects.count(object.name)) {
            SCOPED_TRACE(object.name);
            EXPECT_TRUE(inside(ground, mesh_bounds(object.mesh).min) && inside(ground, mesh_bounds(object.mesh).max));
        }
    // Eyes all round the earth (over the plain, beyond its edges, under it), outside it.
    const glm::vec3 size = ground.max - ground.min;
    const Bounds eyes{ground.min - glm::vec3(size.x, 1000, size.z), ground.max + glm::vec3(size.x, 3000, size.z)};
    std::vector<Bounds> doors;  // on the plain, and the space before them
    for (const Portal& portal : scene.portals) {
        const Bounds door = mesh_bounds(portal.mesh);
        if (!inside(ground, door.min)) doors.push_back(door);
    }
    ASSERT_FALSE(doors.empty());
    std::mt19937 random(26);
    std::uniform_real_distribution<float> unit(0, 1), sym(-1, 1);
    const Sightings seen = sightings(scene, room.objects, [&](int ray) {
        // A quarter of the rays aim at the earth's top, another at a door from a few door sizes
        // before it; the rest go anywhere.
        const Bounds& door = doors[std::size_t(ray / 4) % doors.size()];
        const glm::vec3 reach(4 * glm::length(door.max - door.min));
        const Bounds& around = ray % 4 == 2 ? Bounds{door.min - reach, door.max + reach} : eyes;
        glm::vec3 eye;
        do eye = around.min + glm::vec3(unit(random), unit(random), unit(random)) * (around.max - around.min);
        while (inside(ground, eye));
        glm::vec3 direction(sym(random), sym(random), sym(random));
        if (ray % 4 == 1) direction = glm::vec3(ground.min.x, ground.max.y, ground.min.z) +
                                      glm::vec3(unit(random) * size.x, 0, unit(random) * size.z) - eye + 50.0f * direction;
        if (ray % 4 == 2) direction = door.min + glm::vec3(unit(random), unit(random), unit(random)) * (door.max - door.min) - eye;
        return RayStart{eye, glm::normalize(direction), -1, 1};
    });
    std::printf("[ far room ] %s: %d of %d rays end in the far room, %d through a door\n", room.scene, seen.in_sight, kRays,
                seen.through_doors);
    EXPECT_EQ(seen.through_doors, seen.in_sight) << "the far room is in sight from outside the earth";
    EXPECT_GT(seen.through_doors, 20) << "too few rays went through the doors for the test to tell";
}

// The glTF example's terrace stands in the open, but its room is closed: from anywhere inside,
// light reaches the terrace only through the doorway.
TEST(ShowcaseFarRooms, TheGltfRoomShowsItsTerraceOnlyThroughItsDoorway) {
    auto loaded = load_scene(kScenes / "gltf-portal-room.json");
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const Scene& scene = loaded.value();
    const Bounds room{{-790, -190, -1390}, {790, 590, 390}};  // inside its walls and roof
    const Bounds door = mesh_bounds(scene.portals[0].mesh);
    std::mt19937 random(26);
    std::uniform_real_distribution<float> unit(0, 1), sym(-1, 1);
    const Sightings seen = sightings(scene, {"Terrace", "Sphere"}, [&](int ray) {
        const glm::vec3 eye = room.min + glm::vec3(unit(random), unit(random), unit(random)) * (room.max - room.min);
        glm::vec3 direction(sym(random), sym(random), sym(random));
        if (ray % 2) direction = door.min + glm::vec3(unit(random), unit(random), unit(random)) * (door.max - door.min) - eye;
        return RayStart{eye, glm::normalize(direction), warped_region_at(scene, eye), 1};
    });
    std::printf("[ far room ] gltf-portal-room.json: %d of %d rays end on the terrace, %d through the doorway\n", seen.in_sight,
                kRays, seen.through_doors);
    EXPECT_EQ(seen.through_doors, seen.in_sight) << "the terrace is in sight from inside the room";
    EXPECT_GT(seen.through_doors, 20);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, ShowcaseFarRooms,
    ::testing::Values(
        FarRoom{"bigger-inside.json",
                {"hall floor", "hall walls", "hall front left", "hall front right", "hall front lintel", "column west",
                 "column east", "far crate"}},
        FarRoom{"door-onto-ceiling.json",
                {"room floor", "room walls", "ceiling west", "ceiling east", "ceiling north", "ceiling south", "crate", "pillar"}},
        FarRoom{"small-door-giant-room.json",
                {"giant floor", "giant walls", "giant wall left", "giant wall right", "giant lintel", "giant crate", "pillar 0",
                 "pillar 1", "pillar 2", "pillar 3", "pillar 4", "pillar 5"}}),
    [](const ::testing::TestParamInfo<FarRoom>& info) {
        std::string stem = std::filesystem::path(info.param.scene).stem().string();
        std::replace(stem.begin(), stem.end(), '-', '_');
        return stem;
    });

}  // namespace
}  // namespace bolyai
