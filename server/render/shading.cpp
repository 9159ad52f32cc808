#include "render/shading.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "space/ray_offset.h"

namespace bolyai {

LightSample sample_light(const Light& light, const glm::vec3& position, const glm::vec3& normal) {
    LightSample sample;
    if (light.kind == Light::Kind::Distant) {
        sample.to_light = -light.direction;
        sample.distance = std::numeric_limits<float>::infinity();
        sample.irradiance = light.intensity * light.colour;
    } else {
        glm::vec3 offset = light.position - position;
        sample.distance = glm::length(offset);
        sample.to_light = offset / sample.distance;
        sample.irradiance = light.intensity * light.colour / (4 * std::numbers::pi_v<float> * sample.distance * sample.distance);
    }
    sample.cosine = glm::dot(normal, sample.to_light);
    return sample;
}

glm::vec3 albedo_at(const ShadingScene& scene, const ShadingPoint& point, const glm::vec3& direction, float footprint) {
    const Material& m = *point.material;
    if (m.texture < 0) return m.albedo;
    // Isotropic footprint: the pixel's width at this distance, widened by the geometric mean of
    // the stretch a slanted view causes along one axis.
    float cosine = std::max(std::abs(glm::dot(point.normal, direction)), 1e-3f);
    float texels = footprint * point.distance * point.texel_density / std::sqrt(cosine);
    return scene.textures[m.texture].sample(point.uv, std::log2(std::max(texels, 1e-8f)));
}

glm::vec3 combine(const ShadingScene& scene, const ShadingPoint& point, const glm::vec3& direction, float footprint,
                  Shading shading, const LightSample* samples, const bool* visible) {
    const Material& m = *point.material;
    glm::vec3 albedo = albedo_at(scene, point, direction, footprint);
    glm::vec3 diffuse(0), specular(0);
    const glm::vec3 view = -direction;
    for (std::size_t l = 0; l < scene.scene.lights.size(); ++l) {
        if (!visible[l]) continue;
        const LightSample& sample = samples[l];
        diffuse += sample.irradiance * sample.cosine;
        if (shading == Shading::Phong && m.ks > 0) {
            glm::vec3 reflected = 2 * sample.cosine * point.normal - sample.to_light;
            specular += sample.irradiance * std::pow(std::max(0.0f, glm::dot(reflected, view)), m.ns);
        }
    }
    if (shading == Shading::Lambert) return albedo * diffuse;
    return m.kd * albedo * diffuse + m.ks * specular + m.ka * albedo * scene.scene.ambient;
}

bool light_visible(const RayScene& rays, const glm::vec3& from, const glm::vec3& normal, const glm::vec3& to_light,
                   float distance) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray{};
    glm::vec3 origin = offset_ray_origin(from, normal);
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = to_light.x, ray.dir_y = to_light.y, ray.dir_z = to_light.z;
    ray.tnear = 0;
    ray.tfar = distance;
    ray.mask = kSolidMask;  // portal and region surfaces cast no shadows
    rtcOccluded1(rays.handle(), &context, &ray);
    return ray.tfar >= 0;  // Embree sets tfar to -inf when occluded
}

glm::vec3 shade(const ShadingScene& scene, const ShadingPoint& point, const glm::vec3& direction, float footprint,
                Shading shading) {
    // Reused per thread: no allocation per shaded point.
    thread_local std::vector<LightSample> samples;
    thread_local std::unique_ptr<bool[]> visible;
    thread_local std::size_t visible_capacity = 0;
    const auto& lights = scene.scene.lights;
    samples.resize(lights.size());
    if (visible_capacity < lights.size()) {
        visible_capacity = lights.size();
        visible.reset(new bool[visible_capacity]);
    }
    for (std::size_t l = 0; l < lights.size(); ++l) {
        samples[l] = sample_light(lights[l], point.position, point.normal);
        visible[l] = samples[l].cosine > 0 &&
                     light_visible(scene.rays, point.position, point.normal, samples[l].to_light, samples[l].distance);
    }
    return combine(scene, point, direction, footprint, shading, samples.data(), visible.get());
}

ShadingPoint surface_point(const ShadingScene& scene, const Surface& surface, unsigned primitive, float u, float v,
                           const glm::vec3& direction, float apparent_distance) {
    const SceneObject& object = scene.scene.objects[surface.index];
    const auto& tri = object.mesh.triangles[primitive];
    ShadingPoint point;
    point.distance = apparent_distance;
    // From the triangle, not origin + t*direction: the offset of secondary rays assumes a hit
    // point accurate to the triangle's own coordinates, which t*direction is not far away.
    point.position = (1 - u - v) * object.mesh.positions[tri.x] + u * object.mesh.positions[tri.y] + v * object.mesh.positions[tri.z];
    point.normal = surface.normals[primitive];
    if (glm::dot(point.normal, direction) > 0) point.normal = -point.normal;  // surfaces are two-sided
    point.material = &scene.scene.materials[object.material];
    point.uv = glm::vec2(0);
    point.texel_density = 0;
    if (!object.mesh.uvs.empty()) {
        point.uv = (1 - u - v) * object.mesh.uvs[tri.x] + u * object.mesh.uvs[tri.y] + v * object.mesh.uvs[tri.z];
        const auto& densities = scene.texel_density[surface.index];
        if (!densities.empty()) point.texel_density = densities[primitive];
    }
    return point;
}

glm::vec3 shade_end(const ShadingScene& scene, const PathEnd& end, float footprint, Shading shading,
                    std::span<const Avatar> avatars) {
    switch (end.kind) {
        case PathEnd::Kind::Sky:
            return scene.sky.lookup(end.direction);
        case PathEnd::Kind::Exhausted:
            return scene.scene.exhausted_colour;
        case PathEnd::Kind::Avatar: {
            // A shaded sphere in the viewer's colour, lit by the lights where it stands.
            Material skin{"avatar", avatars[end.avatar].colour, -1, 1, 0.9f, 0.4f, 30};
            ShadingPoint point{end.position, end.normal, glm::vec2(0), end.apparent_distance * end.scale, &skin, 0};
            return shade(scene, point, end.direction, footprint, shading);
        }
        case PathEnd::Kind::Solid:
            break;
    }
    ShadingPoint point = surface_point(scene, scene.rays.surface(end.geometry), end.primitive, end.u, end.v, end.direction,
                                       end.apparent_distance * end.scale);
    return shade(scene, point, end.direction, footprint, shading);
}

}  // namespace bolyai
