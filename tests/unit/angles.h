// Angles between orientations, for tests of bodies.
#pragma once

#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace bolyai {

// In degrees; atan2 of the relative rotation's parts stays accurate near zero, where acos of
// a dot product near 1 loses half the digits.
inline double angle_between(const glm::dquat& a, const glm::dquat& b) {
    glm::dquat r = glm::conjugate(a) * b;
    return glm::degrees(2 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::abs(r.w)));
}

}  // namespace bolyai
