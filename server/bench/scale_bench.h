// `bolyai bench-scale`: how set-up, frame time and memory grow with a scene's size and with
// portal depth. The big scenes are generated here (a terrain and UV spheres, written as OBJ files
// as a modeller would, with a portal and three shadowed lights) and loaded as any scene is; the
// Stanford bunny and Spot, meshes made elsewhere, are timed beside them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace bolyai {

struct ScaleBenchOptions {
    std::filesystem::path out = "bench/scale.json";  // beside it: scale.md and scale/ (plots, pictures)
    std::filesystem::path scenes = "scenes";         // the infinite tunnel and Spot's scene
    std::filesystem::path models = "../shared/models";  // the bunny; left out if missing
    std::vector<long> triangle_counts = {100, 1000, 10000, 100000, 1000000};
    std::vector<int> portal_depths = {1, 2, 4, 8, 16, 32, 64};
    int width = 800, height = 600;
    int frames = 30;  // per camera path
};

int run_scale_bench(const ScaleBenchOptions& options);

}  // namespace bolyai
