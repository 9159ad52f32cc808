// `bolyai load`: how many viewers one instance sustains. Headless viewers speaking the real
// protocol (bench/viewer.h) walk scripted paths against a `bolyai serve` of its own on loopback;
// the number of viewers is stepped up until one of them falls below the wanted frame rate. Every
// step is bounded in time and viewers, and only 127.0.0.1 is ever contacted.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bolyai {

struct LoadOptions {
    std::filesystem::path scenes = "scenes";
    std::filesystem::path web = "web/dist";
    std::filesystem::path out = "bench/load.json";
    std::string scene = "1-3d-portal";
    int width = 800, height = 600;
    double min_fps = 20;          // what "sustained" means, for every viewer
    int max_viewers = 8;          // the step that stops the search even if all keep up
    double warmup_seconds = 3;    // first frames and scene loads, not measured
    double seconds = 10;          // measured per step
    int jpeg_quality = 80;        // for the viewer steps
    std::vector<int> qualities = {50, 70, 80, 90};  // one viewer each: bandwidth per quality
};

int run_load(const LoadOptions& options);

}  // namespace bolyai
