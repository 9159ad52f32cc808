// Camera rays and shading against hand-computed values.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <filesystem>
#include <numbers>
#include <random>

#include "image/colour.h"
#include "render/lane_math.h"
#include "render/renderer.h"
#include "render/shading.h"
#include "scene/load.h"
#include "scene/mesh.h"

namespace bolyai {
namespace {

TEST(Camera, RayThroughPixelCentresFollowsTheSpecFormula) {
    // 4x2 image, 90 degrees vertical: tan(45) = 1, aspect 2.
    glm::vec3 d = camera_ray_direction(0.5f, 0.5f, 4, 2, 1.0f);
    EXPECT_FLOAT_EQ(d.x, (2 * 0.5f / 4 - 1) * 2);
    EXPECT_FLOAT_EQ(d.y, 1 - 2 * 0.5f / 2);
    EXPECT_FLOAT_EQ(d.z, -1);
    glm::vec3 centre = camera_ray_direction(2, 1, 4, 2, 1.0f);
    EXPECT_FLOAT_EQ(centre.x, 0);
    EXPECT_FLOAT_EQ(centre.y, 0);
}

TEST(Camera, YawTurnsLeftAndPitchLooksUp) {
    glm::dvec3 forward(0, 0, -1);
    glm::dvec3 left = orientation_from_yaw_pitch(90, 0) * forward;
    EXPECT_NEAR(left.x, -1, 1e-12);
    glm::dvec3 up = orientation_from_yaw_pitch(90, 30) * forward;
    EXPECT_NEAR(up.y, 0.5, 1e-12);
    EXPECT_NEAR(up.x, -std::sqrt(3.0) / 2, 1e-12);
}

TEST(Colour, SrgbRoundTripAndKnownValues) {
    EXPECT_EQ(linear_to_srgb8(0), 0);
    EXPECT_EQ(linear_to_srgb8(1), 255);
    EXPECT_EQ(linear_to_srgb8(0.5f), 188);  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
    EXPECT_NEAR(srgb_to_linear(linear_to_srgb(0.2f)), 0.2f, 1e-6);
}

// A floor quad at y = 0 facing up, albedo 0.5, lit by the given lights.
Scene floor_scene(std::vector<Light> lights, Material material = {}) {
    Scene scene;
    scene.name = "floor";
    material.albedo = glm::vec3(0.5f);
    scene.materials.push_back(material);
    scene.objects.push_back({"floor", make_quad({-100, 0, -100}, {100, 0, 100}, 1, true, 0), 0});
    scene.lights = std::move(lights);
    scene.ambient = glm::vec3(0.1f);
    return scene;
}

Light distant(glm::vec3 direction, float intensity) {
    Light light;
    light.direction = glm::normalize(direction);
    light.intensity = intensity;
    return light;
}

Light point(glm::vec3 position, float intensity) {
    Light light;
    light.kind = Light::Kind::Point;
    light.position = position;
    light.intensity = intensity;
    return light;
}

// The light law is written once, for one point; the lanes' form applies it in vector loops, where
// the compiler could round it differently (fused multiply-adds). Both must give the same bits, and
// the closed forms: E = I / (4 pi r^2) from a point light, the direction to it, N.L.
TEST(Shading, TheLightLawOfALaneIsTheLightLawOfAPoint) {
    std::mt19937 random(25);
    std::uniform_real_distribution<float> coordinate(-500, 500), unit(-1, 1);
    const Light lights[] = {distant({0.3f, -1, 0.2f}, 2), point({12.5f, 300, -7}, 5e5f), point({0.1f, 0.2f, 0.3f}, 1)};
    for (const Light& light : lights)
        for (int packet = 0; packet < 64; ++packet) {
            alignas(64) float px[kLanes], py[kLanes], pz[kLanes];
            alignas(64) float nx[kLanes], ny[kLanes], nz[kLanes];
            for (int k = 0; k < kLanes; ++k) {
                px[k] = coordinate(random), py[k] = coordinate(random), pz[k] = coordinate(random);
                const glm::vec3 n = glm::normalize(glm::vec3(unit(random), unit(random), unit(random)) + glm::vec3(1e-3f));
                nx[k] = n.x, ny[k] = n.y, nz[k] = n.z;
            }
            LightArrivals lanes;
            light_arrivals(light, px, py, pz, nx, ny, nz, lanes);
            for (int k = 0; k < kLanes; ++k) {
                const glm::vec3 p(px[k], py[k], pz[k]);
                const LightArrival one = light_arrival(light, p);
                SCOPED_TRACE("lane " + std::to_string(k));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.tx[k]), std::bit_cast<std::uint32_t>(one.tx));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.ty[k]), std::bit_cast<std::uint32_t>(one.ty));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.tz[k]), std::bit_cast<std::uint32_t>(one.tz));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.distance[k]), std::bit_cast<std::uint32_t>(one.distance));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.falloff[k]), std::bit_cast<std::uint32_t>(one.falloff));
                EXPECT_EQ(std::bit_cast<std::uint32_t>(lanes.cosine[k]),
                          std::bit_cast<std::uint32_t>(light_cosine(one, nx[k], ny[k], nz[k])));
                // Against the closed forms, in double.
                const glm::dvec3 to_light = light.kind == Light::Kind::Distant
                                                ? -glm::dvec3(light.direction)
                                                : glm::normalize(glm::dvec3(light.position) - glm::dvec3(p));
                const double r = glm::length(glm::dvec3(light.position) - glm::dvec3(p));
                EXPECT_LT(glm::length(glm::dvec3(one.tx, one.ty, one.tz) - to_light), 1e-6);
                if (light.kind == Light::Kind::Point) {
                    EXPECT_NEAR(one.distance, r, 1e-6 * r);
                    EXPECT_NEAR(one.falloff, 1 / (4 * std::numbers::pi * r * r), 1e-6 / (4 * std::numbers::pi * r * r));
                } else {
                    EXPECT_TRUE(std::isinf(one.distance));
                    EXPECT_EQ(one.falloff, 1);
                }
                EXPECT_NEAR(lanes.cosine[k], glm::dot(glm::dvec3(nx[k], ny[k], nz[k]), to_light), 1e-6);
            }
        }
}

