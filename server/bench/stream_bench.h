// The streaming half of `bolyai bench`: a server of our own on loopback and headless viewers
// speaking the real protocol: input-to-frame latency, several viewers walking at once, idle
// viewers, memory over time. Every loop is bounded in time and count and targets 127.0.0.1.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace bolyai {

struct StreamBenchOptions {
    std::filesystem::path scenes = "scenes";
    std::filesystem::path web = "web/dist";
    int latency_samples = 200;
    double walk_seconds = 10;
    double soak_seconds = 120;  // the 10 minutes: --soak 600
};

nlohmann::json run_stream_bench(const StreamBenchOptions& options);

}  // namespace bolyai
