// Interpolated shading normals (render/shading_normals.h): a tessellated sphere with vertex
// normals shades as the sphere itself, against the closed form of Lambert's law, where the same
// mesh shaded by its faces' normals shows its facets.
#include "render/shading_normals.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "image/colour.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "uv_sphere.h"

namespace bolyai {
namespace {

namespace fs = std::filesystem;

constexpr double kRadius = 100;
const glm::dvec3 kCentre(0, 0, -250);

class SphereScene {
public:
    explicit SphereScene(double crease_deg)
        : folder_(fs::temp_directory_path() / ("bolyai-normals-" + std::to_string(std::random_device{}()))) {
        fs::create_directories(folder_);
        std::ofstream(folder_ / "sphere.obj") << uv_sphere_obj(32, 64);
        std::ostringstream scene;
        scene << R"({"format": "bolyai-scene/1", "name": "sphere", "ambient": [0, 0, 0], "sky": {"colour": [0, 0, 0]},
          "materials": {"white": {"albedo": [1, 1, 1]}},
          "objects": [{"material": "white", "mesh": {"obj": "sphere.obj", "crease_deg": )"
              << crease_deg << R"(, "transform": {"scale": )" << kRadius << R"(, "translation": [0, 0, -250]}}}],
          "lights": [{"type": "distant", "direction": [0.3, -0.4, -1], "intensity": 1}]})";
        std::ofstream(folder_ / "scene.json") << scene.str();
    }
    ~SphereScene() { fs::remove_all(folder_); }
    fs::path file() const { return folder_ / "scene.json"; }

private:
    fs::path folder_;
};

// Mean and largest difference, in linear light, between the rendered sphere and Lambert's law
// on the true sphere, over pixels whose rays meet the sphere away from its outline.
struct ShadingError {
    double mean = 0, largest = 0;
};

ShadingError lambert_error(double crease_deg, bool* has_normals = nullptr) {
    SphereScene files(crease_deg);
    auto scene = load_scene(files.file());
    EXPECT_TRUE(scene) << scene.error();
    if (has_normals) *has_normals = !scene->objects[0].mesh.normals.empty();
    Renderer renderer(scene.value());
    RenderSettings settings;
    settings.width = 320, settings.height = 240, settings.shading = Shading::Lambert;
    Camera camera;
    const Image8 image = renderer.render(camera, settings);
    const glm::dvec3 light = -glm::normalize(glm::dvec3(0.3, -0.4, -1));
    const double tan_half = std::tan(glm::radians(camera.fov_deg) / 2);
    ShadingError error;
    int counted = 0;
    for (int y = 0; y < settings.height; ++y)
        for (int x = 0; x < settings.width; ++x) {
            const glm::dvec3 d = glm::normalize(glm::dvec3((2 * (x + 0.5) / settings.width - 1) * settings.width / settings.height * tan_half,
                                                           (1 - 2 * (y + 0.5) / settings.height) * tan_half, -1));
            // |t d - c| = r: t^2 - 2 t (d.c) + |c|^2 - r^2 = 0.
            const double b = glm::dot(d, kCentre), disc = b * b - glm::dot(kCentre, kCentre) + kRadius * kRadius;
            if (disc <= 0) continue;
            const glm::dvec3 normal = (d * (b - std::sqrt(disc)) - kCentre) / kRadius;
            if (glm::dot(normal, -d) < 0.5) continue;  // near the outline the mesh's chords show
            const double expected = std::max(0.0, glm::dot(normal, light));
            const double got = srgb_to_linear(image.at(x, y)[0] / 255.0f);
            error.mean += std::abs(got - expected), error.largest = std::max(error.largest, std::abs(got - expected));
            ++counted;
        }
    EXPECT_GT(counted, 5000);
    error.mean /= counted;
    std::printf("crease %g: %d pixels, mean error %.4f, largest %.4f\n", crease_deg, counted, error.mean, error.largest);
    return error;
}

TEST(ShadingNormals, ASmoothSphereShadesAsTheSphere) {
    bool smooth_has_normals = false, flat_has_normals = true;
    const ShadingError smooth = lambert_error(60, &smooth_has_normals), flat = lambert_error(0, &flat_has_normals);
    ASSERT_TRUE(smooth_has_normals);
    ASSERT_FALSE(flat_has_normals);
    // Measured: smooth 0.0020 mean, 0.0057 at most (8-bit output and the chords' positions);
    // flat 0.0124 mean, 0.060 at most, its facets' steps.
    EXPECT_LT(smooth.mean, 0.004);
    EXPECT_LT(smooth.largest, 0.012);
    EXPECT_GT(flat.mean, 2 * smooth.mean);
    EXPECT_GT(flat.largest, 0.03);
}

TEST(ShadingNormals, TurnToTheSideTheViewerSees) {
    const glm::vec3 normals[3] = {{0, 0, 1}, {0, 0.6f, 0.8f}, {0.6f, 0, 0.8f}};
    const glm::uvec3 triangle(0, 1, 2);
    const glm::vec3 front = interpolated_normal(normals, triangle, 0, 0, {0, 0, 1});
    EXPECT_EQ(front, glm::vec3(0, 0, 1));
    // Seen from behind, the geometric normal is turned: the shading normal turns with it.
    const glm::vec3 back = interpolated_normal(normals, triangle, 0.5f, 0, {0, 0, -1});
    EXPECT_NEAR(back.z, -glm::normalize(glm::vec3(0, 0.3f, 0.9f)).z, 1e-6);
    // The sixteen-lane form agrees with the one-point form.
    alignas(64) float u[kLanes], v[kLanes], nx[kLanes], ny[kLanes], nz[kLanes];
    for (int k = 0; k < kLanes; ++k) u[k] = 0.05f * k, v[k] = 0.3f, nx[k] = 0, ny[k] = 0, nz[k] = k % 2 ? 1.0f : -1.0f;
    interpolate_normals(normals, triangle, u, v, nx, ny, nz);
    for (int k = 0; k < kLanes; ++k) {
        const glm::vec3 one = interpolated_normal(normals, triangle, u[k], v[k], {0, 0, k % 2 ? 1.0f : -1.0f});
        EXPECT_NEAR(nx[k], one.x, 1e-6);
        EXPECT_NEAR(ny[k], one.y, 1e-6);
        EXPECT_NEAR(nz[k], one.z, 1e-6);
    }
}

}  // namespace
}  // namespace bolyai
