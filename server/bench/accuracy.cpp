#include "bench/accuracy.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "bench/svg_plot.h"
#include "encode/jpeg.h"
#include "image/compare.h"
#include "stream/frame_policy.h"
#include "render/reference.h"
#include "render/renderer.h"
#include "scene/load.h"

namespace bolyai {
namespace {

using Clock = std::chrono::steady_clock;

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

// The crossing limits tried; the scene's own is the default and left out.
constexpr int kCrossingLimits[] = {2, 4, 8, 16, 32, 64, 256};

std::vector<Setting> sweep_settings(const AccuracyOptions& options, int scene_crossing_limit) {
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

struct View {
    std::string scene_path, name;
    Camera camera;
    Shading shading = Shading::Phong;
};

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

double mse_of(double psnr_db) { return std::isinf(psnr_db) ? 0 : 255.0 * 255.0 / std::pow(10.0, psnr_db / 10); }
double psnr_of(double mse) { return mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse); }

// nlohmann writes infinity as null; a PSNR of identical images is better said as a large number.
double finite_db(double psnr_db) { return std::min(psnr_db, 999.0); }

std::string chroma_name(bool full_chroma) { return full_chroma ? "4:4:4" : "4:2:0"; }

std::string db_text(double psnr_db) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f dB", finite_db(psnr_db));
    return text;
}

// What the server sends last: refined to --refine-samples, at --final-jpeg-quality with 4:4:4 chroma.
std::size_t converged_setting(const std::vector<Setting>& settings, const AccuracyOptions& options) {
    for (std::size_t s = 0; s < settings.size(); ++s)
        if (settings[s].kind == Setting::Kind::Refinement && settings[s].samples == options.refine_samples) return s;
    return 0;
}

}  // namespace

std::vector<bool> pareto_front(std::span<const TradeOff> points) {
    std::vector<bool> front(points.size(), true);
    for (std::size_t i = 0; i < points.size(); ++i)
        for (std::size_t j = 0; j < points.size() && front[i]; ++j) {
            const TradeOff &p = points[i], &q = points[j];
            bool as_good = q.time_ms <= p.time_ms && q.psnr_db >= p.psnr_db;
            bool better = q.time_ms < p.time_ms || q.psnr_db > p.psnr_db;
            if (j != i && as_good && better) front[i] = false;
        }
    return front;
}

std::vector<std::size_t> faster_and_as_accurate(const TradeOff& point, std::span<const TradeOff> points, double slack) {
    std::vector<std::size_t> found;
    for (std::size_t j = 0; j < points.size(); ++j)
        if (points[j].time_ms * (1 + slack) <= point.time_ms && points[j].psnr_db >= point.psnr_db) found.push_back(j);
    return found;
}

