#include "bench/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/stream_bench.h"
#include "encode/jpeg.h"
#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "net/scene_catalog.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

using Clock = std::chrono::steady_clock;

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

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values.empty() ? 0 : values[values.size() / 2];
}

Camera camera_on(const CameraPath& path, const Scene& scene, int frame, int frames) {
    Camera camera;
    double t = frames > 1 ? double(frame) / (frames - 1) : 0;
    camera.position = path.from + (path.to - path.from) * t - scene.anchor;
    camera.orientation = orientation_from_yaw_pitch(path.yaw_deg, 0);
    camera.fov_deg = scene.fov_deg;
    return camera;
}

// The bare loop: the same primary rays (4x4 packets, coherent) and one shadow ray per light per
// hit (16 at a time), no shading, no textures, nothing written. What rendering costs at the least.
double bare_rays_ms(const LoadedScene& loaded, const Camera& camera, int width, int height) {
    const Scene& scene = loaded.world.scene;
    const float tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
    const glm::mat3 to_world = glm::mat3_cast(glm::quat(camera.orientation));
    const glm::vec3 origin(camera.position);
    const int blocks_x = (width + 3) / 4, blocks_y = (height + 3) / 4;
    constexpr int kBlocksPerTask = 16;  // several 4x4 blocks per grab of the shared counter
    const std::size_t tasks = (std::size_t(blocks_x) * blocks_y + kBlocksPerTask - 1) / kBlocksPerTask;
    auto start = Clock::now();
    ThreadPool::shared().parallel_for(tasks, [&](std::size_t task, unsigned) {
        RTCIntersectContext coherent, incoherent;
        rtcInitIntersectContext(&coherent);
        rtcInitIntersectContext(&incoherent);
        coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (std::size_t b = task * kBlocksPerTask; b < std::min((task + 1) * kBlocksPerTask, std::size_t(blocks_x) * blocks_y); ++b) {
            int bx = int(b % blocks_x) * 4, by = int(b / blocks_x) * 4;
            alignas(64) int valid[16];
            RTCRayHit16 packet;
            for (int i = 0; i < 16; ++i) {
                int x = bx + i % 4, y = by + i / 4;
                valid[i] = x < width && y < height ? -1 : 0;
                glm::vec3 d = glm::normalize(to_world * camera_ray_direction(x + 0.5f, y + 0.5f, width, height, tan_half_fov));
                set_packet_query(packet, i, origin, d, kLightMask);
            }
            rtcIntersect16(valid, loaded.world.rays.handle(), &coherent, &packet);
            for (const Light& light : scene.lights) {
                alignas(64) int shadow_valid[16];
                RTCRay16 shadows;
                for (int i = 0; i < 16; ++i) {
                    shadow_valid[i] = valid[i] && packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
                    glm::vec3 p = glm::vec3(packet.ray.org_x[i], packet.ray.org_y[i], packet.ray.org_z[i]) +
                                  packet.ray.tfar[i] * glm::vec3(packet.ray.dir_x[i], packet.ray.dir_y[i], packet.ray.dir_z[i]);
                    glm::vec3 n = glm::normalize(glm::vec3(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]));
                    glm::vec3 to_light = light.kind == Light::Kind::Distant ? -light.direction : glm::normalize(light.position - p);
                    float distance = light.kind == Light::Kind::Distant ? std::numeric_limits<float>::infinity()
                                                                        : glm::length(light.position - p);
                    set_packet_ray(shadows, i, offset_ray_origin(p, glm::dot(n, to_light) > 0 ? n : -n), to_light, distance,
                                   kSolidMask);
                }
                rtcOccluded16(shadow_valid, loaded.world.rays.handle(), &incoherent, &shadows);
            }
        }
    });
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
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

}  // namespace

int run_bench(const BenchOptions& options) {
    auto catalog = SceneCatalog::scan(options.scenes);
    if (!catalog) {
        std::fprintf(stderr, "%s\n", catalog.error().c_str());
        return 1;
    }
    nlohmann::json results = nlohmann::json::array();
    JpegEncoder encoder;
    std::vector<std::uint8_t> jpeg;
    std::printf("%-24s %-9s %8s %8s %8s %8s %8s %7s\n", "scene", "size", "render", "encode", "fps", "bare", "budget",
                "kB");
    for (const CameraPath& path : kPaths) {
        if (!options.only.empty() && options.only != path.scene) continue;
        auto loaded = catalog->load(path.scene);
        if (!loaded) {
            std::fprintf(stderr, "%s\n", loaded.error().c_str());
            return 1;
        }
        const LoadedScene& scene = *loaded.value();
        for (const std::string& size : options.sizes) {
            int width = 0, height = 0;
            char x;
            std::istringstream(size) >> width >> x >> height;
            RenderSettings settings;
            settings.width = width;
            settings.height = height;
            std::vector<double> render_ms, encode_ms, bare_ms, kilobytes;
            for (int frame = 0; frame < options.frames; ++frame) {
                Camera camera = camera_on(path, scene.world.scene, frame, options.frames);
                auto start = Clock::now();
                Image8 image = scene.renderer.render(camera, settings);
                auto rendered = Clock::now();
                jpeg.clear();
                encoder.encode(image, options.jpeg_quality, jpeg);
                auto encoded = Clock::now();
                render_ms.push_back(std::chrono::duration<double, std::milli>(rendered - start).count());
                encode_ms.push_back(std::chrono::duration<double, std::milli>(encoded - rendered).count());
                kilobytes.push_back(jpeg.size() / 1024.0);
                // Side by side in the same run: the machine's noise hits both alike.
                bare_ms.push_back(bare_rays_ms(scene, camera, width, height));
            }
            double render = median(render_ms), encode = median(encode_ms), bare = median(bare_ms);
            double fps = 1000 / (render + encode);
            std::printf("%-24s %-9s %6.1fms %6.1fms %8.1f %6.1fms %8.2f %7.1f\n", path.scene, size.c_str(), render, encode,
                        fps, bare, render / bare, median(kilobytes));
            std::fflush(stdout);
            results.push_back({{"scene", path.scene},
                               {"size", size},
                               {"frames", options.frames},
                               {"render_ms_median", render},
                               {"encode_ms_median", encode},
                               {"fps", fps},
                               {"bare_rays_ms_median", bare},
                               {"ray_budget_ratio", render / bare},
                               {"jpeg_kb_median", median(kilobytes)}});
        }
    }
    nlohmann::json streaming;
    if (options.streaming && options.only.empty()) {
        StreamBenchOptions stream_options;
        stream_options.scenes = options.scenes;
        stream_options.web = options.web;
        stream_options.soak_seconds = options.soak_seconds;
        streaming = run_stream_bench(stream_options);
    }
    std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    nlohmann::json report = {{"date", date},
                             {"machine", machine_description()},
                             {"command", "make bench"},
                             {"jpeg_quality", options.jpeg_quality},
                             {"results", results},
                             {"streaming", streaming}};
    std::filesystem::create_directories(options.out.parent_path());
    std::ofstream(options.out) << report.dump(2) << "\n";
    std::printf("wrote %s\n", options.out.c_str());
    return 0;
}

}  // namespace bolyai
