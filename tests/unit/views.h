// Rendering one view of tests/references/views.json (pose x y z yaw pitch in the file's
// coordinates, optional "shading"), shared by the reference and precision tests.
#pragma once

#include <nlohmann/json.hpp>

#include "render/renderer.h"

namespace bolyai {

// The pose's position may be moved first by x -> scale x + shift, for a scene changed alike;
// settings other than the size and shading are taken as given.
inline Image8 render_view(const Scene& scene, const Renderer& renderer, const nlohmann::json& view, int width,
                          int height, double scale = 1, const glm::dvec3& shift = glm::dvec3(0),
                          RenderSettings settings = {}) {
    const auto& pose = view["pose"];
    Camera camera;
    camera.position = scale * glm::dvec3(pose[0], pose[1], pose[2]) + shift - scene.anchor;
    camera.orientation = orientation_from_yaw_pitch(pose[3], pose[4]);
    camera.fov_deg = scene.fov_deg;
    settings.width = width;
    settings.height = height;
    settings.shading = view.value("shading", "phong") == "lambert" ? Shading::Lambert : Shading::Phong;
    return renderer.render(camera, settings);
}

}  // namespace bolyai
