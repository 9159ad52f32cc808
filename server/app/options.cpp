#include "app/options.h"

#include <cmath>
#include <sstream>

namespace bolyai {

Expected<ImageSize> parse_size(const std::string& text) {
    ImageSize size;
    char x = 0;
    std::istringstream in(text);
    if ((in >> size.width >> x >> size.height) && x == 'x' && in.eof() && size.width > 0 && size.height > 0 &&
        size.width <= 16384 && size.height <= 16384)
        return size;
    return Error{"expected WIDTHxHEIGHT (each 1..16384), got '" + text + "'"};
}

const CLI::Validator kImageSize(
    [](std::string& text) {
        const Expected<ImageSize> size = parse_size(text);
        return size ? std::string() : size.error();
    },
    "WIDTHxHEIGHT");

Expected<Pose> parse_pose(const std::string& text) {
    const Error refused{"expected \"x y z yaw pitch\" (five numbers, degrees), got '" + text + "'"};
    std::istringstream in(text);
    double x, y, z, yaw, pitch;
    if (!(in >> x >> y >> z >> yaw >> pitch)) return refused;
    std::string rest;
    if (in >> rest) return refused;
    if (!std::isfinite(x + y + z + yaw + pitch)) return refused;
    return Pose{{x, y, z}, yaw, pitch};
}

Expected<Camera> camera_at_pose(const Scene& scene, const std::string& pose) {
    Camera camera;
    camera.position = scene.start.position;
    camera.orientation = orientation_from_yaw_pitch(scene.start.yaw_deg, scene.start.pitch_deg);
    camera.fov_deg = scene.fov_deg;
    if (pose.empty()) return camera;
    const Expected<Pose> parsed = parse_pose(pose);
    if (!parsed) return Error{"--pose: " + parsed.error()};
    camera.position = parsed->position - scene.anchor;  // poses are in the file's coordinates
    camera.orientation = orientation_from_yaw_pitch(parsed->yaw_deg, parsed->pitch_deg);
    return camera;
}

}  // namespace bolyai
