#include "stream/colour_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "image/colour.h"

namespace bolyai {

std::string srgb_hex(const glm::vec3& linear) {
    auto byte = [](float c) { return int(std::lround(255 * linear_to_srgb(std::clamp(c, 0.0f, 1.0f)))); };
    char text[8];
    std::snprintf(text, sizeof text, "#%02x%02x%02x", byte(linear.x), byte(linear.y), byte(linear.z));
    return text;
}

}  // namespace bolyai