TEST(Shading, LambertDistantLight) {
    Scene scene = floor_scene({distant({0, -1, 0}, 1), distant({1, -1, 0}, 2)});
    Renderer renderer(scene);
    glm::vec3 c = renderer.trace({0, 10, 0}, {0, -1, 0}, 0.001f, Shading::Lambert);
    // 0.5 * (1 * cos 0 + 2 * cos 45)
    EXPECT_NEAR(c.x, 0.5f * (1 + 2 * std::sqrt(0.5f)), 1e-5);
}

TEST(Shading, PointLightFallsOffWithTheSquareOfDistance) {
    Scene scene = floor_scene({point({0, 20, 0}, 1000)});
    Renderer renderer(scene);
    glm::vec3 below = renderer.trace({0, 10, 0}, {0, -1, 0}, 0.001f, Shading::Lambert);
    EXPECT_NEAR(below.x, 0.5f * 1000 / (4 * std::numbers::pi_v<float> * 400), 1e-5);
    // At (20, 0, 0): r^2 = 800, cos = 20 / sqrt(800).
    glm::vec3 dir = glm::normalize(glm::vec3(20, -10, 0));
    glm::vec3 aside = renderer.trace({0, 10, 0}, dir, 0.001f, Shading::Lambert);
    EXPECT_NEAR(aside.x, 0.5f * 1000 / (4 * std::numbers::pi_v<float> * 800) * (20 / std::sqrt(800.0f)), 1e-5);
}

TEST(Shading, PhongAddsAmbientAndSpecularAtTheMirrorDirection) {
    Material shiny;
    shiny.ka = 0.5f;
    shiny.kd = 0.8f;
    shiny.ks = 0.25f;
    shiny.ns = 10;
    Scene scene = floor_scene({distant({1, -1, 0}, 1)}, shiny);
    Renderer renderer(scene);
    // Viewing along the mirror direction of the light: R.V = 1.
    // The light travels along (1, -1, 0); its mirror image leaves along (1, 1, 0), so the viewer
    // sits up that way and looks back along (-1, -1, 0).
    glm::vec3 view_dir = glm::normalize(glm::vec3(-1, -1, 0));
    glm::vec3 c = renderer.trace(glm::vec3(10, 10, 0), view_dir, 0.001f, Shading::Phong);
    float diffuse = 0.5f * std::sqrt(0.5f);
    EXPECT_NEAR(c.x, 0.8f * diffuse + 0.25f * 1 + 0.5f * 0.5f * 0.1f, 1e-5);
}

