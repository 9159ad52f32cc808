// The free space of rotating regions (space/free_space.h): its clearance is a bound, checked
// against the nearest surface found triangle by triangle, and close enough to it to spare rays.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <random>

#include "scene/load.h"
#include "scene/mesh.h"
#include "space/ray_scene.h"
#include "space/sweep.h"

namespace bolyai {
namespace {

const std::filesystem::path kScenes = std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes";

double distance_to_nearest_surface(const RayScene& rays, const glm::dvec3& point) {
    double nearest = std::numeric_limits<double>::infinity();
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const TriangleMesh& mesh = *rays.surface(g).mesh;
        for (const glm::uvec3& t : mesh.triangles) {
            const Triangle triangle{glm::dvec3(mesh.positions[t.x]), glm::dvec3(mesh.positions[t.y]), glm::dvec3(mesh.positions[t.z])};
            nearest = std::min(nearest, glm::distance(point, closest_point_on_triangle(point, triangle)));
        }
    }
    return nearest;
}

class FreeSpaceOf : public ::testing::TestWithParam<const char*> {};

TEST_P(FreeSpaceOf, ClearanceBoundsTheDistanceToEverySurfaceAndComesNearIt) {
    const Scene scene = load_scene(kScenes / GetParam()).value();
    const RayScene rays(scene);
    ASSERT_TRUE(rays.turns_light());
    const Bounds rotating = rotating_region_bounds(scene);
    std::mt19937 random(24);
    std::uniform_real_distribution<double> x(rotating.min.x, rotating.max.x), y(rotating.min.y, rotating.max.y),
        z(rotating.min.z, rotating.max.z);
    const glm::dvec3 extent(rotating.max - rotating.min);
    const double cell = std::max({extent.x, extent.y, extent.z}) / (FreeSpace::kCellsAlongLongestSide - 2);
    double clear = 0, distance = 0;
    for (int i = 0; i < 2000; ++i) {
        const glm::dvec3 point(x(random), y(random), z(random));
        const double nearest = distance_to_nearest_surface(rays, point);
        const double clearance = rays.free_space().clearance(point);
        ASSERT_LE(clearance, nearest) << point.x << " " << point.y << " " << point.z;
        // Two cells and a bit of the grid's diagonal lost at most (a point and the surface
        // anywhere in their cells).
        EXPECT_GE(clearance, nearest - 3 * cell) << point.x << " " << point.y << " " << point.z;
        clear += clearance, distance += nearest;
    }
    std::printf("[ free     ] %s: mean clearance %.1f against a mean distance to the nearest surface %.1f\n", GetParam(),
                clear / 2000, distance / 2000);
}

INSTANTIATE_TEST_SUITE_P(Scenes, FreeSpaceOf,
                         ::testing::Values("thesis/7-rotating-tunnel.json", "thesis/8-rotating-tunnel-2.json",
                                           "showcase/round-the-corner.json"),
                         [](const auto& info) {
                             std::string name = std::filesystem::path(info.param).stem().string();
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

TEST(FreeSpace, NoneOutsideTheGridNorInScenesWithoutRotatingRegions) {
    const Scene tunnel = load_scene(kScenes / "thesis/3-infinite-tunnel.json").value();
    EXPECT_EQ(RayScene(tunnel).free_space().clearance({0, 0, 0}), 0);
    const Scene scene = load_scene(kScenes / "thesis/8-rotating-tunnel-2.json").value();
    const RayScene rays(scene);
    EXPECT_EQ(rays.free_space().clearance({0, 0, 5000}), 0);
    EXPECT_GT(rays.free_space().clearance({750, -50, -300}), 50);  // the tunnel's middle, 150 from floor and roof
}

}  // namespace
}  // namespace bolyai
