#include "bench/bench.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/ray_budget.h"
#include "bench/stream_bench.h"
#include "bench/svg_plot.h"
#include "encode/jpeg.h"
#include "image/image.h"
#include "stream/scene_catalog.h"

namespace bolyai {
namespace {

// Each scene's path: the camera moves in a straight line from..to, looking through its element.
struct CameraPath {
    const char* scene;
    glm::dvec3 from, to;
    double yaw_deg;
};

const CameraPath kPaths[] = {
    {"1-3d-portal", {-150, 0, 700}, {-150, 0, 300}, 0},
    {"2-simple-portal", {0, 0, 0}, {0, 0, -300}, 0},
    {"3-infinite-tunnel", {0, 0, 0}, {0, 0, -600}, 0},
    {"4-compressed-tunnel", {650, 0, 400}, {650, 0, -300}, 0},
    {"5-expanded-tunnel", {650, 0, 400}, {650, 0, -300}, 0},
    {"6-shrinking-tunnel", {650, 0, 400}, {650, 0, -200}, 0},
    {"7-rotating-tunnel", {650, 0, 400}, {650, 0, -300}, 0},
    {"8-rotating-tunnel-2", {750, 0, 400}, {750, 0, -300}, 0},
    {"door-onto-ceiling", {0, 0, 300}, {0, 0, -300}, 0},
    {"small-door-giant-room", {0, 0, 400}, {0, 0, -200}, 0},
    {"bigger-inside", {0, 0, 400}, {0, 0, -500}, 0},
};

// The thesis' renderer, 200-290 ms per 800x600 frame on this machine: the middle of that range.
constexpr double kSeedFrameMs = 245;

Camera camera_on(const CameraPath& path, const Scene& scene, int frame, int frames) {
    Camera camera;
    double t = frames > 1 ? double(frame) / (frames - 1) : 0;
    camera.position = path.from + (path.to - path.from) * t - scene.anchor;
    camera.orientation = orientation_from_yaw_pitch(path.yaw_deg, 0);
    camera.fov_deg = scene.fov_deg;
    return camera;
}

// The other three of four viewers walking together, as the streaming part's four-viewer walk has
// them: avatars ahead of the camera, in view and in the way of some of its rays (through its
// elements too).
std::vector<Avatar> viewers_ahead(const Camera& camera, const Scene& scene) {
    const double r = scene.body_radius;
    const glm::dvec3 in_camera_space[] = {{-3 * r, 0, -8 * r}, {4 * r, 0, -14 * r}, {0, 0, -24 * r}};
    std::vector<Avatar> avatars;
    for (const glm::dvec3& offset : in_camera_space)
        avatars.push_back({glm::vec3(camera.position + camera.orientation * offset), float(r)});
    return avatars;
}

}  // namespace

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0 : values[values.size() / 2];
}

std::string machine_description() {
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line, model = "unknown CPU";
    while (std::getline(cpuinfo, line))
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " threads";
}

