#include "bench/stream_bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <thread>

#include "bench/percentile.h"
#include "bench/server_process.h"
#include "bench/viewer.h"
#include "bench/ws_client.h"
#include "net/protocol.h"

namespace bolyai {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

json measure_latency(const ServerProcess& server, int samples) {
    Viewer viewer(server.port(), "bench-latency", 800, 600);
    while (viewer.frame(3000)) {  // the first frame and its refinements, until it falls silent
    }
    std::vector<double> latencies;
    for (int i = 0; i < samples; ++i) {
        viewer.input(json::array({{{"kind", "mouse"}, {"dx", i % 2 ? 3 : -3}, {"dy", 0}}}));
        auto sent = Clock::now();
        std::uint32_t seq = viewer.seq();
        while (auto header = viewer.frame(2000))
            if (header->last_input_seq >= seq) {
                latencies.push_back(seconds_since(sent) * 1000);
                break;
            }
        while (viewer.frame(60)) {  // let refinement of that view drain before the next input
        }
    }
    return {{"samples", latencies.size()},
            {"p50_ms", percentile(latencies, 0.5)},
            {"p99_ms", percentile(latencies, 0.99)},
            {"latencies_ms", latencies}};
}

// Viewers in one room walking in circles (W held, turning), for the given time.
json walk(const ServerProcess& server, int viewers, double seconds, const char* room, bool track_memory) {
    std::vector<std::unique_ptr<Viewer>> clients;
    for (int v = 0; v < viewers; ++v) clients.push_back(std::make_unique<Viewer>(server.port(), room, 800, 600));
    std::vector<int> frames(viewers, 0);
    std::vector<std::vector<double>> render_ms(viewers), encode_ms(viewers);  // as the server timed each frame
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    auto start = Clock::now();
    for (int v = 0; v < viewers; ++v)
        threads.emplace_back([&, v] {
            Viewer& viewer = *clients[v];
            viewer.input(json::array({{{"kind", "key"}, {"key", "w"}, {"down", true}}}));
            auto last_turn = Clock::now();
            while (!stop) {
                if (auto header = viewer.frame(500)) {
                    ++frames[v];
                    render_ms[v].push_back(header->render_us / 1000.0);
                    encode_ms[v].push_back(header->encode_us / 1000.0);
                }
                if (seconds_since(last_turn) > 0.05) {
                    viewer.input(json::array({{{"kind", "mouse"}, {"dx", 20}, {"dy", 0}}}));
                    last_turn = Clock::now();
                }
            }
        });
    long memory_after_first_minute = -1;
    while (seconds_since(start) < seconds) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        if (track_memory && memory_after_first_minute < 0 && seconds_since(start) >= std::min(60.0, seconds / 2))
            memory_after_first_minute = server.resident_kib();
    }
    long memory_end = server.resident_kib();
    stop = true;
    for (auto& t : threads) t.join();
    double elapsed = seconds_since(start);
    json fps = json::array();
    double lowest = 1e9, highest = 0;
    for (int f : frames) {
        fps.push_back(f / elapsed);
        lowest = std::min(lowest, f / elapsed);
        highest = std::max(highest, f / elapsed);
    }
    auto all = [](const std::vector<std::vector<double>>& per_viewer) {
        std::vector<double> joined;
        for (const auto& times : per_viewer) joined.insert(joined.end(), times.begin(), times.end());
        return joined;
    };
    json result = {{"viewers", viewers},
                   {"seconds", elapsed},
                   {"fps", fps},
                   {"max_over_min", lowest > 0 ? highest / lowest : 0},
                   {"frame_render_ms_median", percentile(all(render_ms), 0.5)},
                   {"frame_encode_ms_median", percentile(all(encode_ms), 0.5)}};
    if (track_memory) {
        result["rss_kib_after_first_minute"] = memory_after_first_minute;
        result["rss_kib_end"] = memory_end;
        result["rss_growth_percent"] = 100.0 * double(memory_end - memory_after_first_minute) / double(memory_after_first_minute);
    }
    return result;
}

