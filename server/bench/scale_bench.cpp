#include "bench/scale_bench.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>

#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "bench/process_memory.h"
#include "bench/ray_budget.h"
#include "bench/svg_plot.h"
#include "encode/jpeg.h"
#include "image/image.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "space/world.h"

namespace bolyai {
namespace {

using nlohmann::json;

// ---- The generated scene ------------------------------------------------------------------------

// The terrain spans this square about the origin; its hills rise up to kHillHeight above the floor
// (y = -200), below the eye (y = 0).
constexpr double kTerrainHalfWidth = 2400, kFloorY = -200, kHillHeight = 60;

double hill(double x, double z) { return kFloorY + kHillHeight / 2 * (1 + std::sin(x / 310) * std::cos(z / 270)); }

// A height field of cells x cells squares, two triangles each, as one OBJ object.
void write_terrain(std::ostream& out, int cells) {
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) {
            const double x = -kTerrainHalfWidth + 2 * kTerrainHalfWidth * i / cells;
            const double z = -kTerrainHalfWidth + 2 * kTerrainHalfWidth * j / cells;
            out << "v " << x << ' ' << hill(x, z) << ' ' << z << '\n';
        }
    const auto at = [cells](int i, int j) { return long(j) * (cells + 1) + i + 1; };  // OBJ counts from 1
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            out << "f " << at(i, j) << ' ' << at(i, j + 1) << ' ' << at(i + 1, j + 1) << '\n';
            out << "f " << at(i, j) << ' ' << at(i + 1, j + 1) << ' ' << at(i + 1, j) << '\n';
        }
}

// UV spheres as modellers write them: rings of slices vertices from pole to pole, the poles'
// rings all one point, quads between rings; so each quad at a pole holds a triangle of zero area,
// which the loader drops (and counts).
void write_spheres(std::ostream& out, int spheres, int slices, int stacks) {
    constexpr double kGoldenAngle = 2.39996322972865332;
    long first = 1;
    for (int k = 0; k < spheres; ++k) {
        // Spread over the terrain around the camera's path, none within 500 of the origin.
        const double angle = k * kGoldenAngle, distance = 500 + 1700 * std::sqrt((k + 0.5) / spheres);
        const double radius = 60 + 80 * ((k * 7) % 11) / 10.0;
        const double cx = distance * std::cos(angle), cz = distance * std::sin(angle);
        const double cy = hill(cx, cz) + radius * 0.8;
        for (int ring = 0; ring <= stacks; ++ring) {
            const double polar = M_PI * ring / stacks;
            for (int slice = 0; slice < slices; ++slice) {
                const double azimuth = 2 * M_PI * slice / slices;
                out << "v " << cx + radius * std::sin(polar) * std::cos(azimuth) << ' ' << cy + radius * std::cos(polar) << ' '
                    << cz + radius * std::sin(polar) * std::sin(azimuth) << '\n';
            }
        }
        for (int ring = 0; ring < stacks; ++ring)
            for (int slice = 0; slice < slices; ++slice) {
                const long a = first + long(ring) * slices + slice, b = first + long(ring) * slices + (slice + 1) % slices;
                out << "f " << a << ' ' << a + slices << ' ' << b + slices << ' ' << b << '\n';
            }
        first += long(stacks + 1) * slices;
    }
}

