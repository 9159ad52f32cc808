// The shading law, written once: Lambert or Phong with hard shadows from point and distant lights,
// textured albedo, the sky and the exhausted colour where a path ends elsewhere. The renderer's
// packets, its single rays and the reference renderer all shade through these functions.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "render/sky.h"
#include "render/texture.h"
#include "scene/scene.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {

enum class Shading { Lambert, Phong };

// A point on a solid surface as shading sees it.
struct ShadingPoint {
    glm::vec3 position, normal;  // normal faces the incoming ray
    glm::vec2 uv;
    float distance;              // apparent distance from the eye, for the texture footprint
    const Material* material;
    float texel_density;         // texels per world unit on this triangle, for mip selection
};

struct LightSample {
    glm::vec3 to_light, irradiance;
    float distance, cosine;  // cosine: N.L, at most 0 for a light behind the surface
};

// What shading reads from a loaded scene.
struct ShadingScene {
    const Scene& scene;
    const RayScene& rays;
    const SkyMap& sky;
    std::span<const MipTexture> textures;
    std::span<const std::vector<float>> texel_density;  // per object, per triangle (empty: untextured)
};

LightSample sample_light(const Light& light, const glm::vec3& position, const glm::vec3& normal);

// The texture's colour at the point, filtered over the pixel's footprint (its world size at unit
// distance). A footprint of 0 reads the finest level bilinearly: averaged over many jittered
// samples per pixel, that is a box-filter estimate of the texture over the pixel, not a mip guess.
glm::vec3 albedo_at(const ShadingScene& scene, const ShadingPoint& point, const glm::vec3& direction, float footprint);

// Lambert or Phong from the lights' samples and whether each is visible (one per light).
glm::vec3 combine(const ShadingScene& scene, const ShadingPoint& point, const glm::vec3& direction, float footprint,
                  Shading shading, const LightSample* samples, const bool* visible);

// Whether nothing solid lies between from (on a surface with that normal) and the light.
bool light_visible(const RayScene& rays, const glm::vec3& from, const glm::vec3& normal, const glm::vec3& to_light,
                   float distance);

// One point shaded alone: its shadow rays one by one.
glm::vec3 shade(const ShadingScene& scene, const ShadingPoint& point, const glm::vec3& direction, float footprint,
                Shading shading);

// The point a path ends on: the hit (u, v) on a triangle of an object's surface.
ShadingPoint surface_point(const ShadingScene& scene, const Surface& surface, unsigned primitive, float u, float v,
                           const glm::vec3& direction, float apparent_distance);

// What the eye sees where the path ends: a shaded solid or avatar, the sky, or the exhausted colour.
glm::vec3 shade_end(const ShadingScene& scene, const PathEnd& end, float footprint, Shading shading,
                    std::span<const Avatar> avatars);

}  // namespace bolyai
