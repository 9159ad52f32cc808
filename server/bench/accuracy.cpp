#include "bench/accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "bench/accuracy_sweep.h"
#include "bench/bench.h"
#include "stream/frame_policy.h"
#include "scene/load.h"

namespace bolyai {
namespace accuracy {
namespace {

using Clock = std::chrono::steady_clock;

// The crossing limits tried; the scene's own is the default and left out.
constexpr int kCrossingLimits[] = {2, 4, 8, 16, 32, 64, 256};

// The chord bounds tried where rotating regions bend light (RenderSettings' chord_pixels, in
// pixels, and chord_turn_deg): around the defaults, a third of a pixel and 20 degrees.
constexpr double kChordPixels[] = {0.1, 1, 3};
constexpr double kChordTurnsDeg[] = {5, 40};

std::string short_number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

std::vector<Setting> sweep_settings(const AccuracyOptions& options, int scene_crossing_limit, bool turns_light) {
    Setting defaults{"default", "default", 0, Setting::Kind::Frame, {}, options.jpeg_quality};
    std::vector<Setting> settings{defaults};
    auto add = [&](std::string knob, std::string label, double value, auto&& turn) {
        Setting s = defaults;
        s.knob = std::move(knob), s.label = std::move(label), s.value = value;
        turn(s);
        settings.push_back(std::move(s));
    };
    for (double scale : {0.5, 0.75})
        add("resolution_scale", "scale " + std::to_string(scale).substr(0, 4), scale, [&](Setting& s) { s.render.resolution_scale = scale; });
    for (int spp : {2, 4, 8, 16})
        add("samples_per_pixel", std::to_string(spp) + " spp", spp, [&](Setting& s) { s.render.samples_per_pixel = spp; });
    for (int depth : kCrossingLimits)
        if (depth != scene_crossing_limit)
            add("crossing_limit", std::to_string(depth) + " crossings", depth, 
                [&](Setting& s) { s.render.max_portal_depth = depth; });
    if (turns_light) {
        for (double pixels : kChordPixels)
            add("chord_pixels", "chords " + short_number(pixels) + " px", pixels, [&](Setting& s) { s.render.chord_pixels = pixels; });
        for (double turn : kChordTurnsDeg)
            add("chord_turn", "chords " + short_number(turn) + " deg", turn, [&](Setting& s) { s.render.chord_turn_deg = turn; });
    }
    for (Precision precision : {Precision::Float, Precision::Double}) {
        bool is_double = precision == Precision::Double;
        add("transport", is_double ? "scalar double" : "scalar float", is_double ? 64 : 32, [&](Setting& s) {
            s.kind = Setting::Kind::Scalar;
            s.precision = precision;
        });
    }
    for (int quality : {50, 70, 90, 95})
        add("jpeg_quality", "JPEG " + std::to_string(quality), quality, [&](Setting& s) { s.jpeg_quality = quality; });
    for (int step = 2; step < options.refine_samples; step *= 2)
        add("refinement", "refined " + std::to_string(step), step, [&](Setting& s) {
            s.kind = Setting::Kind::Refinement;
            s.samples = step;
        });
    add("refinement", "refined " + std::to_string(options.refine_samples), options.refine_samples, [&](Setting& s) {
        s.kind = Setting::Kind::Refinement;
        s.samples = options.refine_samples;
    });
    return settings;
}

struct Shown {
    Image8 rendered;                 // before encoding
    std::vector<std::uint8_t> jpeg;  // what a viewer receives
};

// Renders and encodes one image under the setting, as the server encodes its frames.
Shown run_setting(const Setting& setting, const Renderer& renderer, const View& view, const AccuracyOptions& options,
                  JpegEncoder& encoder) {
    RenderSettings render = setting.render;
    render.width = options.width, render.height = options.height, render.shading = view.shading;
    const FramePolicy sent{setting.jpeg_quality, options.final_jpeg_quality, options.refine_samples};
    // A frame rendered at once (at any samples per pixel) stands for a moving view's frame: the
    // first step of a refinement.
    constexpr int kMovingFrame = 1;
    Shown shown;
    std::vector<std::uint8_t>& jpeg = shown.jpeg;
    switch (setting.kind) {
        case Setting::Kind::Frame:
            shown.rendered = renderer.render(view.camera, render);
            encode_frame(encoder, shown.rendered, kMovingFrame, sent, jpeg);
            break;
        case Setting::Kind::Scalar: {
            ReferenceSettings scalar;
            scalar.width = render.width, scalar.height = render.height, scalar.shading = render.shading;
            scalar.samples_per_pixel = 1;
            scalar.max_portal_depth = renderer.scene().max_portal_depth;
            scalar.precision = setting.precision;
            scalar.exact_textures = false;
            shown.rendered = ReferenceRenderer(renderer).render(view.camera, scalar);
            encode_frame(encoder, shown.rendered, kMovingFrame, sent, jpeg);
            break;
        }
        case Setting::Kind::Refinement: {
            std::vector<glm::vec3> sums;
            for (int total = 1; total <= setting.samples; ++total) {
                renderer.accumulate(view.camera, render, {}, total - 1, 1, sums);
                shown.rendered = resolve(sums, total, render);
                // As the server streams (stream/frame_policy.h): every step is resolved, powers of two and the last are sent.
                if (sent.is_sent(total)) {
                    jpeg.clear();
                    encode_frame(encoder, shown.rendered, total, sent, jpeg);
                }
            }
            break;
        }
    }
    return shown;
}

// FNV-1a: the cache key of a reference. Not cryptographic; it only tells stale files apart.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = 1469598103934665603ull) {
    for (unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
    return hash;
}

// Part of every cache key: raise it when a change to the reference renderer, the light paths or
// the shading law changes what references show, so that cached ones are rendered again.
constexpr int kReferenceRevision = 1;

// The reference of a view, from the cache when the scene file, the view and the settings are unchanged.
Expected<Image8> reference_image(const Renderer& renderer, const View& view, const AccuracyOptions& options) {
    std::ifstream scene_file(view.scene_path, std::ios::binary);
    std::string key((std::istreambuf_iterator<char>(scene_file)), std::istreambuf_iterator<char>());
    const glm::dvec3 p = view.camera.position;
    const glm::dquat q = view.camera.orientation;
    char settings[256];
    std::snprintf(settings, sizeof settings, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %d %d %d %d", p.x, p.y, p.z, q.w,
                  q.x, q.y, q.z, options.width, options.height, options.reference_samples, int(view.shading));
    key += settings;
    key += " revision " + std::to_string(kReferenceRevision);
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(key)));
    const std::string stem = std::filesystem::path(view.scene_path).stem().string() + "-" + view.name;
    const auto path = options.cache / (stem + "-" + std::to_string(options.width) + "x" + std::to_string(options.height) + "-" +
                                       std::to_string(options.reference_samples) + "spp-" + hash + ".png");
    if (!options.fresh && std::filesystem::exists(path)) return read_image(path);