// A scene of about `triangles` triangles, half terrain and half spheres, with a doorway that is a
// portal onto another part of the terrain and three point lights, all casting shadows.
std::filesystem::path write_generated_scene(const std::filesystem::path& folder, long triangles) {
    std::filesystem::create_directories(folder);
    const int cells = std::max(2, int(std::lround(std::sqrt(triangles / 4.0))));
    const int spheres = int(std::clamp(triangles / 20000, 1L, 48L));
    const double per_sphere = double(triangles) / 2 / spheres;
    const int slices = std::max(4, int(std::lround(std::sqrt(per_sphere))));
    const int stacks = std::max(3, int(std::lround(per_sphere / (2.0 * slices))));
    {
        std::ofstream terrain(folder / "terrain.obj");
        write_terrain(terrain, cells);
        std::ofstream balls(folder / "spheres.obj");
        write_spheres(balls, spheres, slices, stacks);
    }
    const json box_material = {{"albedo", {0.6, 0.45, 0.35}}, {"ka", 1}, {"kd", 0.9}, {"ks", 0.1}, {"ns", 10}};
    const json scene = {
        {"format", "bolyai-scene/1"},
        {"name", "Generated terrain, about " + std::to_string(triangles) + " triangles"},
        {"floor_y", kFloorY},
        {"start", {{"position", {0, 0, 600}}, {"yaw_deg", 0}, {"pitch_deg", 0}}},
        {"sky", {{"procedural", "stars"}}},
        {"materials",
         {{"ground", {{"albedo", {0.35, 0.55, 0.25}}, {"ka", 1}, {"kd", 0.9}, {"ks", 0.05}, {"ns", 10}}},
          {"stone", {{"albedo", {0.75, 0.7, 0.65}}, {"ka", 1}, {"kd", 0.8}, {"ks", 0.4}, {"ns", 40}}},
          {"frame", box_material}}},
        {"objects",
         {{{"name", "terrain"}, {"material", "ground"}, {"mesh", {{"obj", "terrain.obj"}}}},
          {{"name", "spheres"}, {"material", "stone"}, {"mesh", {{"obj", "spheres.obj"}}}},
          {{"name", "door frame left"}, {"material", "frame"},
           {"mesh", {{"box", {{"min", {-190, -200, -320}}, {"max", {-150, 140, -300}}}}}}},
          {{"name", "door frame right"}, {"material", "frame"},
           {"mesh", {{"box", {{"min", {150, -200, -320}}, {"max", {190, 140, -300}}}}}}},
          {{"name", "lintel"}, {"material", "frame"}, {"mesh", {{"box", {{"min", {-190, 100, -320}}, {"max", {190, 140, -300}}}}}}}}},
        {"lights",
         {{{"type", "point"}, {"position", {-1200, 700, -600}}, {"intensity", 6e6}},
          {{"type", "point"}, {"position", {1200, 700, -600}}, {"intensity", 6e6}},
          {{"type", "point"}, {"position", {0, 900, 900}}, {"intensity", 6e6}}}},
        {"portals",
         {{{"name", "door"},
           {"mesh", {{"quad", {{"min", {-150, -200, -300}}, {"max", {150, 100, -300}}, {"facing", "+z"}}}}},
           {"transform", {{"rotation", {{"axis", {0, 1, 0}}, {"angle_deg", 120}}}, {"translation", {1200, 0, -900}}}}}}}};
    const auto file = folder / "scene.json";
    std::ofstream(file) << scene.dump(1) << '\n';
    return file;
}

// Stanford's bunny (a scan, about 70k triangles) on a floor, lit as the generated scenes are.
std::filesystem::path write_bunny_scene(const std::filesystem::path& folder, const std::filesystem::path& bunny) {
    std::filesystem::create_directories(folder);
    const json floor = {{"name", "floor"},
                        {"material", "floor"},
                        {"mesh", {{"quad", {{"min", {-1500, kFloorY, -1500}}, {"max", {1500, kFloorY, 1500}}, {"facing", "+y"}}}}}};
    // The scan stands 0.033 above its origin and is about 0.15 tall: 2500 times that, on the floor.
    const json placed = {{"scale", 2500}, {"translation", {0, kFloorY - 2500 * 0.033, 0}}};
    const json rabbit = {{"name", "bunny"},
                         {"material", "bunny"},
                         {"mesh", {{"obj", std::filesystem::absolute(bunny).string()}, {"transform", placed}}}};
    const json scene = {
        {"format", "bolyai-scene/1"},
        {"name", "The Stanford bunny"},
        {"floor_y", kFloorY},
        {"start", {{"position", {0, 0, 600}}, {"yaw_deg", 0}, {"pitch_deg", 0}}},
        {"materials",
         {{"floor", {{"albedo", {0.5, 0.5, 0.5}}, {"ka", 1}, {"kd", 0.9}, {"ks", 0.05}, {"ns", 10}}},
          {"bunny", {{"albedo", {0.8, 0.75, 0.7}}, {"ka", 1}, {"kd", 0.9}, {"ks", 0.3}, {"ns", 30}}}}},
        {"objects", json::array({floor, rabbit})},
        {"lights",
         {{{"type", "point"}, {"position", {-900, 600, 300}}, {"intensity", 3e6}},
          {{"type", "point"}, {"position", {900, 600, 300}}, {"intensity", 3e6}},
          {{"type", "point"}, {"position", {0, 800, -900}}, {"intensity", 3e6}}}}};
    const auto file = folder / "scene.json";
    std::ofstream(file) << scene.dump(1) << '\n';
    return file;
}

// ---- Measuring a scene --------------------------------------------------------------------------