TEST(Shading, HighlightLobesAreThePowersOfTheirCosines) {
    // Sixteen lanes at a time over cosines from 0 to 1 and exponents from 0 to 1000, fractional
    // ones too, against double precision: within 1e-6 of the lobe's peak of 1.
    for (float exponent : {0.0f, 0.5f, 1.0f, 2.0f, 7.3f, 10.0f, 64.0f, 127.5f, 1000.0f}) {
        for (int first = 0; first <= 4096; first += kLanes) {
            alignas(64) float cosine[kLanes], exponents[kLanes], lobe[kLanes];
            for (int k = 0; k < kLanes; ++k) {
                cosine[k] = std::min(1.0f, float(first + k) / 4096.0f);
                exponents[k] = exponent;
            }
            highlight_lobes(cosine, exponents, lobe);
            for (int k = 0; k < kLanes; ++k) {
                double expected = std::pow(double(cosine[k]), double(exponent));
                ASSERT_NEAR(lobe[k], expected, 1e-6) << cosine[k] << " ^ " << exponent;
            }
        }
    }
    alignas(64) float negative[kLanes], exponents[kLanes], lobe[kLanes];
    for (int k = 0; k < kLanes; ++k) negative[k] = -float(k) / kLanes, exponents[k] = 10;
    highlight_lobes(negative, exponents, lobe);
    for (int k = 0; k < kLanes; ++k) EXPECT_EQ(lobe[k], 0.0f) << negative[k];
}

TEST(Shading, MipLevelsAreTheLog2OfFootprints) {
    // Footprints from 1e-9 texels (counted as 1e-8) to a million, against double precision.
    for (float first = 1e-9f; first < 1e6f; first *= 1.37f) {
        alignas(64) float texels[kLanes], level[kLanes];
        for (int k = 0; k < kLanes; ++k) texels[k] = first * (1 + 0.0625f * float(k));
        mip_levels(texels, level);
        for (int k = 0; k < kLanes; ++k)
            ASSERT_NEAR(level[k], std::log2(std::max(double(texels[k]), double(1e-8f))), 1e-6) << texels[k];
    }
}

TEST(Shading, ShadowRaysAreBlockedBySolidsOnly) {
    Scene scene = floor_scene({distant({0, -1, 0}, 1)});
    scene.objects.push_back({"roof", make_box({-1, 5, -1}, {1, 6, 1}, {}, Facing::Outward, 0), 0});
    Renderer renderer(scene);
    glm::vec3 shadowed = renderer.trace({0, 1, 0}, {0, -1, 0}, 0.001f, Shading::Phong);
    EXPECT_NEAR(shadowed.x, 0.5f * 0.1f, 1e-6);  // ambient only
    glm::vec3 lit = renderer.trace({3, 1, 0}, {0, -1, 0}, 0.001f, Shading::Phong);
    EXPECT_NEAR(lit.x, 0.5f + 0.05f, 1e-5);

    // A portal surface in the same place casts no shadow.
    Scene with_portal = floor_scene({distant({0, -1, 0}, 1)});
    with_portal.portals.push_back({"p", make_quad({-1, 5, -1}, {1, 5, 1}, 1, true, 0), {}, -1});
    Renderer portal_renderer(with_portal);
    glm::vec3 under_portal = portal_renderer.trace({0, 1, 0}, {0, -1, 0}, 0.001f, Shading::Phong);
    EXPECT_NEAR(under_portal.x, 0.55f, 1e-5);
}

TEST(Shading, MissShowsTheSky) {
    Scene scene = floor_scene({});
    scene.sky.colour = glm::vec3(0.25f, 0.5f, 0.75f);
    Renderer renderer(scene);
    glm::vec3 c = renderer.trace({0, 10, 0}, {0, 1, 0}, 0.001f, Shading::Phong);
    EXPECT_FLOAT_EQ(c.z, 0.75f);
}

// 10 above the floor, looking (almost) straight down at it.
Camera looking_down_at_the_floor() {
    Camera camera;
    camera.position = {0, 10, 0};
    camera.orientation = orientation_from_yaw_pitch(0, -89);
    return camera;
}

TEST(Render, ImageOfALitFloorMatchesTheClosedForm) {
    Scene scene = floor_scene({distant({0, -1, 0}, 1)});
    Renderer renderer(scene);
    Camera camera = looking_down_at_the_floor();
    RenderSettings settings;
    settings.width = 40;
    settings.height = 30;
    settings.shading = Shading::Lambert;
    Image8 image = renderer.render(camera, settings);
    ASSERT_EQ(image.width, 40);
    EXPECT_EQ(image.at(20, 15)[0], linear_to_srgb8(0.5f));
    EXPECT_EQ(image.at(0, 0)[1], linear_to_srgb8(0.5f));
}

