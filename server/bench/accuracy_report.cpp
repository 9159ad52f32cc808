#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "bench/accuracy_sweep.h"
#include "bench/bench.h"
#include "bench/svg_plot.h"

namespace bolyai {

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

namespace accuracy {
namespace {

double mse_of(double psnr_db) { return std::isinf(psnr_db) ? 0 : 255.0 * 255.0 / std::pow(10.0, psnr_db / 10); }
double psnr_of(double mse) { return mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse); }

}  // namespace

double finite_db(double psnr_db) { return std::min(psnr_db, 999.0); }

std::string chroma_name(bool full_chroma) { return full_chroma ? "4:4:4" : "4:2:0"; }

std::string db_text(double psnr_db) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f dB", finite_db(psnr_db));
    return text;
}

Verdicts judge(const Sweep& sweep) {
    const std::size_t n = sweep.settings, v = sweep.views;
    Verdicts verdicts{std::vector<TradeOff>(n), std::vector<double>(n), std::vector<double>(n), std::vector<bool>(n, false),
                      std::vector<bool>(n, false), {}};
    for (std::size_t s = 0; s < n; ++s) {
        double time = 0, mse = 0, render_mse = 0;
        for (std::size_t k = 0; k < v; ++k) {
            time += median(sweep.times[sweep.at(s, k)]);
            mse += mse_of(sweep.errors[sweep.at(s, k)].psnr_db);
            render_mse += mse_of(sweep.render_errors[sweep.at(s, k)].psnr_db);
            verdicts.bad[s] += sweep.errors[sweep.at(s, k)].bad_pixel_fraction;
        }
        verdicts.points[s] = {time / double(v), psnr_of(mse / double(v))};
        verdicts.render_psnr[s] = psnr_of(render_mse / double(v));
        verdicts.bad[s] /= double(v);
    }
    std::vector<TradeOff> distinct;
    std::vector<std::size_t> distinct_index;
    for (std::size_t s = 0; s < n; ++s) {
        bool twin = s > 0;
        for (std::size_t k = 0; k < v; ++k) twin = twin && sweep.jpeg_hashes[sweep.at(s, k)] == sweep.jpeg_hashes[k];
        verdicts.twin[s] = twin;
        if (twin) continue;
        distinct.push_back(verdicts.points[s]);
        distinct_index.push_back(s);
    }
    std::vector<bool> distinct_front = pareto_front(distinct);
    for (std::size_t d = 0; d < distinct.size(); ++d) verdicts.front[distinct_index[d]] = distinct_front[d];
    for (std::size_t d : faster_and_as_accurate(verdicts.points[0], distinct, kFrontSlack))
        verdicts.beaters.push_back(distinct_index[d]);
    return verdicts;
}

Converged judge_converged(const Sweep& sweep, const SceneViews& scene, const std::vector<Image8>& references,
                          const std::vector<Setting>& settings, const AccuracyOptions& options, JpegEncoder& encoder) {
    Converged converged;
    converged.setting = converged_setting(settings, options);
    for (std::size_t k = 0; k < sweep.views; ++k) {
        const double psnr = sweep.errors[sweep.at(converged.setting, k)].psnr_db;
        converged.by_view[scene.views[k].name] = finite_db(psnr);
        if (psnr < converged.min) converged.min = psnr, converged.worst_view = k;
        converged.max = std::max(converged.max, psnr);
        converged.render_min = std::min(converged.render_min, sweep.render_errors[sweep.at(converged.setting, k)].psnr_db);
    }
    const std::pair<int, bool> encodings[] = {{options.jpeg_quality, false}, {100, false}, {90, true}, {95, true},
                                              {98, true}, {options.final_jpeg_quality, true}};
    for (auto [quality, full_chroma] : encodings) {
        double worst = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < sweep.views; ++k) {
            std::vector<std::uint8_t> jpeg;
            encoder.encode(sweep.converged_images[k], quality, jpeg, full_chroma);
            auto decoded = decode_image(jpeg);
            auto difference = decoded ? compare_images(decoded.value(), references[k]) : Expected<ImageDifference>(Error{decoded.error()});
            if (difference) worst = std::min(worst, difference->psnr_db);
        }
        converged.by_encoding[chroma_name(full_chroma) + " q" + std::to_string(quality)] = finite_db(worst);
    }
    return converged;
}

std::string default_verdict(const std::vector<Setting>& settings, const Verdicts& verdicts) {
    std::string verdict = verdicts.front[0] ? "on the front" : verdicts.beaters.empty() ? "within 5% of the front" : "OFF the front, beaten by";
    for (std::size_t b : verdicts.beaters) verdict += (b == verdicts.beaters.front() ? " " : ", ") + settings[b].label;
    return verdict;
}

std::string bound_verdict(double psnr_db) {
    return db_text(psnr_db) + (psnr_db >= kConvergedMinPsnr ? " >= " : " BELOW ") + db_text(kConvergedMinPsnr);
}

