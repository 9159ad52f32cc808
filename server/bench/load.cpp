#include "bench/load.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "bench/percentile.h"
#include "bench/server_process.h"
#include "bench/viewer.h"

namespace bolyai {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// What one viewer saw while measuring.
struct Tally {
    int frames = 0;
    std::size_t bytes = 0;
    std::vector<double> latencies_ms;  // input sent -> first frame showing it
};

// Turns are sent this often (the page sends accumulated input every 8 ms; a turn every 50 ms
// keeps every frame fresh without coming near the rate limit).
constexpr auto kTurnInterval = std::chrono::milliseconds(50);

// The scripted path of viewer `index`: W held from the start, turning steadily, so it walks a
// circle of its own size and every frame shows a new view.
void walk(Viewer& viewer, int index, const std::atomic<bool>& stop, const std::atomic<bool>& measuring, Tally& tally) {
    std::map<std::uint32_t, Clock::time_point> pending;  // input seq -> when it was sent
    viewer.input(json::array({{{"kind", "key"}, {"key", "w"}, {"down", true}}}));
    pending[viewer.seq()] = Clock::now();
    auto last_turn = Clock::now();
    const int turn_counts = 15 + 5 * index;
    while (!stop) {
        std::size_t bytes_before = viewer.bytes();
        if (auto header = viewer.frame(100)) {
            auto now = Clock::now();
            for (auto shown = pending.begin(); shown != pending.end() && shown->first <= header->last_input_seq;) {
                if (measuring) tally.latencies_ms.push_back(std::chrono::duration<double, std::milli>(now - shown->second).count());
                shown = pending.erase(shown);
            }
            if (measuring) {
                ++tally.frames;
                tally.bytes += viewer.bytes() - bytes_before;
            }
        }
        if (Clock::now() - last_turn >= kTurnInterval) {
            viewer.input(json::array({{{"kind", "mouse"}, {"dx", turn_counts}, {"dy", 0}}}));
            last_turn = Clock::now();
            pending[viewer.seq()] = last_turn;
        }
    }
}

// `count` viewers, each in a room of its own, walking for warm-up plus measured time.
json step(const ServerProcess& server, int count, int width, int height, const LoadOptions& options) {
    std::vector<std::unique_ptr<Viewer>> viewers;
    for (int v = 0; v < count; ++v)
        viewers.push_back(std::make_unique<Viewer>(server.port(), "load-" + std::to_string(v), width, height));
    std::vector<Tally> tallies(count);
    std::atomic<bool> stop{false}, measuring{false};
    std::vector<std::thread> threads;
    for (int v = 0; v < count; ++v)
        threads.emplace_back([&, v] { walk(*viewers[v], v, stop, measuring, tallies[v]); });
    std::this_thread::sleep_for(std::chrono::duration<double>(options.warmup_seconds));
    double cpu_before = server.cpu_seconds();
    auto start = Clock::now();
    measuring = true;
    std::this_thread::sleep_for(std::chrono::duration<double>(options.seconds));
    measuring = false;
    double elapsed = seconds_since(start);
    double cpu_seconds = server.cpu_seconds() - cpu_before;
    double cpu_percent = cpu_seconds / elapsed * 100;
    long resident = server.resident_kib();
    stop = true;
    for (auto& thread : threads) thread.join();

    json fps = json::array();
    double lowest = 1e9;
    std::size_t bytes = 0;
    int frames = 0;
    std::vector<double> latencies;
    int connected = 0;
    for (int v = 0; v < count; ++v) {
        double rate = tallies[v].frames / elapsed;
        fps.push_back(rate);
        lowest = std::min(lowest, rate);
        bytes += tallies[v].bytes;
        frames += tallies[v].frames;
        latencies.insert(latencies.end(), tallies[v].latencies_ms.begin(), tallies[v].latencies_ms.end());
        connected += viewers[v]->connected();
    }
    return {{"viewers", count},
            {"still_connected", connected},
            {"seconds", elapsed},
            {"fps", fps},
            {"min_fps", lowest},
            {"latency_samples", latencies.size()},
            {"latency_p50_ms", percentile(latencies, 0.5)},
            {"latency_p99_ms", percentile(latencies, 0.99)},
            {"server_cpu_percent", cpu_percent},
            {"server_cpu_percent_per_viewer", cpu_percent / count},
            // Less disturbed by other load on the machine than the frame rate: the server's CPU
            // time per frame sent, and so the cores one viewer needs at the wanted rate.
            {"server_cpu_ms_per_frame", frames ? cpu_seconds * 1000 / frames : 0.0},
            {"cores_per_viewer_at_min_fps", frames ? cpu_seconds / frames * options.min_fps : 0.0},
            {"server_rss_kib", resident},
            {"bytes_per_second", bytes / elapsed},
            {"bytes_per_second_per_viewer", bytes / elapsed / count},
            {"kib_per_frame", frames ? double(bytes) / frames / 1024 : 0.0},
            {"sustained", connected == count && lowest >= options.min_fps}};
}

std::unique_ptr<ServerProcess> start_server(const LoadOptions& options, int width, int height, int quality) {
    std::vector<std::string> arguments = {"--scenes", options.scenes.string(), "--web", options.web.string(),
                                          "--default-scene", options.scene, "--max-width", std::to_string(width),
                                          "--max-height", std::to_string(height), "--jpeg-quality", std::to_string(quality),
                                          // every viewer comes from 127.0.0.1
                                          "--max-connections-per-address", std::to_string(options.max_viewers + 8)};
    auto server = std::make_unique<ServerProcess>("/proc/self/exe", free_loopback_port(), arguments);
    if (http_get(server->port(), "/healthz").find("200 OK") == std::string::npos) return nullptr;
    return server;
}

void print_step(const char* label, const json& result) {
    std::printf("%s %2d viewer(s): fps min %5.1f  latency p50 %6.1f ms p99 %6.1f ms  server CPU %5.1f%% (%.1f ms/frame)  "
                "RSS %ld KiB  %7.0f KiB/s (%.1f KiB/frame)%s\n",
                label, result["viewers"].get<int>(), result["min_fps"].get<double>(), result["latency_p50_ms"].get<double>(),
                result["latency_p99_ms"].get<double>(), result["server_cpu_percent"].get<double>(),
                result["server_cpu_ms_per_frame"].get<double>(), result["server_rss_kib"].get<long>(),
                result["bytes_per_second"].get<double>() / 1024, result["kib_per_frame"].get<double>(),
                result["sustained"].get<bool>() ? "" : "  (below the wanted rate)");
    std::fflush(stdout);
}

}  // namespace

