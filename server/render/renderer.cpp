#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

#include "render/colour.h"
#include "render/ray_offset.h"
#include "space/ray_path.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

constexpr int kTileSize = 16;

float triangle_texel_density(const TriangleMesh& mesh, std::size_t t, const MipTexture& texture) {
    const auto& tri = mesh.triangles[t];
    glm::vec3 e1 = mesh.positions[tri.y] - mesh.positions[tri.x], e2 = mesh.positions[tri.z] - mesh.positions[tri.x];
    glm::vec2 t1 = mesh.uvs[tri.y] - mesh.uvs[tri.x], t2 = mesh.uvs[tri.z] - mesh.uvs[tri.x];
    float world_area = glm::length(glm::cross(e1, e2));
    float texel_area = std::abs(t1.x * t2.y - t1.y * t2.x) * float(texture.width()) * float(texture.height());
    return world_area > 0 ? std::sqrt(texel_area / world_area) : 0;
}

// A small, fast hash for per-pixel sample jitter: deterministic, so renders are repeatable.
float hash_to_unit(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return float(x >> 8) * (1.0f / 16777216.0f);
}

// Where in pixel (x, y) sample s looks: the centre first, then Roberts' R2 sequence shifted by a
// per-pixel hash, which spreads any number of samples evenly, so progressive refinement can add
// samples a few at a time.
glm::vec2 sample_position(int x, int y, int s) {
    if (s == 0) return {0.5f, 0.5f};
    constexpr float kA1 = 0.7548776662466927f, kA2 = 0.5698402909980532f;  // 1/g, 1/g^2 for g^3 = g + 1
    std::uint32_t key = std::uint32_t(y) * 65521u + std::uint32_t(x);
    float u = 0.5f + kA1 * float(s) + hash_to_unit(key * 2u), v = 0.5f + kA2 * float(s) + hash_to_unit(key * 2u + 1u);
    return {u - std::floor(u), v - std::floor(v)};
}

}  // namespace

Renderer::Renderer(const Scene& scene) : scene_(scene), rays_(scene), sky_(scene.sky) {
    textures_.reserve(scene.textures.size());
    for (const auto& texture : scene.textures) textures_.emplace_back(texture.image);
    texel_density_.resize(scene.objects.size());
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const SceneObject& object = scene.objects[o];
        int texture = scene.materials[object.material].texture;
        if (texture < 0 || object.mesh.uvs.empty()) continue;
        for (std::size_t t = 0; t < object.mesh.triangles.size(); ++t)
            texel_density_[o].push_back(triangle_texel_density(object.mesh, t, textures_[texture]));
    }
}

bool Renderer::light_visible(const glm::vec3& from, const glm::vec3& normal, const glm::vec3& to_light,
                             float distance) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    glm::vec3 origin = offset_ray_origin(from, normal);
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = to_light.x, ray.dir_y = to_light.y, ray.dir_z = to_light.z;
    ray.tnear = 0;
    ray.tfar = distance;
    ray.mask = kSolidMask;  // portal and region surfaces cast no shadows
    rtcOccluded1(rays_.handle(), &context, &ray);
    return ray.tfar >= 0;  // Embree sets tfar to -inf when occluded
}

glm::vec3 Renderer::shade(const Hit& hit, const glm::vec3& direction, float footprint, Shading shading) const {
    const Material& m = *hit.material;
    glm::vec3 albedo = m.albedo;
    if (m.texture >= 0) {
        // Isotropic footprint: the pixel's width at this distance, widened by the geometric
        // mean of the stretch a slanted view causes along one axis.
        float cosine = std::max(std::abs(glm::dot(hit.normal, direction)), 1e-3f);
        float texels = footprint * hit.distance * hit.texel_density / std::sqrt(cosine);
        albedo = textures_[m.texture].sample(hit.uv, std::log2(std::max(texels, 1e-8f)));
    }
    glm::vec3 diffuse(0), specular(0);
    glm::vec3 view = -direction;
    for (const Light& light : scene_.lights) {
        glm::vec3 to_light, irradiance;
        float distance;
        if (light.kind == Light::Kind::Distant) {
            to_light = -light.direction;
            distance = std::numeric_limits<float>::infinity();
            irradiance = light.intensity * light.colour;
        } else {
            glm::vec3 offset = light.position - hit.position;
            distance = glm::length(offset);
            to_light = offset / distance;
            irradiance = light.intensity * light.colour / (4 * std::numbers::pi_v<float> * distance * distance);
        }
        float cosine = glm::dot(hit.normal, to_light);
        if (cosine <= 0 || !light_visible(hit.position, hit.normal, to_light, distance)) continue;
        diffuse += irradiance * cosine;
        if (shading == Shading::Phong && m.ks > 0) {
            glm::vec3 reflected = 2 * cosine * hit.normal - to_light;
            specular += irradiance * std::pow(std::max(0.0f, glm::dot(reflected, view)), m.ns);
        }
    }
    if (shading == Shading::Lambert) return albedo * diffuse;
    return m.kd * albedo * diffuse + m.ks * specular + m.ka * albedo * scene_.ambient;
}