json idle(const ServerProcess& server, int viewers, double settle_limit_seconds, double measure_seconds) {
    std::vector<std::unique_ptr<Viewer>> clients;
    for (int v = 0; v < viewers; ++v) clients.push_back(std::make_unique<Viewer>(server.port(), "bench-idle", 800, 600));
    std::vector<bool> converged(clients.size(), false);
    auto drain = [&](double seconds, bool until_converged) {
        int frames = 0;
        auto start = Clock::now();
        while (seconds_since(start) < seconds) {
            for (std::size_t v = 0; v < clients.size(); ++v)
                while (auto header = clients[v]->frame(5)) {
                    ++frames;
                    converged[v] = converged[v] || (header->flags & protocol::kFlagFinal);
                }
            if (until_converged && std::all_of(converged.begin(), converged.end(), [](bool c) { return c; })) break;
        }
        return frames;
    };
    drain(settle_limit_seconds, true);  // first frames and their refinement, to each one's final frame
    double cpu_before = server.cpu_seconds();
    auto start = Clock::now();
    int frames = drain(measure_seconds, false);
    double cpu = (server.cpu_seconds() - cpu_before) / seconds_since(start) * 100;
    return {{"viewers", viewers}, {"frames_while_still", frames}, {"server_cpu_percent", cpu}};
}

// Auto quality over a link the viewer throttles by reading slowly: one 800x600 viewer turning
// (every frame fresh, as while walking), first unthrottled, then at 2 Mbit/s, then unthrottled
// again: frames per second, bytes per second and the quality the server chose in each phase,
// and how long quality took to come down and to come back.
json measure_throttled_link(const ServerProcess& server) {
    constexpr double kCap = 2e6 / 8;
    WsClient client(server.port(), "/ws?room=bench-auto", "", nullptr, 32 * 1024);
    client.send_text(R"({"type": "hello", "protocol": 1, "client": "bolyai-bench"})");
    client.send_text(R"({"type": "join", "room": "bench-auto"})");
    client.send_text(R"({"type": "view", "width": 800, "height": 600})");
    client.send_text(R"({"type": "settings", "quality": "auto"})");
    std::uint32_t seq = 0;
    json stats;
    // Runs for `seconds` (or until `done(stats)`); frames, bytes and time of what came.
    auto phase = [&](double seconds, auto done) {
        int frames = 0;
        double bytes = 0;
        auto start = Clock::now();
        while (seconds_since(start) < seconds) {
            client.send_text(json{{"type", "input"}, {"seq", ++seq}, {"events", {{{"kind", "mouse"}, {"dx", 3}, {"dy", 0}}}}}.dump());
            auto message = client.receive(1000);
            if (!message) continue;
            if (message->opcode == 2) {
                auto header = protocol::decode_frame_header(message->data);
                if (!header) continue;
                ++frames;
                bytes += double(message->data.size());
                client.send_text(json{{"type", "ack"}, {"frame", header->frame_id}}.dump());
            } else if (message->opcode == 1) {
                json parsed = json::parse(message->data, nullptr, false);
                if (parsed.value("type", "") == "stats") {
                    stats = parsed;
                    if (done(stats)) break;
                }
            }
        }
        double elapsed = seconds_since(start);
        return json{{"seconds", elapsed},
                    {"fps", frames / elapsed},
                    {"bytes_per_second", bytes / elapsed},
                    {"frame_bytes_mean", frames ? bytes / frames : 0.0},
                    {"render_scale", stats.value("render_scale", 0.0)},
                    {"jpeg_quality", stats.value("jpeg_quality", 0)},
                    {"link_bytes_per_second", stats.value("link_bytes_per_second", 0.0)}};
    };
    auto never = [](const json&) { return false; };
    auto lowered = [](const json& s) { return s.value("render_scale", 1.0) < 1; };
    auto defaults = [](const json& s) { return s.value("render_scale", 0.0) == 1.0 && s.value("jpeg_quality", 0) == 80; };
    json result;
    result["cap_bytes_per_second"] = kCap;
    result["unthrottled"] = phase(4, never);
    client.limit_reading(kCap);
    result["seconds_to_lower"] = phase(20, lowered)["seconds"];
    result["throttled"] = phase(6, never);
    client.limit_reading(0);
    result["seconds_to_recover"] = phase(20, defaults)["seconds"];
    result["recovered"] = phase(4, never);
    return result;
}

