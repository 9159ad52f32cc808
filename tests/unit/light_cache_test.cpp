// The light visibility cache against the shadow it must reproduce: a floor, a square roof above
// it and a light straight above, so the shadow is the roof's square on the floor.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <utility>

#include "image/compare.h"
#include "image/image.h"

#include "render/light_cache.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "scene/mesh.h"

namespace bolyai {
namespace {

// One view, looking down by the pitch, drawn with the light cache and with a shadow ray for every
// lit point.
std::pair<Image8, Image8> cached_and_exact(const Renderer& renderer, const glm::vec3& eye, double pitch_deg, int width,
                                           int height) {
    Camera camera;
    camera.position = eye;
    camera.orientation = orientation_from_yaw_pitch(0, pitch_deg);
    RenderSettings cached;
    cached.width = width, cached.height = height;
    RenderSettings exact = cached;
    exact.cached_shadows = false;
    return {renderer.render(camera, cached), renderer.render(camera, exact)};
}

Scene roofed_floor(int light_count) {
    Scene scene;
    scene.name = "roofed floor";
    Material grey;
    grey.albedo = glm::vec3(0.5f);
    scene.materials.push_back(grey);
    scene.objects.push_back({"floor", make_quad({-100, 0, -100}, {100, 0, 100}, 1, true, 0), 0});
    scene.objects.push_back({"roof", make_box({-10, 50, -10}, {10, 51, 10}, {}, Facing::Outward, 0), 0});
    for (int l = 0; l < light_count; ++l) {
        Light light;  // straight down: the roof's shadow is x, z in [-10, 10]
        light.direction = {0, -1, 0};
        light.intensity = 1.0f / float(light_count);
        scene.lights.push_back(light);
    }
    scene.ambient = glm::vec3(0.1f);
    return scene;
}

// The barycentrics of a floor point on whichever of its two triangles holds it.
struct FloorPoint {
    unsigned primitive;
    float u, v;
};

FloorPoint floor_point(const Scene& scene, glm::vec2 xz) {
    const TriangleMesh& mesh = scene.objects[0].mesh;
    for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
        glm::vec3 a = mesh.positions[mesh.triangles[t].x], b = mesh.positions[mesh.triangles[t].y],
                  c = mesh.positions[mesh.triangles[t].z];
        glm::vec2 e1(b.x - a.x, b.z - a.z), e2(c.x - a.x, c.z - a.z), p(xz.x - a.x, xz.y - a.z);
        float det = e1.x * e2.y - e1.y * e2.x;
        float u = (p.x * e2.y - p.y * e2.x) / det, v = (e1.x * p.y - e1.y * p.x) / det;
        if (u >= 0 && v >= 0 && u + v <= 1) return {t, u, v};
    }
    ADD_FAILURE() << "no floor triangle holds " << xz.x << ", " << xz.y;
    return {0, 0, 0};
}

TEST(LightCache, AgreesWithTheShadowOfTheRoofAndDefersAtItsEdge) {
    Scene scene = roofed_floor(1);
    RayScene rays(scene);
    LightVisibilityCache cache(scene, rays);
    ASSERT_GT(cache.cell_size(), 0);
    const unsigned floor = 0;  // the first geometry added
    auto at = [&](float x, float z, bool back = false) {
        FloorPoint p = floor_point(scene, {x, z});
        return cache.at(floor, p.primitive, p.u, p.v, back);
    };
    const float margin = 2 * cache.cell_size();  // a cell's corners lie within this of the point
    for (float x : {-90.0f, -10 - margin, 10 + margin, 60.0f}) {
        EXPECT_EQ(at(x, 0).visible, 1) << x;
        EXPECT_EQ(at(x, 0).uncertain, 0) << x;
    }
    for (float x : {-10 + margin, 0.0f, 10 - margin}) {
        EXPECT_EQ(at(x, 0).visible, 0) << x;
        EXPECT_EQ(at(x, 0).uncertain, 0) << x;
    }
    // Somewhere along a line across the edge at x = 10 a cell straddles it and is uncertain.
    bool deferred = false;
    for (float x = 10 - margin; x <= 10 + margin; x += cache.cell_size() / 8) deferred = deferred || at(x, 3).uncertain;
    EXPECT_TRUE(deferred);
    // Seen from below, the floor faces away from the light.
    EXPECT_EQ(at(60, 0, true).visible, 0);
    EXPECT_EQ(at(60, 0, true).uncertain, 0);
}

// Scene 3's tunnel sees both its lights from inside and neither from outside, everywhere: each of
// its triangles is known without a lookup, though half of each one's grid lies off it (outside
// the tunnel), and its corners on the edges lie on the next wall too. The roofed floor, half in
// shadow, is not.
TEST(LightCache, TrianglesItSaysTheSameOfThroughoutNeedNoLookups) {
    auto loaded = load_scene(std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes" / "thesis" / "3-infinite-tunnel.json");
    ASSERT_TRUE(loaded.ok()) << loaded.error();
    const Scene& tunnel = loaded.value();
    RayScene rays(tunnel);
    LightVisibilityCache cache(tunnel, rays);
    int triangles = 0;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        if (rays.surface(g).kind != SurfaceKind::Object) continue;
        for (unsigned t = 0; t < rays.surface(g).mesh->triangles.size(); ++t, ++triangles) {
            SCOPED_TRACE(t);
            LightVisibilityCache::Visibility sides[2];
            ASSERT_TRUE(cache.uniform(g, t, sides));
            EXPECT_EQ(sides[0].visible, 3);  // the walls face inwards
            EXPECT_EQ(sides[1].visible, 0);
            EXPECT_EQ(sides[0].uncertain | sides[1].uncertain, 0);
            for (float u : {0.0f, 0.3f, 0.999f})
                for (float v : {0.0f, 0.3f, 1 - u}) {
                    EXPECT_EQ(cache.at(g, t, u, v, false).visible, 3) << u << ", " << v;
                    EXPECT_EQ(cache.at(g, t, u, v, false).uncertain, 0) << u << ", " << v;
                    EXPECT_EQ(cache.at(g, t, u, v, true).visible, 0) << u << ", " << v;
                }
        }
    }
    EXPECT_EQ(triangles, 8);

    Scene roofed = roofed_floor(1);
    RayScene roofed_rays(roofed);
    LightVisibilityCache roofed_cache(roofed, roofed_rays);
    LightVisibilityCache::Visibility sides[2];
    EXPECT_FALSE(roofed_cache.uniform(0, 0, sides));
    EXPECT_FALSE(roofed_cache.uniform(0, 1, sides));
    EXPECT_TRUE(roofed_cache.uniform(1, 0, sides));  // a face of the roof, lit or not throughout
}

TEST(LightCache, LightsBeyondTheCacheAreTracedAndAllAgreeWithExactShadows) {
    for (int lights : {1, 8, 9}) {
        SCOPED_TRACE(lights);
        Scene scene = roofed_floor(lights);
        Renderer renderer(scene);
        const auto [cached, exact] = cached_and_exact(renderer, {0, 40, 30}, -60, 160, 120);
        EXPECT_EQ(cached.pixels, exact.pixels);
        // The shadow is there: the point below the roof's centre is ambient only, one beside it lit.
        glm::vec3 below = renderer.trace({0, 1, 0}, {0, -1, 0}, 0.001f, Shading::Phong);
        glm::vec3 beside = renderer.trace({30, 1, 0}, {0, -1, 0}, 0.001f, Shading::Phong);
        EXPECT_NEAR(below.x, 0.5f * 0.1f, 1e-6);
        EXPECT_NEAR(beside.x, 0.5f + 0.05f, 1e-5);
    }
}

// A UV sphere as modellers make one, its vertices shared by the triangles around them (the
// poles' rings one point each, so no triangle there has zero area).
TriangleMesh uv_sphere(const glm::vec3& centre, float radius, int slices, int stacks) {
    TriangleMesh mesh;
    mesh.positions.push_back(centre + glm::vec3(0, radius, 0));
    for (int ring = 1; ring < stacks; ++ring)
        for (int slice = 0; slice < slices; ++slice) {
            const float polar = float(M_PI) * float(ring) / float(stacks), azimuth = 2 * float(M_PI) * float(slice) / float(slices);
            mesh.positions.push_back(centre + radius * glm::vec3(std::sin(polar) * std::cos(azimuth), std::cos(polar),
                                                                 std::sin(polar) * std::sin(azimuth)));
        }
    mesh.positions.push_back(centre - glm::vec3(0, radius, 0));
    const auto at = [&](int ring, int slice) { return unsigned(1 + (ring - 1) * slices + (slice % slices)); };
    const unsigned south = unsigned(mesh.positions.size() - 1);
    for (int slice = 0; slice < slices; ++slice) {
        // Counter-clockwise seen from outside.
        mesh.triangles.emplace_back(0, at(1, slice), at(1, slice + 1));
        mesh.triangles.emplace_back(south, at(stacks - 1, slice + 1), at(stacks - 1, slice));
        for (int ring = 1; ring + 1 < stacks; ++ring) {
            mesh.triangles.emplace_back(at(ring, slice), at(ring + 1, slice + 1), at(ring, slice + 1));
            mesh.triangles.emplace_back(at(ring, slice), at(ring + 1, slice), at(ring + 1, slice + 1));
        }
    }
    return mesh;
}

// A fine sphere on a wide floor: the floor makes the cells wider than the sphere's triangles,
// which share their vertices' samples rather than sample corners of their own, and the pictures
// agree with exact shadows all the same (the sphere's shadow on the floor, its own dark side).
TEST(LightCache, SmallTrianglesShareTheirVerticesSamplesAndAgreeWithExactShadows) {
    Scene scene;
    scene.name = "sphere on a floor";
    Material grey;
    grey.albedo = glm::vec3(0.6f);
    grey.ks = 0.3f;
    scene.materials.push_back(grey);
    scene.objects.push_back({"floor", make_quad({-1000, 0, -1000}, {1000, 0, 1000}, 1, true, 0), 0});
    scene.objects.push_back({"sphere", uv_sphere({0, 14, 0}, 10, 96, 48), 0});
    for (const glm::vec3 position : {glm::vec3(-40, 60, 20), glm::vec3(50, 45, -10)}) {
        Light light;
        light.kind = Light::Kind::Point;
        light.position = position;
        light.intensity = 4e4f;
        scene.lights.push_back(light);
    }
    scene.ambient = glm::vec3(0.1f);
    const std::size_t sphere_triangles = scene.objects[1].mesh.triangles.size();

    RayScene rays(scene);
    LightVisibilityCache cache(scene, rays);
    ASSERT_GT(cache.cell_size(), 3 * 0.7f);  // the sphere's edges are 0.65 long at most
    // Four corners in memory for each of the sphere's triangles; half a sample traced.
    EXPECT_GE(cache.corner_count() - cache.sample_count(), 3 * sphere_triangles);

    Renderer renderer(scene);
    const auto [cached, exact] = cached_and_exact(renderer, {0, 26, 32}, -25, 200, 150);
    auto difference = compare_images(cached, exact);
    ASSERT_TRUE(difference.ok()) << difference.error();
    EXPECT_GE(difference->psnr_db, 45);
    EXPECT_LE(difference->bad_pixel_fraction, 0.001);
}

// Embree picks its widest kernels at run time; narrower ones check packet lanes the valid mask
// leaves out (they once aborted on ours). Each scene with every kind of ray, on each kernel set,
// must draw the image the default kernels draw.
TEST(EmbreeKernels, NarrowerKernelsDrawTheSameImages) {
    const std::filesystem::path source = BOLYAI_SOURCE_DIR;
    auto dir = std::filesystem::temp_directory_path() / ("bolyai-kernels-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    for (const char* scene : {"thesis/3-infinite-tunnel", "thesis/4-compressed-tunnel", "showcase/bigger-inside"}) {
        SCOPED_TRACE(scene);
        auto render = [&](const std::string& config, const std::string& name) {
            std::string out = (dir / (name + ".png")).string();
            std::string command = (config.empty() ? "" : "BOLYAI_EMBREE_CONFIG=" + config + " ") + BOLYAI_BINARY +
                                  " render " + (source / "scenes" / (std::string(scene) + ".json")).string() +
                                  " --size 83x61 --spp 2 --out " + out + " >/dev/null 2>&1";
            EXPECT_EQ(std::system(command.c_str()), 0) << command;
            return read_image(out);
        };
        auto widest = render("", "default");
        ASSERT_TRUE(widest.ok()) << widest.error();
        for (const char* isa : {"avx2", "sse4.2"}) {
            auto narrower = render(std::string("max_isa=") + isa, isa);
            ASSERT_TRUE(narrower.ok()) << isa << ": " << narrower.error();
            auto difference = compare_images(*narrower, *widest);
            ASSERT_TRUE(difference.ok());
            EXPECT_LE(difference->bad_pixel_fraction, 0.002) << isa;  // an edge pixel may fall either way
        }
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bolyai
