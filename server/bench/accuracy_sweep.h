// The parts of `bolyai bench-accuracy` (bench/accuracy.h): the sweep, which runs every setting in
// every view (accuracy.cpp), and what it says, the front, the converged bound, the table, the plot
// and the report (accuracy_report.cpp).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/accuracy.h"
#include "encode/jpeg.h"
#include "image/compare.h"
#include "image/image.h"
#include "render/camera.h"
#include "render/reference.h"
#include "render/renderer.h"

namespace bolyai::accuracy {

inline constexpr double kFrontSlack = 0.05;  // the "on the front or within 5% of it"
inline constexpr double kConvergedMinPsnr = 40;

// One point of the sweep: the server's defaults with one knob turned.
struct Setting {
    enum class Kind {
        Frame,       // Renderer::render, then the JPEG: what the server sends while the view moves
        Scalar,      // the reference renderer at the interactive limits, in float or double
        Refinement,  // the server's refinement, one sample per step, sent at powers of two and the
                     // last, which goes at the final quality with full-resolution chroma
    };
    std::string knob, label;
    double value = 0;
    Kind kind = Kind::Frame;
    RenderSettings render;  // width, height and shading are the view's
    int jpeg_quality = 80;  // of every frame but the refinement's last
    Precision precision = Precision::Float;
    int samples = 1;        // Refinement: the step whose image is measured
};

struct View {
    std::string scene_path, name;
    Camera camera;
    Shading shading = Shading::Phong;
};

// A scene's views, in the order the views file lists them.
struct SceneViews {
    std::string path;
    std::vector<View> views;
};

// What every setting showed in every view (index setting * views + view), and how long it took.
struct Sweep {
    std::size_t settings = 0, views = 0;
    std::vector<std::vector<double>> times;               // ms, one per repetition
    std::vector<ImageDifference> errors, render_errors;  // the decoded JPEG's and the image's before encoding
    std::vector<std::uint64_t> jpeg_hashes;
    std::vector<double> jpeg_kb;
    std::vector<Image8> converged_images;  // per view: the converged setting's image
    std::size_t at(std::size_t setting, std::size_t view) const { return setting * views + view; }
};

// A scene's sweep, over its views: each setting's point (the mean time, the PSNR of the mean
// squared error), whether it lies on the front, and how the default fares.
struct Verdicts {
    std::vector<TradeOff> points;
    std::vector<double> bad, render_psnr;  // the mean bad fraction; the PSNR before encoding
    // A setting that sends the very bytes the default sends (a crossing limit no path reaches) is
    // the default itself: its time differs only by noise, so it is left out of the front.
    std::vector<bool> twin, front;
    std::vector<std::size_t> beaters;  // settings faster than the default by the slack and as accurate
};

// The converged image, the refinement's last frame as sent, per view; and sent in other ways,
// for what the bound needs.
struct Converged {
    std::size_t setting;
    double min = std::numeric_limits<double>::infinity(), max = -min, render_min = min;
    std::size_t worst_view = 0;
    nlohmann::json by_view = nlohmann::json::object(), by_encoding = nlohmann::json::object();
    bool ok() const { return min >= kConvergedMinPsnr; }
};

// The worst converged view over all scenes so far.
struct Worst {
    double psnr_db = std::numeric_limits<double>::infinity();
    std::string view;
};

// The setting whose image is the converged one: the refinement's last.
std::size_t converged_setting(const std::vector<Setting>& settings, const AccuracyOptions& options);

// What the sweep says (accuracy_report.cpp).
double finite_db(double psnr_db);  // nlohmann writes infinity as null: a large number instead
std::string db_text(double psnr_db);
std::string chroma_name(bool full_chroma);
Verdicts judge(const Sweep& sweep);
Converged judge_converged(const Sweep& sweep, const SceneViews& scene, const std::vector<Image8>& references,
                          const std::vector<Setting>& settings, const AccuracyOptions& options, JpegEncoder& encoder);
std::string default_verdict(const std::vector<Setting>& settings, const Verdicts& verdicts);
std::string bound_verdict(double psnr_db);
// The scene's table on stdout, and its settings as JSON.
nlohmann::json report_settings(const std::string& id, const std::vector<Setting>& settings, const SceneViews& scene,
                               const Sweep& sweep, const Verdicts& verdicts);
std::string converged_views_text(const SceneViews& scene, const Sweep& sweep, const Converged& converged);
void write_scene_plot(const std::string& id, const std::vector<Setting>& settings, const SceneViews& scene, const Sweep& sweep,
                      const Verdicts& verdicts, const Converged& converged, const AccuracyOptions& options);
nlohmann::json scene_report(const std::string& id, int crossing_limit, const std::vector<Setting>& settings,
                            const SceneViews& scene, const nlohmann::json& settings_json, const Verdicts& verdicts,
                            const Converged& converged, const AccuracyOptions& options);
nlohmann::json full_report(const nlohmann::json& scenes, const Worst& worst, const AccuracyOptions& options);

}  // namespace bolyai::accuracy