// How often this machine takes the CPU away from a running thread: one thread computes in
// chunks of about half a millisecond, with the server idle, and every chunk that took over 10 ms
// was a stall. On a shared virtual machine the host does this, and any latency sample a stall
// falls into is that much longer, whatever the server does.
json measure_machine_stalls(double seconds) {
    constexpr double kStallMs = 10;
    std::vector<double> stalls_ms;
    int chunks = 0;
    volatile double sink = 0;
    auto start = Clock::now();
    while (seconds_since(start) < seconds) {
        auto chunk_start = Clock::now();
        for (int i = 0; i < 200000; ++i) sink = sink + i * 1e-9;  // about half a millisecond
        double ms = seconds_since(chunk_start) * 1000;
        ++chunks;
        if (ms > kStallMs) stalls_ms.push_back(ms);
    }
    double elapsed = seconds_since(start);
    double lost_ms = std::accumulate(stalls_ms.begin(), stalls_ms.end(), 0.0);
    return {{"seconds", elapsed},
            {"chunks", chunks},
            {"stalls_over_10ms", stalls_ms.size()},
            {"stalls_per_second", double(stalls_ms.size()) / elapsed},
            {"time_lost_percent", lost_ms / (elapsed * 1000) * 100},
            {"longest_ms", stalls_ms.empty() ? 0.0 : *std::max_element(stalls_ms.begin(), stalls_ms.end())}};
}

}  // namespace

nlohmann::json run_stream_bench(const StreamBenchOptions& options) {
    ServerProcess server("/proc/self/exe", free_loopback_port(),
                         {"--scenes", options.scenes.string(), "--web", options.web.string(), "--max-width", "800",
                          "--max-height", "600", "--max-connections-per-address", "64"});
    json result;
    std::printf("streaming: machine stalls ...\n");
    std::fflush(stdout);
    result["machine_stalls"] = measure_machine_stalls(10);
    std::printf("  %.1f stalls over 10 ms per second, %.1f%% of the time, longest %.0f ms\n",
                result["machine_stalls"]["stalls_per_second"].get<double>(),
                result["machine_stalls"]["time_lost_percent"].get<double>(),
                result["machine_stalls"]["longest_ms"].get<double>());
    std::printf("streaming: latency ...\n");
    std::fflush(stdout);
    result["latency_one_viewer_800x600"] = measure_latency(server, options.latency_samples);
    std::printf("  p50 %.1f ms, p99 %.1f ms\n", result["latency_one_viewer_800x600"]["p50_ms"].get<double>(),
                result["latency_one_viewer_800x600"]["p99_ms"].get<double>());
    std::printf("streaming: auto quality over a 2 Mbit/s link ...\n");
    std::fflush(stdout);
    json& link = result["auto_quality_800x600"] = measure_throttled_link(server);
    for (const char* phase : {"unthrottled", "throttled", "recovered"})
        std::printf("  %-11s %5.1f fps, %7.0f B/s, %6.0f B a frame, scale %.2f, quality %d\n", phase,
                    link[phase]["fps"].get<double>(), link[phase]["bytes_per_second"].get<double>(),
                    link[phase]["frame_bytes_mean"].get<double>(), link[phase]["render_scale"].get<double>(),
                    link[phase]["jpeg_quality"].get<int>());
    std::printf("  lowered after %.1f s, back to the defaults %.1f s after the link was\n",
                link["seconds_to_lower"].get<double>(), link["seconds_to_recover"].get<double>());
    std::printf("streaming: four viewers walking ...\n");
    std::fflush(stdout);
    result["four_viewers_800x600"] = walk(server, 4, options.walk_seconds, "bench-four", false);
    std::printf("  fps %s, max/min %.2f, a frame rendered in %.1f ms and encoded in %.1f ms (medians)\n",
                result["four_viewers_800x600"]["fps"].dump().c_str(), result["four_viewers_800x600"]["max_over_min"].get<double>(),
                result["four_viewers_800x600"]["frame_render_ms_median"].get<double>(),
                result["four_viewers_800x600"]["frame_encode_ms_median"].get<double>());
    std::printf("streaming: eight idle viewers ...\n");
    std::fflush(stdout);
    result["eight_idle_viewers"] = idle(server, 8, 60, 5);
    std::printf("  %d frames while still, server CPU %.2f%%\n", result["eight_idle_viewers"]["frames_while_still"].get<int>(),
                result["eight_idle_viewers"]["server_cpu_percent"].get<double>());
    std::printf("streaming: memory, four viewers walking for %.0f s ...\n", options.soak_seconds);
    std::fflush(stdout);
    result["memory_four_viewers"] = walk(server, 4, options.soak_seconds, "bench-soak", true);
    std::printf("  RSS %ld KiB -> %ld KiB (%.2f%%)\n", result["memory_four_viewers"]["rss_kib_after_first_minute"].get<long>(),
                result["memory_four_viewers"]["rss_kib_end"].get<long>(),
                result["memory_four_viewers"]["rss_growth_percent"].get<double>());
    return result;
}

}  // namespace bolyai
