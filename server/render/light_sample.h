// What one light delivers to a surface point: the direction to it, the irradiance it would give
// a surface facing it, and whether it is in front of the surface at all. The shading kernels and
// the light visibility cache ask the same question the same way.
#pragma once

#include <limits>
#include <numbers>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace bolyai {

struct LightSample {
    glm::vec3 to_light, irradiance;
    float distance, cosine;  // cosine: N.L, at most 0 for a light behind the surface
};

inline LightSample sample_light(const Light& light, const glm::vec3& position, const glm::vec3& normal) {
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

}  // namespace bolyai
