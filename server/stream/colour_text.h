// Colours as the page's CSS takes them.
#pragma once

#include <string>

#include <glm/glm.hpp>

namespace bolyai {

// "#rrggbb" of a linear colour, sRGB-encoded, each channel clamped to [0, 1].
std::string srgb_hex(const glm::vec3& linear);

}  // namespace bolyai
