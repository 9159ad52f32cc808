// What the subcommands' options share: image sizes and poses as the command line writes them.
// Each error says what was expected and what came, for the caller to put the option's name to.
#pragma once

#include <string>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>

#include "render/camera.h"
#include "scene/scene.h"
#include "util/expected.h"

namespace bolyai {

struct ImageSize {
    int width = 0, height = 0;
};

// "WIDTHxHEIGHT", each 1..16384.
Expected<ImageSize> parse_size(const std::string& text);

// WIDTHxHEIGHT options, refused by CLI11 with the option's name as its other checks are.
extern const CLI::Validator kImageSize;

// "x y z yaw pitch": a position and the yaw and pitch of a view (degrees).
struct Pose {
    glm::dvec3 position;
    double yaw_deg, pitch_deg;
};
Expected<Pose> parse_pose(const std::string& text);

// The camera at the scene's start, or at pose (in the file's coordinates) where one is given;
// the error names --pose.
Expected<Camera> camera_at_pose(const Scene& scene, const std::string& pose);

}  // namespace bolyai