    ReferenceSettings reference;
    reference.width = options.width, reference.height = options.height, reference.shading = view.shading;
    reference.samples_per_pixel = options.reference_samples;
    auto start = Clock::now();
    reference.progress = [&](int done, int rows) {
        if (done % std::max(1, rows / 10) != 0 && done != rows) return;
        std::fprintf(stderr, "\rreference %s: %3d%%", stem.c_str(), 100 * done / rows);
        std::fflush(stderr);
    };
    Image8 image = ReferenceRenderer(renderer).render(view.camera, reference);
    std::fprintf(stderr, " (%.1f s)\n", std::chrono::duration<double>(Clock::now() - start).count());
    std::filesystem::create_directories(options.cache);
    if (auto written = write_image(path, image); !written) return Error{written.error()};
    return image;
}

Expected<std::vector<View>> read_views(const AccuracyOptions& options) {
    std::ifstream file(options.views);
    if (!file) return Error{options.views.string() + ": cannot open the views"};
    nlohmann::json spec = nlohmann::json::parse(file, nullptr, false);
    if (spec.is_discarded() || !spec.contains("views")) return Error{options.views.string() + ": expected {\"views\": [...]}"};
    std::vector<View> views;
    for (const auto& v : spec["views"]) {
        View view;
        view.scene_path = v["scene"].get<std::string>();
        view.name = v["view"].get<std::string>();
        if (!options.only.empty() && std::filesystem::path(view.scene_path).stem() != options.only) continue;
        const auto& pose = v["pose"];
        view.camera.position = {pose[0].get<double>(), pose[1].get<double>(), pose[2].get<double>()};
        view.camera.orientation = orientation_from_yaw_pitch(pose[3].get<double>(), pose[4].get<double>());
        view.shading = v.value("shading", "phong") == "lambert" ? Shading::Lambert : Shading::Phong;
        views.push_back(std::move(view));
    }
    if (views.empty()) return Error{"no views" + (options.only.empty() ? std::string() : " of scene '" + options.only + "'")};
    return views;
}

}  // namespace