TEST(Render, AnAvatarInAPacketIsShadedAsASingleRaySeesIt) {
    // A red sphere between the camera and the floor, lit from above: the packet kernel shades its
    // pixels with the floor's, the single-ray path one at a time, by the same law.
    Scene scene = floor_scene({distant({0.3f, -1, 0.2f}, 1)});
    Renderer renderer(scene);
    Camera camera = looking_down_at_the_floor();
    const Avatar avatar{{0, 6, 0}, 1.5f, {0.9f, 0.1f, 0.1f}};
    RenderSettings settings;
    settings.width = 41;  // odd: the middle pixel's centre is the camera's forward direction
    settings.height = 31;
    settings.shading = Shading::Phong;
    Image8 image = renderer.render(camera, settings, std::span(&avatar, 1));
    glm::vec3 forward = glm::mat3_cast(glm::quat(camera.orientation)) * glm::vec3(0, 0, -1);
    glm::vec3 single = renderer.trace(glm::vec3(camera.position), forward, 0.01f, Shading::Phong, -1, -1, std::span(&avatar, 1));
    const std::uint8_t* middle = image.at(20, 15);
    EXPECT_EQ(middle[0], linear_to_srgb8(single.x));
    EXPECT_EQ(middle[1], linear_to_srgb8(single.y));
    EXPECT_EQ(middle[2], linear_to_srgb8(single.z));
    EXPECT_GT(middle[0], 2 * middle[1]);  // red: the avatar, not the grey floor
    const std::uint8_t* corner = image.at(0, 0);
    EXPECT_EQ(corner[0], corner[1]);  // grey: the floor beside it
}

TEST(Render, PacketsThatMeetOneTriangleShadeAsTheirRaysOneByOne) {
    // A textured, shiny floor under a point light, seen from above (its front) and from below (its
    // back): whole packets on one triangle are filled in vector loops, single rays one by one;
    // each pixel must come out as the single ray through its centre sees it.
    Material shiny;
    shiny.ka = 0.5f, shiny.kd = 0.8f, shiny.ks = 0.3f, shiny.ns = 12;
    shiny.texture = 0;
    Scene scene = floor_scene({point({3, 12, -4}, 4000)}, shiny);
    Image8 checks(8, 8, 3);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
            for (int c = 0; c < 3; ++c) checks.at(x, y)[c] = std::uint8_t((x + y) % 2 ? 220 : 40 + 30 * c);
    scene.textures.push_back({"checks", checks});
    scene.objects[0].mesh = make_quad({-100, 0, -100}, {100, 0, 100}, 1, true, 16);  // checks 2 wide
    Renderer renderer(scene);
    RenderSettings settings;
    settings.width = 32;
    settings.height = 24;
    settings.shading = Shading::Phong;
    for (double height : {6.0, -6.0}) {
        Camera camera;
        camera.position = {0, height, 8};
        camera.orientation = orientation_from_yaw_pitch(10, height > 0 ? -40 : 40);
        Image8 image = renderer.render(camera, settings);
        const glm::mat3 to_world = glm::mat3_cast(glm::quat(camera.orientation));
        const float tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
        const float footprint = 2 * tan_half_fov / float(settings.height);
        for (int y = 0; y < settings.height; ++y)
            for (int x = 0; x < settings.width; ++x) {
                glm::vec3 direction = glm::normalize(to_world * camera_ray_direction(x + 0.5f, y + 0.5f, settings.width,
                                                                                     settings.height, tan_half_fov));
                glm::vec3 single = renderer.trace(glm::vec3(camera.position), direction, footprint, Shading::Phong);
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(image.at(x, y)[c], linear_to_srgb8(single[c]), 1) << height << ": " << x << "," << y;
            }
    }
}