namespace {

// The plots of one run, beside its JSON: frame rates, the ray budget, the kernel variants, the
// latency distribution and the several viewers' rates.
void write_plots(const nlohmann::json& results, const nlohmann::json& streaming, const std::filesystem::path& folder) {
    std::filesystem::create_directories(folder);
    std::vector<std::string> scenes, sizes;
    for (const auto& r : results) {
        if (std::find(scenes.begin(), scenes.end(), r["scene"]) == scenes.end()) scenes.push_back(r["scene"]);
        if (std::find(sizes.begin(), sizes.end(), r["size"]) == sizes.end()) sizes.push_back(r["size"]);
    }
    auto per_size = [&](const char* field) {
        std::vector<std::vector<double>> values(sizes.size(), std::vector<double>(scenes.size(), 0));
        for (const auto& r : results) {
            auto s = std::find(sizes.begin(), sizes.end(), r["size"]) - sizes.begin();
            auto g = std::find(scenes.begin(), scenes.end(), r["scene"]) - scenes.begin();
            values[s][g] = r[field].get<double>();
        }
        return values;
    };
    auto write = [&](const char* name, const std::string& svg) { std::ofstream(folder / name) << svg; };
    write("fps.svg", svg_bars({"Frames per second, render + JPEG encode (median)", "fps", scenes, sizes, per_size("fps"),
                               {{60, "target 800x600"}, {30, "target 1280x720"}}}));
    write("ray-budget.svg", svg_bars({"Render time over the bare Embree loop of the same rays (median)", "ratio", scenes, sizes,
                                      per_size("ray_budget_ratio"), {{1.25, "target"}}}));
    std::vector<std::vector<double>> variants(4, std::vector<double>(scenes.size(), 0));
    for (const auto& r : results) {
        if (r["size"] != sizes.front()) continue;
        auto g = std::find(scenes.begin(), scenes.end(), r["scene"]) - scenes.begin();
        variants[0][g] = r["render_ms_median"], variants[1][g] = r["general_kernel_ms_median"];
        variants[2][g] = r["exact_shadows_ms_median"];
        variants[3][g] = r.value("among_viewers_ms_median", 0.0);
    }
    write("kernels.svg", svg_bars({"Render time at " + sizes.front() + ": the scene's kernel, the general one, no shadow cache",
                                   "ms", scenes,
                                   {"specialised + cache", "general + cache", "specialised, exact shadows", "three viewers in view"},
                                   variants, {}}));
    if (streaming.contains("latency_one_viewer_800x600")) {
        constexpr double kBucketMs = 5;
        std::vector<std::string> buckets;
        std::vector<double> counts;
        for (double latency : streaming["latency_one_viewer_800x600"]["latencies_ms"]) {
            auto bucket = std::size_t(latency / kBucketMs);
            if (bucket >= counts.size()) counts.resize(bucket + 1, 0);
            counts[bucket] += 1;
        }
        for (std::size_t b = 0; b < counts.size(); ++b)
            buckets.push_back(std::to_string(int(b * kBucketMs)) + "-" + std::to_string(int((b + 1) * kBucketMs)) + " ms");
        write("latency.svg", svg_bars({"Input sent to first frame showing it, one viewer at 800x600", "samples", buckets,
                                       {"samples"}, {counts}, {}}));
    }
    if (streaming.contains("four_viewers_800x600")) {
        std::vector<std::string> viewers;
        std::vector<double> fps = streaming["four_viewers_800x600"]["fps"];
        for (std::size_t v = 0; v < fps.size(); ++v) viewers.push_back("viewer " + std::to_string(v + 1));
        write("viewers.svg", svg_bars({"Four viewers walking at 800x600 in one room", "fps", viewers, {"fps"}, {fps},
                                       {{15, "target"}}}));
    }
}

}  // namespace

namespace {

// The README's tables, as this run measured them.
std::string markdown_tables(const nlohmann::json& report) {
    char line[512];
    std::string md = "Measured " + report["date"].get<std::string>() + " on " + report["machine"].get<std::string>() +
                     " with `" + report["command"].get<std::string>() + "` (medians):\n\n";
    md += "| scene | size | fps | render | encode | general kernel | exact shadows | 3 viewers in view | bare rays | ray budget | CPU ratio | vs seed |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : report["results"]) {
        std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.1f ms | %.2f | %.2f | %.0fx |\n",
                      r["scene"].get<std::string>().c_str(), r["size"].get<std::string>().c_str(), r["fps"].get<double>(),
                      r["render_ms_median"].get<double>(), r["encode_ms_median"].get<double>(),
                      r["general_kernel_ms_median"].get<double>(), r["exact_shadows_ms_median"].get<double>(),
                      r.value("among_viewers_ms_median", 0.0),
                      r["bare_rays_ms_median"].get<double>(), r["ray_budget_ratio"].get<double>(),
                      r["ray_budget_cpu_ratio"].get<double>(), r["seed_speedup"].get<double>());
        md += line;
    }
    const auto& s = report["streaming"];
    if (s.is_object() && s.contains("latency_one_viewer_800x600")) {
        const auto& latency = s["latency_one_viewer_800x600"];
        const auto& four = s["four_viewers_800x600"];
        const auto& idle = s["eight_idle_viewers"];
        const auto& memory = s["memory_four_viewers"];
        std::vector<double> fps = four["fps"];
        md += "\n| streaming measurement | value |\n|---|---|\n";
        if (s.contains("machine_stalls")) {
            const auto& stalls = s["machine_stalls"];
            std::snprintf(line, sizeof line,
                          "| this machine, server idle: one thread computing for %.0f s, stalls over 10 ms | %.1f per second, %.1f%% of the time, longest %.0f ms |\n",
                          stalls["seconds"].get<double>(), stalls["stalls_per_second"].get<double>(),
                          stalls["time_lost_percent"].get<double>(), stalls["longest_ms"].get<double>());
            md += line;
        }
        std::snprintf(line, sizeof line, "| input event sent -> first frame showing it, one viewer at 800x600 | p50 %.1f ms, p99 %.1f ms (%d samples) |\n",
                      latency["p50_ms"].get<double>(), latency["p99_ms"].get<double>(), latency["samples"].get<int>());
        md += line;
        std::snprintf(line, sizeof line, "| four viewers walking at 800x600 in one room | %.1f-%.1f fps each, max/min %.2f |\n",
                      *std::min_element(fps.begin(), fps.end()), *std::max_element(fps.begin(), fps.end()),
                      four["max_over_min"].get<double>());
        md += line;
        if (four.contains("frame_render_ms_median")) {
            std::snprintf(line, sizeof line, "| ... each of their frames, as the server timed it (median) | render %.1f ms, encode %.1f ms |\n",
                          four["frame_render_ms_median"].get<double>(), four["frame_encode_ms_median"].get<double>());
            md += line;
        }
        std::snprintf(line, sizeof line, "| eight viewers standing still (after refinement) | %d frames sent, server CPU %.1f%% |\n",
                      idle["frames_while_still"].get<int>(), idle["server_cpu_percent"].get<double>());
        md += line;
        std::snprintf(line, sizeof line, "| four viewers walking %.0f s: resident memory after the first minute -> end | %ld KiB -> %ld KiB (%.2f%%) |\n",
                      memory["seconds"].get<double>(), memory["rss_kib_after_first_minute"].get<long>(),
                      memory["rss_kib_end"].get<long>(), memory["rss_growth_percent"].get<double>());
        md += line;
    }
    return md;
}