// The camera walks from..to looking along -z turned by yaw_deg.
struct Walk {
    glm::dvec3 from, to;
    double yaw_deg;
};

Camera camera_on(const Walk& walk, const Scene& scene, int frame, int frames) {
    Camera camera;
    const double t = frames > 1 ? double(frame) / (frames - 1) : 0;
    camera.position = walk.from + (walk.to - walk.from) * t - scene.anchor;
    camera.orientation = orientation_from_yaw_pitch(walk.yaw_deg, 0);
    camera.fov_deg = scene.fov_deg;
    return camera;
}

std::size_t triangles_of(const Scene& scene) {
    std::size_t count = 0;
    for (const SceneObject& object : scene.objects) count += object.mesh.triangles.size();
    for (const Portal& portal : scene.portals) count += portal.mesh.triangles.size();
    for (const Region& region : scene.regions) count += region.mesh.triangles.size();
    return count;
}

// Loads, builds and walks the scene: set-up in its parts, memory, and the frames along the walk
// (render and JPEG encoding, and the bare Embree loop of the same rays, side by side).
Expected<json> measure_scene(const std::filesystem::path& file, const Walk& walk, const ScaleBenchOptions& options,
                             const std::vector<int>& portal_depths, const std::filesystem::path& picture) {
    const long resident_before = process_status_kib("self", "VmRSS");
    auto [loaded, parse] = timed_result([&] { return load_scene(file); });
    if (!loaded) return Error{loaded.error()};
    const std::size_t warnings = loaded->warnings.size();
    std::unique_ptr<World> world;
    const Timing bvh = timed([&] { world = std::make_unique<World>(std::move(loaded.value())); });
    std::unique_ptr<Renderer> renderer;
    const Timing shading = timed([&] { renderer = std::make_unique<Renderer>(world->scene, world->rays); });
    const long resident_loaded = process_status_kib("self", "VmRSS");

    RenderSettings settings;
    settings.width = options.width, settings.height = options.height;
    JpegEncoder encoder;
    std::vector<std::uint8_t> jpeg;
    std::vector<double> render_ms, encode_ms, bare_ms;
    for (int frame = 0; frame < options.frames; ++frame) {
        const Camera camera = camera_on(walk, world->scene, frame, options.frames);
        Image8 image;
        render_ms.push_back(timed([&] { image = renderer->render(camera, settings); }).wall_ms);
        encode_ms.push_back(timed([&] {
                                jpeg.clear();
                                encoder.encode(image, 80, jpeg);
                            }).wall_ms);
        bare_ms.push_back(timed([&] { trace_bare_rays(*world, camera, options.width, options.height); }).wall_ms);
        if (frame == 0 && !picture.empty())
            if (auto written = write_image(picture, image); !written) return Error{written.error()};
    }
    const double render = median(render_ms), encode = median(encode_ms), bare = median(bare_ms);
    json result = {{"triangles", triangles_of(world->scene)},
                   {"warnings", warnings},
                   {"parse_ms", parse.wall_ms},
                   {"bvh_ms", bvh.wall_ms},
                   {"renderer_ms", shading.wall_ms},
                   {"setup_ms", parse.wall_ms + bvh.wall_ms + shading.wall_ms},
                   // CPU time of all threads: the work, whatever else the machine's cores were doing.
                   {"parse_cpu_ms", parse.cpu_ms},
                   {"bvh_cpu_ms", bvh.cpu_ms},
                   {"renderer_cpu_ms", shading.cpu_ms},
                   {"setup_cpu_ms", parse.cpu_ms + bvh.cpu_ms + shading.cpu_ms},
                   {"resident_kib", resident_loaded - resident_before},
                   {"peak_resident_kib", process_status_kib("self", "VmHWM")},
                   {"render_ms_median", render},
                   {"encode_ms_median", encode},
                   {"bare_rays_ms_median", bare},
                   {"ray_budget_ratio", render / bare},
                   {"fps", 1000 / (render + encode)}};
    // Frame time against the crossing limit, along the same walk; the limits side by side, frame
    // by frame, so that the machine's noise hits them alike.
    std::vector<std::vector<double>> times(portal_depths.size());
    for (int frame = 0; frame < options.frames; ++frame) {
        const Camera camera = camera_on(walk, world->scene, frame, options.frames);
        for (std::size_t d = 0; d < portal_depths.size(); ++d) {
            RenderSettings limited = settings;
            limited.max_portal_depth = portal_depths[d];
            times[d].push_back(timed([&] { renderer->render(camera, limited); }).wall_ms);
        }
    }
    for (std::size_t d = 0; d < portal_depths.size(); ++d)
        result["by_portal_depth"].push_back({{"max_portal_depth", portal_depths[d]}, {"render_ms_median", median(times[d])}});
    return result;
}