// What the server sends last: refined to --refine-samples, at --final-jpeg-quality with 4:4:4 chroma.
std::size_t converged_setting(const std::vector<Setting>& settings, const AccuracyOptions& options) {
    for (std::size_t s = 0; s < settings.size(); ++s)
        if (settings[s].kind == Setting::Kind::Refinement && settings[s].samples == options.refine_samples) return s;
    return 0;
}

namespace {

std::vector<SceneViews> grouped_by_scene(std::vector<View> views) {
    std::vector<SceneViews> scenes;
    for (View& view : views) {
        auto same = [&](const SceneViews& scene) { return scene.path == view.scene_path; };
        auto scene = std::find_if(scenes.begin(), scenes.end(), same);
        if (scene == scenes.end()) scene = scenes.insert(scenes.end(), {view.scene_path, {}});
        scene->views.push_back(std::move(view));
    }
    return scenes;
}

// Round-robin: every setting once per view per repetition, so the shared machine's noise falls on
// all settings alike. Each round runs them in its own shuffled order: a setting that always ran
// first (after the costliest one) measured some 10% slow.
Expected<Sweep> run_sweep(const std::vector<Setting>& settings, const Renderer& renderer, const SceneViews& scene,
                          const std::vector<Image8>& references, const AccuracyOptions& options, JpegEncoder& encoder) {
    Sweep sweep;
    const std::size_t n = sweep.settings = settings.size(), v = sweep.views = scene.views.size();
    sweep.times.resize(n * v), sweep.errors.resize(n * v), sweep.render_errors.resize(n * v);
    sweep.jpeg_hashes.resize(n * v), sweep.jpeg_kb.resize(n * v), sweep.converged_images.resize(v);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::mt19937 shuffler(2026);
    for (int rep = 0; rep < options.repetitions; ++rep)
        for (std::size_t k = 0; k < v; ++k) {
            std::shuffle(order.begin(), order.end(), shuffler);
            for (std::size_t s : order) {
                auto start = Clock::now();
                Shown shown = run_setting(settings[s], renderer, scene.views[k], options, encoder);
                sweep.times[sweep.at(s, k)].push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
                if (rep > 0) continue;  // renders are deterministic: the error is measured once
                auto decoded = decode_image(shown.jpeg);
                auto difference = decoded ? compare_images(decoded.value(), references[k]) : Expected<ImageDifference>(Error{decoded.error()});
                auto render_difference = compare_images(shown.rendered, references[k]);
                if (!difference || !render_difference)
                    return Error{scene.path + " " + settings[s].label + ": " + (!difference ? difference : render_difference).error()};
                sweep.errors[sweep.at(s, k)] = difference.value();
                sweep.render_errors[sweep.at(s, k)] = render_difference.value();
                sweep.jpeg_hashes[sweep.at(s, k)] = fnv1a({reinterpret_cast<const char*>(shown.jpeg.data()), shown.jpeg.size()});
                sweep.jpeg_kb[sweep.at(s, k)] = double(shown.jpeg.size()) / 1024;
                if (s == converged_setting(settings, options)) sweep.converged_images[k] = std::move(shown.rendered);
            }
        }
    return sweep;
}

// Sweeps one scene: prints its table, writes its plot, and returns its part of the report.
Expected<nlohmann::json> sweep_scene(const SceneViews& scene_views, const AccuracyOptions& options, JpegEncoder& encoder,
                                     Worst& worst) {
    auto scene = load_scene(scene_views.path);
    if (!scene) return Error{scene.error()};
    Renderer renderer(scene.value());
    const bool turns_light = std::any_of(scene->regions.begin(), scene->regions.end(), [](const Region& r) { return r.turns_light(); });
    const std::vector<Setting> settings = sweep_settings(options, scene->max_portal_depth, turns_light);
    SceneViews views = scene_views;
    std::vector<Image8> references;
    for (View& view : views.views) {
        view.camera.fov_deg = scene->fov_deg;
        auto reference = reference_image(renderer, view, options);
        if (!reference) return Error{reference.error()};
        references.push_back(std::move(reference.value()));
    }
    auto sweep = run_sweep(settings, renderer, views, references, options, encoder);
    if (!sweep) return Error{sweep.error()};
    const std::string id = std::filesystem::path(views.path).stem().string();
    const Verdicts verdicts = judge(sweep.value());
    const Converged converged = judge_converged(sweep.value(), views, references, settings, options, encoder);
    if (converged.min < worst.psnr_db) worst = {converged.min, id + "-" + views.views[converged.worst_view].name};

    const nlohmann::json settings_json = report_settings(id, settings, views, sweep.value(), verdicts);
    const std::string converged_as = settings[converged.setting].label + ", sent as JPEG " +
                                     std::to_string(options.final_jpeg_quality) + " " + chroma_name(true);
    std::printf("  default %s\n  converged (%s): %s; worst %s (unencoded worst %s)\n\n", default_verdict(settings, verdicts).c_str(),
                converged_as.c_str(), converged_views_text(views, sweep.value(), converged).c_str(),
                bound_verdict(converged.min).c_str(), db_text(converged.render_min).c_str());
    std::fflush(stdout);
    write_scene_plot(id, settings, views, sweep.value(), verdicts, converged, options);
    return scene_report(id, scene->max_portal_depth, settings, views, settings_json, verdicts, converged, options);
}

}  // namespace
}  // namespace accuracy

int run_accuracy_bench(const AccuracyOptions& options) {
    using namespace accuracy;
    auto views = read_views(options);
    if (!views) {
        std::fprintf(stderr, "%s\n", views.error().c_str());
        return 1;
    }
    const std::size_t view_count = views->size();
    JpegEncoder encoder;
    nlohmann::json scenes = nlohmann::json::array();
    Worst worst;
    std::filesystem::create_directories(options.plots);
    for (const SceneViews& scene : grouped_by_scene(std::move(views.value()))) {
        auto report = sweep_scene(scene, options, encoder, worst);
        if (!report) {
            std::fprintf(stderr, "%s\n", report.error().c_str());
            return 1;
        }
        scenes.push_back(std::move(report.value()));
    }
    if (!options.out.parent_path().empty()) std::filesystem::create_directories(options.out.parent_path());
    std::ofstream(options.out) << full_report(scenes, worst, options).dump(2) << "\n";
    std::printf("converged image, worst of the %zu views: %s (%s)\nwrote %s and %s/*.svg\n", view_count,
                bound_verdict(worst.psnr_db).c_str(), worst.view.c_str(), options.out.c_str(), options.plots.c_str());
    return 0;
}

}  // namespace bolyai
