// A pinhole camera (SPEC section 2): right-handed, +y up, looking down -z before it turns.
#pragma once

#include <type_traits>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace bolyai {

struct Camera {
    glm::dvec3 position{0};
    glm::dquat orientation{1, 0, 0, 0};  // camera space -> world space
    double fov_deg = 90;                 // vertical
    // The up axis of the viewer's frame without pitch (a body's, which portals may have turned):
    // light paths in rotating regions turn that frame as the body's would (SPEC 3.4).
    glm::dvec3 up{0, 1, 0};
};

// Yaw turns left about +y, then pitch tilts up about the turned right axis.
inline glm::dquat orientation_from_yaw_pitch(double yaw_deg, double pitch_deg) {
    glm::dquat yaw = glm::angleAxis(glm::radians(yaw_deg), glm::dvec3(0, 1, 0));
    glm::dquat pitch = glm::angleAxis(glm::radians(pitch_deg), glm::dvec3(1, 0, 0));
    return glm::normalize(yaw * pitch);
}

// Camera-space direction through the image point (x, y) in pixels (a pixel's centre is at
// +0.5): dx = (2x/W - 1) (W/H) tan(a/2), dy = (1 - 2y/H) tan(a/2), dz = -1. Not normalised.
// T (float, or double for references) is never deduced: plain numbers give the float ray.
template <typename T = float>
glm::vec<3, T> camera_ray_direction(std::type_identity_t<T> x, std::type_identity_t<T> y, int width, int height,
                                    std::type_identity_t<T> tan_half_fov) {
    T aspect = T(width) / T(height);
    return {(2 * x / T(width) - 1) * aspect * tan_half_fov, (1 - 2 * y / T(height)) * tan_half_fov, T(-1)};
}

}  // namespace bolyai