// Runs measure in a child process, so that each scene's memory is its own and nothing of one
// measurement (allocators' pools, Embree's and the renderer's threads) carries into the next. The
// parent starts no threads of its own, so forking it is safe.
Expected<json> in_child_process(const std::function<Expected<json>()>& measure) {
    int channel[2];
    if (pipe(channel) != 0) return Error{"bench-scale: cannot make a pipe to a child process"};
    std::fflush(stdout);
    std::fflush(stderr);
    const pid_t child = fork();
    if (child < 0) return Error{"bench-scale: cannot start a child process"};
    if (child == 0) {
        close(channel[0]);
        const Expected<json> result = measure();
        const std::string text = result ? result->dump() : json{{"error", result.error()}}.dump();
        for (std::size_t sent = 0; sent < text.size();) {
            const ssize_t n = write(channel[1], text.data() + sent, text.size() - sent);
            if (n <= 0) break;
            sent += std::size_t(n);
        }
        _exit(0);
    }
    close(channel[1]);
    std::string text;
    char buffer[4096];
    for (ssize_t n; (n = read(channel[0], buffer, sizeof buffer)) > 0;) text.append(buffer, std::size_t(n));
    close(channel[0]);
    int status = 0;
    waitpid(child, &status, 0);
    json result = json::parse(text, nullptr, false);
    if (result.is_discarded()) return Error{"bench-scale: the measuring process ended without a result (status " + std::to_string(status) + ")"};
    if (result.contains("error")) return Error{result["error"].get<std::string>()};
    return result;
}

// ---- Reports ------------------------------------------------------------------------------------

std::string markdown(const json& report) {
    char line[512];
    std::string md = "Measured " + report["date"].get<std::string>() + " on " + report["machine"].get<std::string>() + " with `" +
                     report["command"].get<std::string>() + "` (medians of " + std::to_string(report["frames"].get<int>()) +
                     " frames at " + report["size"].get<std::string>() + "):\n\n";
    md += "| scene | triangles | set-up: parse + BVH + renderer | its CPU time | resident | fps | render | encode | bare rays | ray budget |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& row : report["scenes"]) {
        std::snprintf(line, sizeof line,
                      "| %s | %ld | %.0f ms: %.0f + %.0f + %.0f | %.0f ms: %.0f + %.0f + %.0f | %.0f MiB | %.1f | %.1f ms | %.1f ms | %.1f ms | %.2f |\n",
                      row["scene"].get<std::string>().c_str(), row["triangles"].get<long>(), row["setup_ms"].get<double>(),
                      row["parse_ms"].get<double>(), row["bvh_ms"].get<double>(), row["renderer_ms"].get<double>(),
                      row["setup_cpu_ms"].get<double>(), row["parse_cpu_ms"].get<double>(), row["bvh_cpu_ms"].get<double>(),
                      row["renderer_cpu_ms"].get<double>(),
                      row["resident_kib"].get<double>() / 1024, row["fps"].get<double>(), row["render_ms_median"].get<double>(),
                      row["encode_ms_median"].get<double>(), row["bare_rays_ms_median"].get<double>(),
                      row["ray_budget_ratio"].get<double>());
        md += line;
    }
    md += "\nRender time (ms) against the crossing limit, along each scene's walk:\n\n| scene |";
    std::string rule = "|---|";
    for (const auto& limit : report["scenes"][0]["by_portal_depth"]) {
        std::snprintf(line, sizeof line, " %d |", limit["max_portal_depth"].get<int>());
        md += line;
        rule += "---|";
    }
    md += "\n" + rule + "\n";
    for (const auto& row : report["scenes"]) {
        md += "| " + row["scene"].get<std::string>() + " |";
        for (const auto& limit : row["by_portal_depth"]) {
            std::snprintf(line, sizeof line, " %.1f |", limit["render_ms_median"].get<double>());
            md += line;
        }
        md += "\n";
    }
    return md;
}