// The scene's table on stdout, and its settings as JSON.
nlohmann::json report_settings(const std::string& id, const std::vector<Setting>& settings, const SceneViews& scene,
                               const Sweep& sweep, const Verdicts& verdicts) {
    std::printf("%s (%zu views)\n  %-16s %10s %9s %8s %12s %7s %s\n", id.c_str(), sweep.views, "setting", "time", "PSNR", "bad",
                "unencoded", "kB", "front");
    nlohmann::json settings_json = nlohmann::json::array();
    for (std::size_t s = 0; s < sweep.settings; ++s) {
        const auto kb_begin = sweep.jpeg_kb.begin() + std::ptrdiff_t(sweep.at(s, 0));
        const std::vector<double> kb(kb_begin, kb_begin + std::ptrdiff_t(sweep.views));
        const TradeOff& point = verdicts.points[s];
        std::printf("  %-16s %8.2fms %7.2fdB %8.5f %10.2fdB %7.1f %s\n", settings[s].label.c_str(), point.time_ms, point.psnr_db,
                    verdicts.bad[s], verdicts.render_psnr[s], median(kb),
                    verdicts.front[s] ? "*" : verdicts.twin[s] ? "= default" : "");
        nlohmann::json per_view = nlohmann::json::array();
        for (std::size_t k = 0; k < sweep.views; ++k) {
            const ImageDifference& error = sweep.errors[sweep.at(s, k)];
            per_view.push_back({{"view", scene.views[k].name},
                                {"time_ms_median", median(sweep.times[sweep.at(s, k)])},
                                {"psnr_db", finite_db(error.psnr_db)},
                                {"bad_fraction", error.bad_pixel_fraction},
                                {"unencoded_psnr_db", finite_db(sweep.render_errors[sweep.at(s, k)].psnr_db)}});
        }
        settings_json.push_back({{"knob", settings[s].knob},
                                 {"value", settings[s].value},
                                 {"label", settings[s].label},
                                 {"time_ms", point.time_ms},
                                 {"psnr_db", finite_db(point.psnr_db)},
                                 {"bad_fraction", verdicts.bad[s]},
                                 {"unencoded_psnr_db", finite_db(verdicts.render_psnr[s])},
                                 {"jpeg_kb_median", median(kb)},
                                 {"on_front", bool(verdicts.front[s])},
                                 {"same_image_as_default", bool(verdicts.twin[s])},
                                 {"views", per_view}});
    }
    return settings_json;
}

std::string converged_views_text(const SceneViews& scene, const Sweep& sweep, const Converged& converged) {
    std::string text;
    for (std::size_t k = 0; k < sweep.views; ++k)
        text += (k ? ", " : "") + scene.views[k].name + " " + db_text(sweep.errors[sweep.at(converged.setting, k)].psnr_db);
    return text;
}

// Time (log) against PSNR, the front and the default marked, the bound, the verdicts beside it.
void write_scene_plot(const std::string& id, const std::vector<Setting>& settings, const SceneViews& scene, const Sweep& sweep,
                      const Verdicts& verdicts, const Converged& converged, const AccuracyOptions& options) {
    ScatterPlot plot;
    plot.title = id + ": time per image against error (" + std::to_string(options.width) + "x" +
                 std::to_string(options.height) + ", " + std::to_string(sweep.views) + " views)";
    plot.x_label = "time per image, ms (log scale; refinement: until that image)";
    plot.y_label = "PSNR against the reference, dB (of the mean squared error over the views)";
    for (std::size_t s = 0; s < sweep.settings; ++s)
        if (!verdicts.twin[s])
            plot.points.push_back({verdicts.points[s].time_ms, verdicts.points[s].psnr_db, settings[s].label, verdicts.front[s], s == 0});
    plot.levels.push_back({kConvergedMinPsnr, db_text(kConvergedMinPsnr) + ": bound on each view's converged image"});
    plot.notes.push_back(std::string("default: ") +
                         (verdicts.beaters.empty() ? default_verdict(settings, verdicts) : "OFF the front, beaten by"));
    for (std::size_t b : verdicts.beaters) plot.notes.push_back("  " + settings[b].label);
    plot.notes.push_back("converged: " + settings[converged.setting].label + ",");
    plot.notes.push_back("sent as JPEG " + std::to_string(options.final_jpeg_quality) + " " + chroma_name(true) + ", per view:");
    for (std::size_t k = 0; k < sweep.views; ++k)
        plot.notes.push_back("  " + scene.views[k].name + " " + db_text(sweep.errors[sweep.at(converged.setting, k)].psnr_db));
    plot.notes.push_back("worst " + bound_verdict(converged.min));
    std::ofstream(options.plots / (id + ".svg")) << svg_scatter(plot);
}

nlohmann::json scene_report(const std::string& id, int crossing_limit, const std::vector<Setting>& settings,
                            const SceneViews& scene, const nlohmann::json& settings_json, const Verdicts& verdicts,
                            const Converged& converged, const AccuracyOptions& options) {
    nlohmann::json names = nlohmann::json::array();
    for (const View& view : scene.views) names.push_back(view.name);
    nlohmann::json beaten_by = nlohmann::json::array();
    for (std::size_t b : verdicts.beaters) beaten_by.push_back(settings[b].label);
    return {{"scene", id},
            {"views", names},
            {"default_crossing_limit", crossing_limit},
            {"settings", settings_json},
            {"default_on_front", bool(verdicts.front[0])},
            {"default_within_5_percent", verdicts.beaters.empty()},
            {"default_beaten_by", beaten_by},
            {"converged",
             {{"setting", settings[converged.setting].label},
              {"jpeg_quality", options.final_jpeg_quality},
              {"chroma", chroma_name(true)},
              {"psnr_db_by_view", converged.by_view},
              {"min_psnr_db", finite_db(converged.min)},
              {"max_psnr_db", finite_db(converged.max)},
              {"unencoded_min_psnr_db", finite_db(converged.render_min)},
              {"min_psnr_db_by_encoding", converged.by_encoding},
              {"at_least_bound", converged.ok()}}}};
}

nlohmann::json full_report(const nlohmann::json& scenes, const Worst& worst, const AccuracyOptions& options) {
    return {{"date", utc_timestamp()},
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
            {"converged_min_psnr_db", finite_db(worst.psnr_db)},
            {"converged_worst_view", worst.view},
            {"all_converged_at_least_40_db", worst.psnr_db >= kConvergedMinPsnr},
            {"scenes", scenes}};
}

}  // namespace accuracy
}  // namespace bolyai
