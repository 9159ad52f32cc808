#include "app/probe.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/options.h"
#include "render/probe.h"
#include "scene/load.h"

namespace bolyai {
namespace {

struct ProbeOptions {
    std::string scene, pose, size = "800x600";
    std::vector<double> pixel;
    // The reference renderer's tight bound (render/reference.h).
    double chord_pixels = 0.02, chord_turn_deg = 0.5;
    int max_portal_depth = -1;
};

const char* event_name(PathEvent::Kind kind) {
    switch (kind) {
        case PathEvent::Kind::Chord: return "chord";
        case PathEvent::Kind::EnterRegion: return "enter_region";
        case PathEvent::Kind::LeaveRegion: return "leave_region";
        case PathEvent::Kind::Portal: return "portal";
        case PathEvent::Kind::Solid: return "solid";
        case PathEvent::Kind::Avatar: return "avatar";
        case PathEvent::Kind::Sky: return "sky";
        case PathEvent::Kind::Exhausted: return "exhausted";
    }
    return "?";
}

nlohmann::json xyz(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

int run_probe(const ProbeOptions& options) {
    auto scene = load_scene(options.scene);
    if (!scene) return failure(scene.error(), 1);
    const auto [width, height] = parse_size(options.size).value();  // checked by kImageSize
    const Expected<Camera> pose = camera_at_pose(*scene, options.pose);
    if (!pose) return failure(pose.error(), 2);
    const Camera& camera = *pose;
    const double x = options.pixel[0], y = options.pixel[1];
    if (!(x >= 0 && x < width && y >= 0 && y < height)) {
        std::fprintf(stderr, "--pixel: %g %g lies outside the %dx%d image\n", x, y, width, height);
        return 2;
    }
    RayScene rays(*scene);
    const ChordBound chords = ChordBound::for_view(options.chord_pixels, options.chord_turn_deg, camera.fov_deg, height);
    const int depth = options.max_portal_depth >= 0 ? options.max_portal_depth : scene->max_portal_depth;
    // The pixel's centre: probe 0 0 is the top left pixel's path.
    const PixelProbe probe = probe_pixel(*scene, rays, camera, x + 0.5, y + 0.5, width, height, chords, depth);

    const glm::dvec3 anchor = scene->anchor;
    auto name_of = [&](const PathEvent& event) -> nlohmann::json {
        switch (event.kind) {
            case PathEvent::Kind::EnterRegion:
            case PathEvent::Kind::LeaveRegion: return {{"region", scene->regions[event.index].name}};
            case PathEvent::Kind::Portal: return {{"portal", scene->portals[event.index].name}};
            case PathEvent::Kind::Solid: return {{"object", scene->objects[event.index].name}};
            case PathEvent::Kind::Avatar: return {{"avatar", event.index}};
            default: return nlohmann::json::object();
        }
    };
    nlohmann::json points = nlohmann::json::array();
    for (const PathEvent& event : probe.events) {
        nlohmann::json point = {{"kind", event_name(event.kind)}, {"point", xyz(event.point + anchor)}};
        point.update(name_of(event));
        points.push_back(point);
    }
    // The pose of a body flying from the eye along the pixel, when its frame is upright.
    const glm::dvec3 forward = probe.looking.frame * glm::dvec3(0, 0, -1);
    nlohmann::json out = {
        {"scene", options.scene},
        {"eye", xyz(camera.position + anchor)},
        {"pixel", {x, y}},
        {"size", {width, height}},
        {"direction", xyz(probe.direction)},
        {"flying_body", {{"yaw_deg", glm::degrees(std::atan2(-forward.x, -forward.z))}, {"pitch_deg", glm::degrees(probe.looking.pitch)}}},
        {"points", points},
    };
    const BasicPathEnd<double>& end = probe.end;
    nlohmann::json ending = {{"kind", event_name(probe.events.empty() ? PathEvent::Kind::Sky : probe.events.back().kind)},
                             {"intended_distance", end.intended_distance},
                             {"portal_crossings", end.portal_crossings},
                             {"boundary_crossings", end.boundary_crossings},
                             {"scale", end.scale},
                             {"direction", xyz(end.direction)}};
    if (end.kind == PathEndKind::Solid || end.kind == PathEndKind::Avatar) ending["world_point"] = xyz(end.position + anchor);
    if (!probe.events.empty()) ending.update(name_of(probe.events.back()));
    out["end"] = ending;
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
}

}  // namespace

Command add_probe(CLI::App& app) {
    auto options = std::make_shared<ProbeOptions>();
    auto* cmd = app.add_subcommand("probe", "The light path of one pixel as JSON: its points, every crossing, where it ends");
    cmd->add_option("scene", options->scene, "Scene file (.json)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--pose", options->pose, "\"x y z yaw pitch\" (degrees); default: the scene's start");
    cmd->add_option("--pixel", options->pixel, "X Y: the pixel (0 0 is the top left one)")->required()->expected(2);
    cmd->add_option("--size", options->size, "WIDTHxHEIGHT of the view")->capture_default_str()->check(kImageSize);
    cmd->add_option("--chord-pixels", options->chord_pixels, "In rotating regions, how far a chord may stray from the curve, in pixels")
        ->capture_default_str()
        ->check(CLI::Range(1e-6, 100.0));
    cmd->add_option("--chord-turn", options->chord_turn_deg, "In rotating regions, the most a chord may turn, in degrees")
        ->capture_default_str()
        ->check(CLI::Range(1e-4, 90.0));
    cmd->add_option("--max-portal-depth", options->max_portal_depth, "Portal crossings (default: the scene's)")->check(CLI::Range(0, 4096));
    return {cmd, [options] { return run_probe(*options); }};
}

}  // namespace bolyai
