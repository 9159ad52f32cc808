// `bolyai bench`: frame rate of every scene along a scripted camera path, against a bare Embree
// loop tracing the same primary and shadow rays (the ray budget), written as a table and JSON.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bolyai {

struct BenchOptions {
    std::filesystem::path scenes = "scenes";
    std::filesystem::path out = "bench/results.json";
    std::vector<std::string> sizes = {"800x600", "1280x720"};
    int frames = 60;        // per path
    int jpeg_quality = 80;
    std::string only;       // a scene id to run alone, or empty
    bool streaming = true;  // also the server benchmarks (latency, several viewers, idle, memory)
    bool rendering = true;  // the scenes' camera paths (--no-rendering: the server benchmarks alone)
    std::filesystem::path web = "web/dist";
    double soak_seconds = 120;
    std::filesystem::path from;  // an earlier run's JSON: only write its tables and plots again
    std::filesystem::path frames_out;  // a folder: every frame rendered along the paths written there as PNG
};

int run_bench(const BenchOptions& options);

// Shared by the benchmarks' reports.
double median(std::vector<double> values);  // the upper median of an even count; 0 if empty
std::string machine_description();         // CPU model and hardware threads
std::string utc_timestamp();               // "2026-12-12 11:06 UTC"

}  // namespace bolyai