// Beside the JSON: the tables as Markdown (.md, for the README) and the plots (performance/).
void write_reports(const nlohmann::json& report, std::filesystem::path json_path) {
    write_plots(report["results"], report["streaming"], json_path.parent_path() / "performance");
    std::ofstream(json_path.replace_extension(".md")) << markdown_tables(report);
    std::printf("wrote %s and %s\n", json_path.c_str(), (json_path.parent_path() / "performance").c_str());
}

}  // namespace

std::string utc_timestamp() {
    std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    return date;
}

namespace {

// One path at one size, frame by frame: each variant's time, and the JPEG's size.
struct PathTimes {
    std::vector<double> render_ms, render_cpu_ms, encode_ms, general_ms, exact_ms, among_viewers_ms, bare_ms, bare_cpu_ms,
        kilobytes;
};

Expected<PathTimes> time_path(const CameraPath& path, const LoadedScene& scene, const std::string& size,
                              const BenchOptions& options, JpegEncoder& encoder, std::vector<std::uint8_t>& jpeg) {
    int width = 0, height = 0;
    char x;
    std::istringstream(size) >> width >> x >> height;
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    RenderSettings general = settings, exact = settings;
    general.specialised_kernel = false;
    exact.cached_shadows = false;
    PathTimes times;
    for (int frame = 0; frame < options.frames; ++frame) {
        Camera camera = camera_on(path, scene.world.scene, frame, options.frames);
        // Side by side, frame by frame: the machine's noise hits every variant alike.
        Image8 image, among_viewers_image;
        Timing render = timed([&] { image = scene.renderer.render(camera, settings); });
        Timing encode = timed([&] {
            jpeg.clear();
            encoder.encode(image, options.jpeg_quality, jpeg);
        });
        Timing general_render = timed([&] { scene.renderer.render(camera, general); });
        Timing exact_render = timed([&] { scene.renderer.render(camera, exact); });
        const std::vector<Avatar> viewers = viewers_ahead(camera, scene.world.scene);
        Timing among_viewers = timed([&] { among_viewers_image = scene.renderer.render(camera, settings, viewers); });
        Timing bare = timed([&] { trace_bare_rays(scene.world, camera, width, height); });
        if (!options.frames_out.empty()) {
            const std::string name = std::string(path.scene) + "-" + size + "-" + std::to_string(frame);
            for (const auto& [file, written_image] : {std::pair{name + ".png", &image}, {name + "-viewers.png", &among_viewers_image}})
                if (auto written = write_image(options.frames_out / file, *written_image); !written) return Error{written.error()};
        }
        times.render_ms.push_back(render.wall_ms);
        times.render_cpu_ms.push_back(render.cpu_ms);
        times.encode_ms.push_back(encode.wall_ms);
        times.general_ms.push_back(general_render.wall_ms);
        times.exact_ms.push_back(exact_render.wall_ms);
        times.among_viewers_ms.push_back(among_viewers.wall_ms);
        times.bare_ms.push_back(bare.wall_ms);
        times.bare_cpu_ms.push_back(bare.cpu_ms);
        times.kilobytes.push_back(double(jpeg.size()) / 1024.0);
    }
    return times;
}

// The path's row of the table on stdout, and its medians as JSON.
nlohmann::json path_result(const CameraPath& path, const std::string& size, const PathTimes& times,
                           const Renderer::KernelFeatures& features, const BenchOptions& options) {
    double render = median(times.render_ms), encode = median(times.encode_ms), bare = median(times.bare_ms);
    double fps = 1000 / (render + encode);
    double cpu_ratio = median(times.render_cpu_ms) / median(times.bare_cpu_ms);
    // The thesis' own renderer took 200-290 ms a frame at 800x600 on this machine (issue #5).
    double seed_speedup = kSeedFrameMs / (render + encode);
    std::printf("%-22s %-8s %5.1fms %5.1fms %6.1f %5.1fms %5.1fms %5.1fms %5.1fms %6.2f %7.2f %5.0fx %6.1f\n", path.scene,
                size.c_str(), render, encode, fps, median(times.general_ms), median(times.exact_ms),
                median(times.among_viewers_ms), bare, render / bare, cpu_ratio, seed_speedup, median(times.kilobytes));
    std::fflush(stdout);
    return {{"scene", path.scene},
            {"size", size},
            {"frames", options.frames},
            {"kernel", {{"textures", features.textures}, {"specular", features.specular}, {"elements", features.elements}}},
            {"render_ms_median", render},
            {"render_cpu_ms_median", median(times.render_cpu_ms)},
            {"encode_ms_median", encode},
            {"fps", fps},
            {"general_kernel_ms_median", median(times.general_ms)},
            {"exact_shadows_ms_median", median(times.exact_ms)},
            {"among_viewers_ms_median", median(times.among_viewers_ms)},
            {"bare_rays_ms_median", bare},
            {"bare_rays_cpu_ms_median", median(times.bare_cpu_ms)},
            {"ray_budget_ratio", render / bare},
            {"ray_budget_cpu_ratio", cpu_ratio},
            {"seed_speedup", seed_speedup},
            {"jpeg_kb_median", median(times.kilobytes)}};
}

// Every path at every size, as a JSON array of their results.
Expected<nlohmann::json> time_paths(const BenchOptions& options) {
    auto catalog = SceneCatalog::scan(options.scenes);
    if (!catalog) return Error{catalog.error()};
    nlohmann::json results = nlohmann::json::array();
    JpegEncoder encoder;
    std::vector<std::uint8_t> jpeg;
    std::printf("%-22s %-8s %7s %7s %6s %7s %7s %7s %7s %6s %7s %6s %6s\n", "scene", "size", "render", "encode", "fps",
                "general", "exact", "viewers", "bare", "budget", "cpu", "seed", "kB");
    for (const CameraPath& path : kPaths) {
        if (!options.only.empty() && options.only != path.scene) continue;
        auto loaded = catalog->load(path.scene);
        if (!loaded) return Error{loaded.error()};
        const LoadedScene& scene = *loaded.value();
        for (const std::string& size : options.sizes) {
            auto times = time_path(path, scene, size, options, encoder, jpeg);
            if (!times) return Error{times.error()};
            results.push_back(path_result(path, size, times.value(), scene.renderer.scene_features(), options));
        }
    }
    return results;
}

}  // namespace