TEST(Render, PortalViewsAmongAvatarsShadeAsTheirRaysOneByOne) {
    // Through the thesis' portals (a cube that moves what enters it 550 units on; a tunnel whose
    // views run out of crossings), with avatars before the portal and beyond it: the packets'
    // paths must end where each pixel's ray, traced alone, ends.
    struct View {
        const char* scene;
        glm::dvec3 eye;
        std::vector<Avatar> avatars;
    };
    const Avatar red{{-190, 0, 520}, 20, {0.9f, 0.1f, 0.1f}}, green{{-130, -20, -420}, 30, {0.1f, 0.9f, 0.1f}},
        blue{{0, -60, 200}, 120, {0.1f, 0.1f, 0.9f}};  // behind the eye: seen through the far portal only
    const View views[] = {{"thesis/1-3d-portal.json", {-150, 0, 700}, {red, green}}, {"thesis/3-infinite-tunnel.json", {0, 0, 0}, {blue}}};
    for (const View& view : views) {
        SCOPED_TRACE(view.scene);
        auto loaded = load_scene(std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes" / view.scene);
        ASSERT_TRUE(loaded.ok()) << loaded.error();
        const Scene& scene = loaded.value();
        Renderer renderer(scene);
        Camera camera;
        camera.position = view.eye - scene.anchor;
        camera.fov_deg = scene.fov_deg;
        std::vector<Avatar> avatars = view.avatars;
        for (Avatar& avatar : avatars) avatar.centre -= glm::vec3(scene.anchor);
        RenderSettings settings;
        settings.width = 80;
        settings.height = 60;
        settings.shading = Shading::Phong;
        const Image8 image = renderer.render(camera, settings, avatars), without = renderer.render(camera, settings);
        const glm::mat3 to_world = glm::mat3_cast(glm::quat(camera.orientation));
        const float tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
        const float footprint = 2 * tan_half_fov / float(settings.height);
        int differing = 0, on_avatars = 0;
        for (int y = 0; y < settings.height; ++y)
            for (int x = 0; x < settings.width; ++x) {
                glm::vec3 direction = glm::normalize(to_world * camera_ray_direction(x + 0.5f, y + 0.5f, settings.width,
                                                                                     settings.height, tan_half_fov));
                glm::vec3 single = renderer.trace(glm::vec3(camera.position), direction, footprint, Shading::Phong, -1, -1, avatars);
                bool same = true, changed = false;
                for (int c = 0; c < 3; ++c) {
                    same = same && std::abs(int(image.at(x, y)[c]) - int(linear_to_srgb8(single[c]))) <= 1;
                    changed = changed || image.at(x, y)[c] != without.at(x, y)[c];
                }
                differing += !same;
                on_avatars += changed;
            }
        // Embree's one-ray and packet kernels may round a hit on an edge either way.
        EXPECT_LE(differing, settings.width * settings.height / 200);
        EXPECT_GT(on_avatars, 20);
    }
}

TEST(Render, AnAbandonedAccumulationStopsAndSaysSo) {
    Scene scene = floor_scene({distant({0, -1, 0}, 1)});
    Renderer renderer(scene);
    Camera camera = looking_down_at_the_floor();
    RenderSettings settings;
    settings.width = 64;
    settings.height = 48;
    std::vector<glm::vec3> sums;
    std::atomic<bool> abandon{false};
    EXPECT_TRUE(renderer.accumulate(camera, settings, {}, 0, 1, sums, &abandon));
    EXPECT_GT(sums[0].x, 0);
    abandon = true;
    std::vector<glm::vec3> untouched;
    EXPECT_FALSE(renderer.accumulate(camera, settings, {}, 1, 1, untouched, &abandon));
    EXPECT_EQ(untouched[0], glm::vec3(0));  // no tile was traced
}

TEST(Render, RenderIntoWritesWhatResolvingTheSumsGivesOverStaleSums) {
    Scene scene = floor_scene({distant({0.3f, -1, 0.2f}, 1)});
    Renderer renderer(scene);
    Camera camera = looking_down_at_the_floor();
    for (double scale : {1.0, 0.5}) {
        RenderSettings settings;
        settings.width = 64;
        settings.height = 48;
        settings.resolution_scale = scale;
        std::vector<glm::vec3> sums;
        ASSERT_TRUE(renderer.accumulate(camera, settings, {}, 0, 3, sums));
        Image8 resolved = resolve(sums, 3, settings);
        // Sums of another picture, of the right size: sample 0 writes over them.
        std::vector<glm::vec3> stale(sums.size(), glm::vec3(7));
        Image8 image;
        ASSERT_TRUE(renderer.render_into(camera, settings, {}, 0, 3, stale, image));
        EXPECT_EQ(image.width, 64);
        EXPECT_EQ(image.height, 48);
        EXPECT_EQ(image.pixels, resolved.pixels) << "scale " << scale;
        // Refinement goes on from where the sums are.
        ASSERT_TRUE(renderer.accumulate(camera, settings, {}, 3, 2, sums));
        ASSERT_TRUE(renderer.render_into(camera, settings, {}, 3, 2, stale, image));
        EXPECT_EQ(image.pixels, resolve(sums, 5, settings).pixels) << "scale " << scale;
    }
}

}  // namespace
}  // namespace bolyai