glm::vec3 Renderer::trace(const glm::vec3& origin, const glm::vec3& direction, float footprint, Shading shading,
                          int warped_region, int max_portal_depth, std::span<const Avatar> avatars) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    int depth = max_portal_depth < 0 ? scene_.max_portal_depth : max_portal_depth;
    PathEnd end = trace_light_path(scene_, rays_, {origin, direction, warped_region, 1.0f}, depth, context, avatars);
    if (end.kind == PathEnd::Kind::Sky) return sky_.lookup(end.direction);
    if (end.kind == PathEnd::Kind::Exhausted) return scene_.exhausted_colour;
    if (end.kind == PathEnd::Kind::Avatar) {
        // A shaded sphere in the viewer's colour, lit by the lights where it stands.
        static const Material kAvatarSkin{"avatar", glm::vec3(1), -1, 1, 0.9f, 0.4f, 30};
        Material skin = kAvatarSkin;
        skin.albedo = avatars[end.avatar].colour;
        Hit hit{end.position, end.normal, glm::vec2(0), end.apparent_distance * end.scale, &skin, 0};
        return shade(hit, end.direction, footprint, shading);
    }

    const Surface& surface = rays_.surface(end.geometry);
    const SceneObject& object = scene_.objects[surface.index];
    Hit hit;
    hit.distance = end.apparent_distance * end.scale;
    hit.position = end.position;
    hit.normal = surface.normals[end.primitive];
    if (glm::dot(hit.normal, end.direction) > 0) hit.normal = -hit.normal;  // surfaces are two-sided
    hit.material = &scene_.materials[object.material];
    hit.uv = glm::vec2(0);
    hit.texel_density = 0;
    if (!object.mesh.uvs.empty()) {
        const auto& tri = object.mesh.triangles[end.primitive];
        hit.uv = (1 - end.u - end.v) * object.mesh.uvs[tri.x] + end.u * object.mesh.uvs[tri.y] + end.v * object.mesh.uvs[tri.z];
        if (!texel_density_[surface.index].empty()) hit.texel_density = texel_density_[surface.index][end.primitive];
    }
    return shade(hit, end.direction, footprint, shading);
}

void Renderer::accumulate(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                          int first_sample, int samples, std::vector<glm::vec3>& sums) const {
    const int width = settings.width, height = settings.height;
    const float tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
    const float footprint = 2 * tan_half_fov / float(height);
    const glm::mat3 to_world = glm::mat3_cast(glm::quat(camera.orientation));
    const glm::vec3 origin(camera.position);
    // A viewer whose eye is inside a warped region sends its primary rays already warped.
    const int eye_region = warped_region_at(scene_, origin);
    const int tiles_x = (width + kTileSize - 1) / kTileSize, tiles_y = (height + kTileSize - 1) / kTileSize;
    sums.resize(std::size_t(width) * height, glm::vec3(0));

    ThreadPool::shared().parallel_for(std::size_t(tiles_x) * tiles_y, [&](std::size_t tile, unsigned) {
        int x0 = int(tile % tiles_x) * kTileSize, y0 = int(tile / tiles_x) * kTileSize;
        for (int y = y0; y < std::min(y0 + kTileSize, height); ++y)
            for (int x = x0; x < std::min(x0 + kTileSize, width); ++x) {
                glm::vec3 sum(0);
                for (int s = first_sample; s < first_sample + samples; ++s) {
                    glm::vec2 at = sample_position(x, y, s);
                    glm::vec3 d = glm::normalize(to_world * camera_ray_direction(x + at.x, y + at.y, width, height, tan_half_fov));
                    sum += trace(origin, d, footprint, settings.shading, eye_region, settings.max_portal_depth, avatars);
                }
                sums[std::size_t(y) * width + x] += sum;
            }
    });
}

Image8 resolve(const std::vector<glm::vec3>& sums, int samples, int width, int height) {
    Image8 image(width, height, 3);
    const float scale = 1.0f / float(std::max(1, samples));
    for (std::size_t p = 0; p < sums.size(); ++p) {
        glm::vec3 colour = sums[p] * scale;
        std::uint8_t* out = &image.pixels[p * 3];
        out[0] = linear_to_srgb8(colour.x), out[1] = linear_to_srgb8(colour.y), out[2] = linear_to_srgb8(colour.z);
    }
    return image;
}

Image8 Renderer::render(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars) const {
    std::vector<glm::vec3> sums;
    int samples = std::max(1, settings.samples_per_pixel);
    accumulate(camera, settings, avatars, 0, samples, sums);
    return resolve(sums, samples, settings.width, settings.height);
}

}  // namespace bolyai