int run_bench(const BenchOptions& options) {
    if (!options.from.empty()) {
        std::ifstream file(options.from);
        nlohmann::json report = nlohmann::json::parse(file, nullptr, false);
        if (report.is_discarded() || !report.contains("results")) {
            std::fprintf(stderr, "%s: expected the JSON `bolyai bench` writes\n", options.from.c_str());
            return 1;
        }
        write_reports(report, options.from);
        return 0;
    }
    if (!options.frames_out.empty()) {
        std::error_code error;
        std::filesystem::create_directories(options.frames_out, error);
        if (error) {
            std::fprintf(stderr, "%s: %s\n", options.frames_out.string().c_str(), error.message().c_str());
            return 1;
        }
    }
    auto results = time_paths(options);
    if (!results) {
        std::fprintf(stderr, "%s\n", results.error().c_str());
        return 1;
    }
    nlohmann::json streaming;
    if (options.streaming && options.only.empty()) {
        StreamBenchOptions stream_options;
        stream_options.scenes = options.scenes;
        stream_options.web = options.web;
        stream_options.soak_seconds = options.soak_seconds;
        streaming = run_stream_bench(stream_options);
    }
    nlohmann::json report = {{"date", utc_timestamp()},
                             {"machine", machine_description()},
                             {"command", "make bench"},
                             {"jpeg_quality", options.jpeg_quality},
                             {"results", results.value()},
                             {"streaming", streaming}};
    std::filesystem::create_directories(options.out.parent_path());
    std::ofstream(options.out) << report.dump(2) << "\n";
    write_reports(report, options.out);
    std::printf("wrote %s\n", options.out.c_str());
    return 0;
}

}  // namespace bolyai
