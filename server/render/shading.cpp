#include "render/shading.h"

#include <cmath>
#include <limits>
#include <numbers>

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

}  // namespace bolyai
