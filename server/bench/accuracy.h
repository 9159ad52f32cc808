// `bolyai bench-accuracy`: run time against error. Every quality knob of the interactive renderer
// (resolution scale, samples per pixel, crossing limit, float or double transport, JPEG quality,
// progressive refinement steps) is swept one at a time from the server's defaults, for fixed views
// of every scene; each setting's time per image (median of interleaved repetitions) is set against
// its error (PSNR and bad-pixel fraction, image/compare.h) on the decoded JPEG a viewer would see,
// measured against the reference (render/reference.h). The converged image, the refinement's last
// frame as the server sends it, is held to 40 dB in every view. Writes a JSON report and one SVG
// plot per scene with the Pareto front marked, the default highlighted and the converged PSNR per
// view.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "stream/frame_policy.h"

namespace bolyai {

struct AccuracyOptions {
    // The fixed views (tests/references/views.json format); scene paths relative to the working directory.
    std::filesystem::path views = "tests/references/views.json";
    std::filesystem::path out = "bench/accuracy.json";
    std::filesystem::path plots = "bench/accuracy";             // <scene>.svg
    std::filesystem::path cache = "build/accuracy-references";  // references, reused while the executable is unchanged
    int width = 400, height = 300;                              // of references and sweep alike
    int reference_samples = 128;
    int repetitions = 5;                                        // timed runs of every setting, round-robin
    int jpeg_quality = FramePolicy{}.jpeg_quality;              // the server's defaults
    int final_jpeg_quality = FramePolicy{}.final_jpeg_quality;  // of the converged frame, 4:4:4
    int refine_samples = FramePolicy{}.refine_samples;
    std::string only;                                           // one scene (file stem), or empty: all
    bool fresh = false;                                         // render references again even if cached
};

int run_accuracy_bench(const AccuracyOptions& options);

struct TradeOff {
    double time_ms, psnr_db;
};

// For each point: whether it is on the Pareto front, that is, no other point is at least as fast
// and at least as accurate and strictly better in one of the two.
std::vector<bool> pareto_front(std::span<const TradeOff> points);

// The points at least `slack` faster (time * (1 + slack) <= the point's) and at least as accurate:
// a point with none lies on the front or within that fraction of it.
std::vector<std::size_t> faster_and_as_accurate(const TradeOff& point, std::span<const TradeOff> points, double slack);

}  // namespace bolyai