void write_plots(const json& report, const std::filesystem::path& folder) {
    std::vector<std::string> groups;
    std::vector<double> setup, render, bare, memory;
    for (const auto& row : report["scenes"]) {
        if (!row.value("generated", false)) continue;
        groups.push_back(std::to_string(row["triangles"].get<long>()));
        setup.push_back(row["setup_ms"]), render.push_back(row["render_ms_median"]);
        bare.push_back(row["bare_rays_ms_median"]), memory.push_back(row["resident_kib"].get<double>() / 1024);
    }
    auto write = [&](const char* name, const std::string& svg) { std::ofstream(folder / name) << svg; };
    write("setup.svg", svg_bars({"Set-up (parse, BVH, renderer) against triangles", "ms", groups, {"set-up"}, {setup},
                                 {{1500, "1.5 s"}}}));
    write("frame.svg", svg_bars({"Frame time at " + report["size"].get<std::string>() + " against triangles (median)", "ms", groups,
                                 {"render", "bare Embree loop"}, {render, bare}, {{1000.0 / 30, "30 fps"}}}));
    write("memory.svg", svg_bars({"Resident memory of the loaded scene against triangles", "MiB", groups, {"resident"}, {memory}, {}}));
}

}  // namespace

int run_scale_bench(const ScaleBenchOptions& options) {
    const std::filesystem::path work = std::filesystem::temp_directory_path() / ("bolyai-scale-" + std::to_string(getpid()));
    const std::filesystem::path pictures = options.out.parent_path() / options.out.stem();
    std::filesystem::create_directories(pictures);
    struct Case {
        std::string name;
        std::filesystem::path file;
        Walk walk;
        bool generated;
    };
    std::vector<Case> cases;
    const Walk through_the_door{{0, 0, 600}, {0, 0, -100}, 0};
    for (long triangles : options.triangle_counts)
        cases.push_back({"terrain-" + std::to_string(triangles), write_generated_scene(work / std::to_string(triangles), triangles),
                         through_the_door, true});
    if (std::filesystem::exists(options.models / "stanford-bunny.obj"))
        cases.push_back({"bunny", write_bunny_scene(work / "bunny", options.models / "stanford-bunny.obj"),
                         {{0, 0, 700}, {0, 0, 250}, 0}, false});
    cases.push_back({"spot-through-the-door", options.scenes / "showcase/spot-through-the-door.json", {{0, 0, 0}, {0, 0, -300}, 0}, false});
    cases.push_back({"3-infinite-tunnel", options.scenes / "thesis/3-infinite-tunnel.json", {{0, 0, 0}, {0, 0, -600}, 0}, false});

    json rows = json::array();
    std::printf("%-24s %9s %9s %8s %8s %9s %9s %6s %8s %8s %6s\n", "scene", "triangles", "set-up", "parse", "BVH", "its CPU",
                "resident", "fps", "render", "bare", "budget");
    for (const Case& c : cases) {
        auto measured = in_child_process(
            [&] { return measure_scene(c.file, c.walk, options, options.portal_depths, pictures / (c.name + ".png")); });
        if (!measured) {
            std::fprintf(stderr, "%s: %s\n", c.file.c_str(), measured.error().c_str());
            std::filesystem::remove_all(work);
            return 1;
        }
        json row = measured.value();
        row["scene"] = c.name;
        row["generated"] = c.generated;
        std::printf("%-24s %9ld %7.0fms %6.0fms %6.0fms %7.0fms %7.0fMiB %6.1f %6.1fms %6.1fms %6.2f\n", c.name.c_str(),
                    row["triangles"].get<long>(), row["setup_ms"].get<double>(), row["parse_ms"].get<double>(),
                    row["bvh_ms"].get<double>(), row["setup_cpu_ms"].get<double>(), row["resident_kib"].get<double>() / 1024,
                    row["fps"].get<double>(),
                    row["render_ms_median"].get<double>(), row["bare_rays_ms_median"].get<double>(),
                    row["ray_budget_ratio"].get<double>());
        std::fflush(stdout);
        rows.push_back(row);
    }
    std::filesystem::remove_all(work);
    const json report = {{"date", utc_timestamp()},
                         {"machine", machine_description()},
                         {"command", "make bench-scale"},
                         {"size", std::to_string(options.width) + "x" + std::to_string(options.height)},
                         {"frames", options.frames},
                         {"scenes", rows}};
    std::ofstream(options.out) << report.dump(2) << '\n';
    std::filesystem::path md = options.out;
    std::ofstream(md.replace_extension(".md")) << markdown(report);
    write_plots(report, pictures);
    std::printf("wrote %s, %s and %s/\n", options.out.c_str(), md.c_str(), pictures.c_str());
    return 0;
}

}  // namespace bolyai
