// What shading is made of: the two shading models, and what one light delivers to a surface
// point (the direction to it, the irradiance it would give a surface facing it, and whether it
// is in front at all). The renderer's kernel applies the law sixteen points at a time
// (Renderer::shade_points); the light visibility cache asks the same question of its corners.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace bolyai {

enum class Shading { Lambert, Phong };

struct LightSample {
    glm::vec3 to_light, irradiance;
    float distance, cosine;  // cosine: N.L, at most 0 for a light behind the surface
};

LightSample sample_light(const Light& light, const glm::vec3& position, const glm::vec3& normal);

}  // namespace bolyai