int run_accuracy_bench(const AccuracyOptions& options) {
    auto views = read_views(options);
    if (!views) {
        std::fprintf(stderr, "%s\n", views.error().c_str());
        return 1;
    }
    // Views grouped by scene, in the order the file lists them.
    std::vector<std::string> scene_order;
    std::map<std::string, std::vector<View>> by_scene;
    for (View& view : views.value()) {
        if (!by_scene.contains(view.scene_path)) scene_order.push_back(view.scene_path);
        by_scene[view.scene_path].push_back(std::move(view));
    }
    constexpr double kFrontSlack = 0.05;  // the "on the front or within 5% of it"
    constexpr double kConvergedMinPsnr = 40;
    JpegEncoder encoder;
    nlohmann::json scenes_json = nlohmann::json::array();
    double converged_worst = std::numeric_limits<double>::infinity();
    std::string converged_worst_view;
    std::filesystem::create_directories(options.plots);

    for (const std::string& scene_path : scene_order) {
        auto scene = load_scene(scene_path);
        if (!scene) {
            std::fprintf(stderr, "%s\n", scene.error().c_str());
            return 1;
        }
        Renderer renderer(scene.value());
        const std::vector<Setting> settings = sweep_settings(options, scene->max_portal_depth);
        std::vector<View>& scene_views = by_scene[scene_path];
        std::vector<Image8> references;
        for (View& view : scene_views) {
            view.camera.fov_deg = scene->fov_deg;
            auto reference = reference_image(renderer, view, options);
            if (!reference) {
                std::fprintf(stderr, "%s\n", reference.error().c_str());
                return 1;
            }
            references.push_back(std::move(reference.value()));
        }
        // Round-robin: every setting once per view per repetition, so the shared machine's noise
        // falls on all settings alike; the median per view is kept. Each round runs them in its
        // own shuffled order: a setting that always ran first (after the costliest one) measured
        // some 10% slow.
        const std::size_t n = settings.size(), v = scene_views.size();
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), 0);
        std::mt19937 shuffler(2026);
        std::vector<std::vector<double>> times(n * v);
        std::vector<ImageDifference> errors(n * v), render_errors(n * v);
        std::vector<std::uint64_t> jpeg_hashes(n * v);
        std::vector<double> jpeg_kb(n * v);
        std::vector<Image8> converged_images(v);
        for (int rep = 0; rep < options.repetitions; ++rep)
            for (std::size_t k = 0; k < v; ++k) {
                std::shuffle(order.begin(), order.end(), shuffler);
                for (std::size_t s : order) {
                    auto start = Clock::now();
                    Shown shown = run_setting(settings[s], renderer, scene_views[k], options, encoder);
                    times[s * v + k].push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
                    if (rep > 0) continue;  // renders are deterministic: the error is measured once
                    auto decoded = decode_image(shown.jpeg);
                    auto difference = decoded ? compare_images(decoded.value(), references[k]) : Expected<ImageDifference>(Error{decoded.error()});
                    auto render_difference = compare_images(shown.rendered, references[k]);
                    if (!difference || !render_difference) {
                        std::fprintf(stderr, "%s %s: %s\n", scene_path.c_str(), settings[s].label.c_str(),
                                     (!difference ? difference : render_difference).error().c_str());
                        return 1;
                    }
                    errors[s * v + k] = difference.value();
                    render_errors[s * v + k] = render_difference.value();
                    jpeg_hashes[s * v + k] = fnv1a({reinterpret_cast<const char*>(shown.jpeg.data()), shown.jpeg.size()});
                    jpeg_kb[s * v + k] = double(shown.jpeg.size()) / 1024;
                    if (s == converged_setting(settings, options)) converged_images[k] = std::move(shown.rendered);
                }
            }

        const std::string id = std::filesystem::path(scene_path).stem().string();
        std::vector<TradeOff> points(n);
        std::vector<double> bad(n), render_psnr(n);
        for (std::size_t s = 0; s < n; ++s) {
            double time = 0, mse = 0, render_mse = 0;
            for (std::size_t k = 0; k < v; ++k) {
                time += median(times[s * v + k]);
                mse += mse_of(errors[s * v + k].psnr_db);
                render_mse += mse_of(render_errors[s * v + k].psnr_db);
                bad[s] += errors[s * v + k].bad_pixel_fraction;
            }
            // Over the views: the mean time, the PSNR of the mean squared error, the mean bad fraction.
            points[s] = {time / double(v), psnr_of(mse / double(v))};
            render_psnr[s] = psnr_of(render_mse / double(v));
            bad[s] /= double(v);
        }
        // A setting that sends the very bytes the default sends (a crossing limit no path reaches)
        // is the default itself: its time differs only by noise, so it is left out of the front.
        std::vector<bool> twin(n, false);
        std::vector<TradeOff> distinct;
        std::vector<std::size_t> distinct_index;
        for (std::size_t s = 0; s < n; ++s) {
            twin[s] = s > 0;
            for (std::size_t k = 0; k < v; ++k) twin[s] = twin[s] && jpeg_hashes[s * v + k] == jpeg_hashes[k];
            if (twin[s]) continue;
            distinct.push_back(points[s]);
            distinct_index.push_back(s);
        }
        std::vector<bool> front(n, false);
        std::vector<bool> distinct_front = pareto_front(distinct);
        for (std::size_t d = 0; d < distinct.size(); ++d) front[distinct_index[d]] = distinct_front[d];
        std::vector<std::size_t> beaters;
        for (std::size_t d : faster_and_as_accurate(points[0], distinct, kFrontSlack)) beaters.push_back(distinct_index[d]);
        // The converged image, per view, as sent; and sent in other ways, for what the bound needs.
        const std::size_t converged = converged_setting(settings, options);
        double converged_min = std::numeric_limits<double>::infinity(), converged_max = -converged_min;
        double converged_render_min = converged_min;
        std::size_t worst_view = 0;
        nlohmann::json converged_by_view = nlohmann::json::object();
        for (std::size_t k = 0; k < v; ++k) {
            const double psnr = errors[converged * v + k].psnr_db;
            converged_by_view[scene_views[k].name] = finite_db(psnr);
            if (psnr < converged_min) converged_min = psnr, worst_view = k;
            converged_max = std::max(converged_max, psnr);
            converged_render_min = std::min(converged_render_min, render_errors[converged * v + k].psnr_db);
        }
        const bool converged_ok = converged_min >= kConvergedMinPsnr;
        if (converged_min < converged_worst) converged_worst = converged_min, converged_worst_view = id + "-" + scene_views[worst_view].name;
        nlohmann::json converged_by_encoding = nlohmann::json::object();
        const std::pair<int, bool> encodings[] = {{options.jpeg_quality, false}, {100, false}, {90, true}, {95, true},
                                                  {98, true}, {options.final_jpeg_quality, true}};
        for (auto [quality, full_chroma] : encodings) {
            double worst = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < v; ++k) {
                std::vector<std::uint8_t> jpeg;
                encoder.encode(converged_images[k], quality, jpeg, full_chroma);
                auto decoded = decode_image(jpeg);
                auto difference = decoded ? compare_images(decoded.value(), references[k]) : Expected<ImageDifference>(Error{decoded.error()});
                if (difference) worst = std::min(worst, difference->psnr_db);
            }
            converged_by_encoding[chroma_name(full_chroma) + " q" + std::to_string(quality)] = finite_db(worst);
        }

        std::printf("%s (%zu views)\n  %-16s %10s %9s %8s %12s %7s %s\n", id.c_str(), v, "setting", "time", "PSNR", "bad",
                    "unencoded", "kB", "front");
        nlohmann::json settings_json = nlohmann::json::array();
        ScatterPlot plot;
        plot.title = id + ": time per image against error (" + std::to_string(options.width) + "x" +
                     std::to_string(options.height) + ", " + std::to_string(v) + " views)";
        plot.x_label = "time per image, ms (log scale; refinement: until that image)";
        plot.y_label = "PSNR against the reference, dB (of the mean squared error over the views)";
        for (std::size_t s = 0; s < n; ++s) {
            std::vector<double> kb(jpeg_kb.begin() + std::ptrdiff_t(s * v), jpeg_kb.begin() + std::ptrdiff_t(s * v + v));
            std::printf("  %-16s %8.2fms %7.2fdB %8.5f %10.2fdB %7.1f %s\n", settings[s].label.c_str(), points[s].time_ms,
                        points[s].psnr_db, bad[s], render_psnr[s], median(kb), front[s] ? "*" : twin[s] ? "= default" : "");
            nlohmann::json per_view = nlohmann::json::array();
            for (std::size_t k = 0; k < v; ++k)
                per_view.push_back({{"view", scene_views[k].name},
                                    {"time_ms_median", median(times[s * v + k])},
                                    {"psnr_db", finite_db(errors[s * v + k].psnr_db)},
                                    {"bad_fraction", errors[s * v + k].bad_pixel_fraction},
                                    {"unencoded_psnr_db", finite_db(render_errors[s * v + k].psnr_db)}});
            settings_json.push_back({{"knob", settings[s].knob},
                                     {"value", settings[s].value},
                                     {"label", settings[s].label},
                                     {"time_ms", points[s].time_ms},
                                     {"psnr_db", finite_db(points[s].psnr_db)},
                                     {"bad_fraction", bad[s]},
                                     {"unencoded_psnr_db", finite_db(render_psnr[s])},
                                     {"jpeg_kb_median", median(kb)},
                                     {"on_front", bool(front[s])},
                                     {"same_image_as_default", bool(twin[s])},
                                     {"views", per_view}});
            if (!twin[s]) plot.points.push_back({points[s].time_ms, points[s].psnr_db, settings[s].label, front[s], s == 0});
        }
        nlohmann::json beaten_by = nlohmann::json::array();
        std::string verdict = front[0] ? "on the front" : beaters.empty() ? "within 5% of the front" : "OFF the front, beaten by";
        for (std::size_t b : beaters) {
            beaten_by.push_back(settings[b].label);
            verdict += (b == beaters.front() ? " " : ", ") + settings[b].label;
        }
        const std::string converged_as = settings[converged].label + ", sent as JPEG " +
                                         std::to_string(options.final_jpeg_quality) + " " + chroma_name(true);
        std::string converged_views;
        for (std::size_t k = 0; k < v; ++k)
            converged_views += (k ? ", " : "") + scene_views[k].name + " " + db_text(errors[converged * v + k].psnr_db);
        const std::string bound_verdict = db_text(converged_min) + (converged_ok ? " >= " : " BELOW ") +
                                          db_text(kConvergedMinPsnr);
        std::printf("  default %s\n  converged (%s): %s; worst %s (unencoded worst %s)\n\n", verdict.c_str(),
                    converged_as.c_str(), converged_views.c_str(), bound_verdict.c_str(), db_text(converged_render_min).c_str());
        std::fflush(stdout);

        plot.levels.push_back({kConvergedMinPsnr, db_text(kConvergedMinPsnr) + ": bound on each view's converged image"});
        plot.notes.push_back(std::string("default: ") + (beaters.empty() ? verdict : "OFF the front, beaten by"));
        for (std::size_t b : beaters) plot.notes.push_back("  " + settings[b].label);
        plot.notes.push_back("converged: " + settings[converged].label + ",");
        plot.notes.push_back("sent as JPEG " + std::to_string(options.final_jpeg_quality) + " " + chroma_name(true) + ", per view:");
        for (std::size_t k = 0; k < v; ++k)
            plot.notes.push_back("  " + scene_views[k].name + " " + db_text(errors[converged * v + k].psnr_db));
        plot.notes.push_back("worst " + bound_verdict);
        std::ofstream(options.plots / (id + ".svg")) << svg_scatter(plot);

        scenes_json.push_back({{"scene", id},
                               {"views", [&] {
                                    nlohmann::json names = nlohmann::json::array();
                                    for (const View& view : scene_views) names.push_back(view.name);
                                    return names;
                                }()},
                               {"default_crossing_limit", scene->max_portal_depth},
                               {"settings", settings_json},
                               {"default_on_front", bool(front[0])},
                               {"default_within_5_percent", beaters.empty()},
                               {"default_beaten_by", beaten_by},
                               {"converged",
                                {{"setting", settings[converged].label},
                                 {"jpeg_quality", options.final_jpeg_quality},
                                 {"chroma", chroma_name(true)},
                                 {"psnr_db_by_view", converged_by_view},
                                 {"min_psnr_db", finite_db(converged_min)},
                                 {"max_psnr_db", finite_db(converged_max)},
                                 {"unencoded_min_psnr_db", finite_db(converged_render_min)},
                                 {"min_psnr_db_by_encoding", converged_by_encoding},
                                 {"at_least_bound", converged_ok}}}});
    }
    nlohmann::json report = {
        {"date", utc_timestamp()},
        {"machine", machine_description()},
        {"command", "make bench-accuracy"},
        {"size", {options.width, options.height}},
        {"reference",
         {{"samples_per_pixel", options.reference_samples},
          {"max_portal_depth", ReferenceSettings{}.max_portal_depth},
          {"transport", "double"},
          {"textures", "finest level, bilinear, box-filtered by the jittered samples"}}},
        {"defaults",
         {{"resolution_scale", 1},
          {"samples_per_pixel", 1},
          {"crossing_limit", "the scene's max_portal_depth (default_crossing_limit of each scene)"},
          {"transport", "float, packets"},
          {"jpeg_quality", options.jpeg_quality},
          {"jpeg_chroma", chroma_name(false)},
          {"refine_samples", options.refine_samples},
          {"final_jpeg_quality", options.final_jpeg_quality},
          {"final_chroma", chroma_name(true)}}},
        {"repetitions", options.repetitions},
        {"time", "per image: render (and resolve) plus JPEG encoding, median of the interleaved repetitions per view, "
                 "mean over the views; refinement: every step up to that image"},
        {"error", "decoded JPEG against the reference PNG: PSNR of the mean squared error over the views, mean bad-pixel "
                  "fraction (largest channel off by more than 8/255); unencoded: the rendered image before JPEG. "
                  "Frames are encoded as the server sends them: at jpeg_quality with 4:2:0 chroma, the refinement's "
                  "last at final_jpeg_quality with 4:4:4"},
        {"front_rule", "on the front: no setting is as fast and as accurate and better in one; within 5%: no setting "
                       "takes at most 1/1.05 of the time with at least the PSNR. Settings that send the default's very "
                       "bytes in every view (same_image_as_default) are the default and take no part"},
        {"converged_rule", "each scene's converged.psnr_db_by_view: the refinement's last frame as sent, per view; every "
                           "one must be at least converged_bound_db. min_psnr_db_by_encoding: the same image sent in "
                           "other ways, worst view"},
        {"converged_bound_db", kConvergedMinPsnr},
        {"converged_min_psnr_db", finite_db(converged_worst)},
        {"converged_worst_view", converged_worst_view},
        {"all_converged_at_least_40_db", converged_worst >= kConvergedMinPsnr},
        {"scenes", scenes_json}};
    if (!options.out.parent_path().empty()) std::filesystem::create_directories(options.out.parent_path());
    std::ofstream(options.out) << report.dump(2) << "\n";
    std::printf("converged image, worst of the %zu views: %s (%s)\nwrote %s and %s/*.svg\n", views->size(),
                (db_text(converged_worst) + (converged_worst >= kConvergedMinPsnr ? " >= " : " BELOW ") + db_text(kConvergedMinPsnr)).c_str(),
                converged_worst_view.c_str(), options.out.c_str(), options.plots.c_str());
    return 0;
}

}  // namespace bolyai
