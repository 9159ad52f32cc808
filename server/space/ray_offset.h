// Where a secondary ray may start so that it does not hit the surface it leaves: Wachter and
// Binder, "A Fast and Robust Method for Avoiding Self-Intersection", Ray Tracing Gems ch. 6.
// The offset is a fixed number of float ULPs of the hit position, so it scales with the scene
// (1e-3 or 1e4 units alike) instead of being a fixed epsilon.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace bolyai {

// One coordinate of the offset origin: p's, moved along the normal's component n. Written for
// one coordinate so that loops over many rays vectorise it.
inline float offset_ray_coordinate(float p, float n) {
    // Constants of the paper: 256 ULPs along the normal; near the origin, where ULPs vanish,
    // a fixed 1/65536 step below |p| < 1/32.
    constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
    auto offset = std::int32_t(kIntScale * n);
    std::int32_t bits = std::bit_cast<std::int32_t>(p) + (p < 0 ? -offset : offset);
    return std::abs(p) < kOrigin ? p + kFloatScale * n : std::bit_cast<float>(bits);
}

inline glm::vec3 offset_ray_origin(const glm::vec3& p, const glm::vec3& n) {
    return {offset_ray_coordinate(p.x, n.x), offset_ray_coordinate(p.y, n.y), offset_ray_coordinate(p.z, n.z)};
}

}  // namespace bolyai