int run_load(const LoadOptions& options) {
    const int width = options.width, height = options.height;
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    json steps = json::array();
    int sustained = 0;
    {
        auto server = start_server(options, width, height, options.jpeg_quality);
        if (!server) {
            std::fprintf(stderr, "load: the server did not start (scenes %s, web %s)\n", options.scenes.c_str(), options.web.c_str());
            return 1;
        }
        for (int count = 1; count <= options.max_viewers; ++count) {
            json result = step(*server, count, width, height, options);
            print_step("step", result);
            steps.push_back(result);
            if (!result["sustained"].get<bool>()) break;
            sustained = count;
        }
    }
    json qualities = json::array();
    for (int quality : options.qualities) {
        auto server = start_server(options, width, height, quality);
        if (!server) return 1;
        json result = step(*server, 1, width, height, options);
        result["jpeg_quality"] = quality;
        std::printf("quality %3d: ", quality);
        print_step("", result);
        qualities.push_back(result);
    }
    json report = {{"date", utc_timestamp()},
                   {"machine", machine_description()},
                   {"command", "make load"},
                   {"scene", options.scene},
                   {"size", size},
                   {"jpeg_quality", options.jpeg_quality},
                   {"min_fps", options.min_fps},
                   {"warmup_seconds", options.warmup_seconds},
                   {"seconds_per_step", options.seconds},
                   {"steps", steps},
                   {"sustained_viewers", sustained},
                   {"qualities_one_viewer", qualities}};
    std::printf("one instance sustains %d viewer(s) at %s and >= %.0f fps each\n", sustained, size.c_str(), options.min_fps);
    if (!options.out.parent_path().empty()) std::filesystem::create_directories(options.out.parent_path());
    std::ofstream(options.out) << report.dump(2) << "\n";
    std::printf("wrote %s\n", options.out.c_str());
    return 0;
}

}  // namespace bolyai
