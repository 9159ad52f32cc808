#include "app/options.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace bolyai {

bool parse_size(const std::string& text, int& width, int& height) {
    char x = 0;
    std::istringstream in(text);
    return (in >> width >> x >> height) && x == 'x' && in.eof() && width > 0 && height > 0 && width <= 16384 &&
           height <= 16384;
}

const CLI::Validator kImageSize(
    [](std::string& text) {
        int width = 0, height = 0;
        return parse_size(text, width, height) ? std::string() : "expected WIDTHxHEIGHT (each 1..16384), got '" + text + "'";
    },
    "WIDTHxHEIGHT");

bool parse_pose(const std::string& text, Camera& camera, double* yaw_out, double* pitch_out) {
    std::istringstream in(text);
    double x, y, z, yaw, pitch;
    if (!(in >> x >> y >> z >> yaw >> pitch)) return false;
    std::string rest;
    if (in >> rest) return false;
    if (!std::isfinite(x + y + z + yaw + pitch)) return false;
    camera.position = {x, y, z};
    camera.orientation = orientation_from_yaw_pitch(yaw, pitch);
    if (yaw_out) *yaw_out = yaw;
    if (pitch_out) *pitch_out = pitch;
    return true;
}

bool camera_at_pose(const Scene& scene, const std::string& pose, Camera& camera) {
    camera.position = scene.start.position;
    camera.orientation = orientation_from_yaw_pitch(scene.start.yaw_deg, scene.start.pitch_deg);
    camera.fov_deg = scene.fov_deg;
    if (pose.empty()) return true;
    if (!parse_pose(pose, camera)) {
        std::fprintf(stderr, "--pose: expected \"x y z yaw pitch\" (five numbers, degrees), got '%s'\n", pose.c_str());
        return false;
    }
    camera.position -= scene.anchor;  // poses are in the file's coordinates
    return true;
}

}  // namespace bolyai
