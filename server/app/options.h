// What the subcommands' options share: image sizes and poses as the command line writes them.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "render/camera.h"
#include "scene/scene.h"

namespace bolyai {

// "WIDTHxHEIGHT", each 1..16384.
bool parse_size(const std::string& text, int& width, int& height);

// WIDTHxHEIGHT options, refused by CLI11 with the option's name as its other checks are.
extern const CLI::Validator kImageSize;

// "x y z yaw pitch" (degrees): the camera's position and orientation; yaw and pitch out if asked.
bool parse_pose(const std::string& text, Camera& camera, double* yaw_out = nullptr, double* pitch_out = nullptr);

// The camera at the scene's start, or at pose (in the file's coordinates) where one is given;
// false, with the reason on stderr, where pose is not five numbers.
bool camera_at_pose(const Scene& scene, const std::string& pose, Camera& camera);

}  // namespace bolyai
