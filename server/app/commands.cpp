#include "app/commands.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/accuracy.h"
#include "bench/bench.h"
#include "bench/load.h"
#include "bench/scale_bench.h"
#include "image/compare.h"
#include "render/reference.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "scene/thesis_import.h"
#include "app/options.h"
#include "app/probe.h"
#include "app/serve.h"
#include "sim/simulation.h"

namespace bolyai {
namespace {

struct RenderOptions {
    std::string scene, out, size = "800x600", pose, shading = "phong";
    int spp = -1, jpeg_quality = 90, max_portal_depth = -1;  // -1: the mode's default
    double resolution_scale = 1;
    bool reference = false;
    bool exact_shadows = false;
};

// One line on the terminal, rewritten as rows finish: how far, how long so far, how long to go.
class ProgressLine {
public:
    void operator()(int done, int total) {
        int percent = 100 * done / total;
        if (percent == shown_ && done < total) return;
        shown_ = percent;
        double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        double left = elapsed * (total - done) / std::max(1, done);
        std::fprintf(stderr, "\rreference: %3d%% (%d/%d rows), %.0f s, about %.0f s left ", percent, done, total, elapsed, left);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    int shown_ = -1;
};

int run_render(const RenderOptions& options) {
    auto scene = load_scene(options.scene);
    if (!scene) return failure(scene.error(), 1);
    for (const std::string& warning : scene->warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
    const Expected<ImageSize> size = parse_size(options.size);
    if (!size) return failure("--size: " + size.error(), 2);
    const Expected<Camera> camera = camera_at_pose(*scene, options.pose);
    if (!camera) return failure(camera.error(), 2);
    RenderSettings settings;
    settings.width = size->width;
    settings.height = size->height;
    settings.shading = options.shading == "lambert" ? Shading::Lambert : Shading::Phong;
    settings.samples_per_pixel = options.spp > 0 ? options.spp : 1;
    settings.max_portal_depth = options.max_portal_depth;
    settings.cached_shadows = !options.exact_shadows;
    settings.resolution_scale = options.resolution_scale;

    auto start = std::chrono::steady_clock::now();
    Renderer renderer(scene.value());
    auto built = std::chrono::steady_clock::now();
    Image8 image;
    if (options.reference) {
        ReferenceSettings reference;
        reference.width = settings.width;
        reference.height = settings.height;
        reference.shading = settings.shading;
        if (options.spp > 0) reference.samples_per_pixel = options.spp;
        if (options.max_portal_depth >= 0) reference.max_portal_depth = options.max_portal_depth;
        reference.progress = ProgressLine();
        settings.samples_per_pixel = reference.samples_per_pixel;
        image = ReferenceRenderer(renderer).render(*camera, reference);
    } else {
        image = renderer.render(*camera, settings);
    }
    auto rendered = std::chrono::steady_clock::now();
    const Expected<void> written = write_image(options.out, image, options.jpeg_quality);
    if (!written) return failure(written.error(), 1);
    using ms = std::chrono::duration<double, std::milli>;
    std::printf("%s: %dx%d, %d spp, %s%s; scene set-up %.1f ms, render %.1f ms\n", options.out.c_str(), settings.width,
                settings.height, settings.samples_per_pixel, options.shading.c_str(), options.reference ? ", reference" : "",
                ms(built - start).count(), ms(rendered - built).count());
    return 0;
}

Command add_render(CLI::App& app) {
    auto options = std::make_shared<RenderOptions>();
    auto* cmd = app.add_subcommand("render", "Render one image of a scene");
    cmd->add_option("scene", options->scene, "Scene file (.json)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--out,-o", options->out, "Output image (.png, .jpg)")->required();
    cmd->add_option("--size", options->size, "WIDTHxHEIGHT")->capture_default_str();
    cmd->add_option("--pose", options->pose, "\"x y z yaw pitch\" (degrees); default: the scene's start");
    cmd->add_option("--shading", options->shading, "lambert or phong")
        ->check(CLI::IsMember({"lambert", "phong"}))
        ->capture_default_str();
    cmd->add_option("--spp", options->spp, "Samples per pixel (default 1; 64 with --reference)")->check(CLI::Range(1, 4096));
    cmd->add_option("--jpeg-quality", options->jpeg_quality, "1..100")->check(CLI::Range(1, 100))->capture_default_str();
    cmd->add_flag("--exact-shadows", options->exact_shadows,
                  "A shadow ray for every lit point instead of the light visibility cache");
    cmd->add_option("--max-portal-depth", options->max_portal_depth,
                    "Portal crossings per ray (default: the scene's; 256 with --reference)")
        ->check(CLI::Range(0, 4096));
    cmd->add_option("--resolution-scale", options->resolution_scale, "Trace this fraction of the size, upsample bilinearly")
        ->check(CLI::Range(0.05, 1.0))
        ->capture_default_str();
    cmd->add_flag("--reference", options->reference,
                  "What the image converges to: double-precision light paths, 256 crossings, 64 jittered samples per "
                  "pixel, exact texture filtering; progress on stderr");
    return {cmd, [options] { return run_render(*options); }};
}

// Every scene is checked, those that fail too: 1 if any failed.
int run_check(const std::vector<std::string>& scenes) {
    int exit_code = 0;
    for (const auto& path : scenes) {
        auto scene = load_scene(path);
        if (!scene) {
            std::fprintf(stderr, "%s\n", scene.error().c_str());
            exit_code = 1;
            continue;
        }
        for (const std::string& warning : scene->warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
        std::printf("%s: ok (%s: %zu objects, %zu lights, %zu portals, %zu regions)\n", path.c_str(), scene->name.c_str(),
                    scene->objects.size(), scene->lights.size(), scene->portals.size(), scene->regions.size());
    }
    return exit_code;
}

Command add_check(CLI::App& app) {
    auto scenes = std::make_shared<std::vector<std::string>>();
    auto* cmd = app.add_subcommand("check", "Validate scene files without rendering");
    cmd->add_option("scenes", *scenes, "Scene files (.json)")->required();
    return {cmd, [scenes] { return run_check(*scenes); }};
}

struct CompareOptions {
    std::string a, b;
    double min_psnr = 0, max_bad = 1;
    int threshold = 8;
};

// 2 where an image cannot be read or compared, 1 where they differ beyond the thresholds.
int run_compare(const CompareOptions& options) {
    auto a = read_image(options.a);
    if (!a) return failure(a.error(), 2);
    auto b = read_image(options.b);
    if (!b) return failure(b.error(), 2);
    auto difference = compare_images(a.value(), b.value(), options.threshold);
    if (!difference) return failure(difference.error(), 2);
    std::printf("psnr_db %.3f\nbad_fraction %.6f\n", difference->psnr_db, difference->bad_pixel_fraction);
    bool pass = difference->psnr_db >= options.min_psnr && difference->bad_pixel_fraction <= options.max_bad;
    if (!pass) std::fprintf(stderr, "compare: outside the thresholds (min psnr %.2f dB, max bad %.6f)\n", options.min_psnr,
                            options.max_bad);
    return pass ? 0 : 1;
}

Command add_compare(CLI::App& app) {
    auto options = std::make_shared<CompareOptions>();
    auto* cmd = app.add_subcommand("compare", "PSNR and bad-pixel fraction of two images");
    cmd->add_option("a", options->a)->required()->check(CLI::ExistingFile);
    cmd->add_option("b", options->b)->required()->check(CLI::ExistingFile);
    cmd->add_option("--min-psnr", options->min_psnr, "Fail below this PSNR (dB)");
    cmd->add_option("--max-bad", options->max_bad, "Fail above this fraction of bad pixels");
    cmd->add_option("--threshold", options->threshold, "A pixel is bad when a channel differs by more (8-bit steps)")
        ->check(CLI::Range(0, 255))
        ->capture_default_str();
    return {cmd, [options] { return run_compare(*options); }};
}

int run_import_thesis(const std::string& resources, const std::string& out) {
    auto written = import_thesis(resources, out);
    if (!written) return failure(written.error(), 1);
    for (const auto& path : written.value()) std::printf("%s\n", path.c_str());
    return 0;
}

Command add_import_thesis(CLI::App& app) {
    auto dirs = std::make_shared<std::pair<std::string, std::string>>();
    auto* cmd = app.add_subcommand("import-thesis", "Convert the thesis' own resources folder (flat, as its program ships it) into Bolyai scenes");
    cmd->add_option("resources", dirs->first, "The thesis' resources folder")->required()->check(CLI::ExistingDirectory);
    cmd->add_option("--out,-o", dirs->second, "Folder for the scene files")->required();
    return {cmd, [dirs] { return run_import_thesis(dirs->first, dirs->second); }};
}

const char* crossing_kind(Crossing::Kind kind) {
    switch (kind) {
        case Crossing::Kind::Portal: return "portal";
        case Crossing::Kind::EnterRegion: return "enter";
        case Crossing::Kind::LeaveRegion: return "leave";
    }
    return "";
}

nlohmann::json body_json(const Scene& scene, const Simulation& simulation) {
    const BodyState& body = simulation.body();
    glm::dquat view = body.view();
    nlohmann::json crossings = nlohmann::json::array();
    for (const TimedCrossing& c : simulation.crossings()) {
        bool portal = c.crossing.kind == Crossing::Kind::Portal;
        crossings.push_back({{"time", c.time},
                             {"kind", crossing_kind(c.crossing.kind)},
                             {"element", portal ? scene.portals[c.crossing.index].name : scene.regions[c.crossing.index].name},
                             {"index", c.crossing.index}});
    }
    return {{"time", simulation.time()},
            {"position", {body.eye.x + scene.anchor.x, body.eye.y + scene.anchor.y, body.eye.z + scene.anchor.z}},
            {"orientation", {view.w, view.x, view.y, view.z}},
            {"frame", {body.frame.w, body.frame.x, body.frame.y, body.frame.z}},
            {"pitch_deg", body.pitch_deg},
            {"scale", body.scale},
            {"mode", body.mode == MoveMode::Fly ? "fly" : "walk"},
            {"crossings", crossings}};
}

struct SimulateOptions {
    std::string scene, inputs, start;
    double tick_hz = 120, until = -1;
};

// 1 where the scene or the events cannot be read, 2 where --start is not a pose.
int run_simulate(const SimulateOptions& options) {
    auto scene = load_scene(options.scene);
    if (!scene) return failure(scene.error(), 1);
    auto events = read_input_events(options.inputs);
    if (!events) return failure(events.error(), 1);
    RayScene rays(scene.value());
    BodySpace space(scene.value(), rays);
    BodyState start = space.start();
    if (!options.start.empty()) {
        const Expected<Pose> pose = parse_pose(options.start);
        if (!pose) return failure("--start: " + pose.error(), 2);
        start = space.at(pose->position - scene->anchor, pose->yaw_deg, pose->pitch_deg);
    }
    Simulation simulation = replay(scene.value(), space, events.value(), options.tick_hz, options.until, &start);
    std::printf("%s\n", body_json(scene.value(), simulation).dump(2).c_str());
    return 0;
}

Command add_simulate(CLI::App& app) {
    auto options = std::make_shared<SimulateOptions>();
    auto* cmd = app.add_subcommand("simulate", "Replay timed input events and print the final body state as JSON");
    cmd->add_option("scene", options->scene, "Scene file (.json)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--inputs", options->inputs, "Events, one JSON object per line (see README)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--tick", options->tick_hz, "Simulation ticks per second")->check(CLI::Range(1.0, 100000.0))->capture_default_str();
    cmd->add_option("--until", options->until, "Seconds to simulate (default: the last event's time)");
    cmd->add_option("--start", options->start, "\"x y z yaw pitch\" (degrees); default: the scene's start");
    return {cmd, [options] { return run_simulate(*options); }};
}

Command add_load(CLI::App& app) {
    auto options = std::make_shared<LoadOptions>();
    auto size = std::make_shared<std::string>("800x600");
    auto* cmd = app.add_subcommand("load", "Step up walking headless viewers on one instance until one falls below --min-fps");
    cmd->add_option("--scenes", options->scenes, "Folder of scene files")->capture_default_str();
    cmd->add_option("--web", options->web, "The built client")->capture_default_str();
    cmd->add_option("--out", options->out, "Results (JSON)")->capture_default_str();
    cmd->add_option("--scene", options->scene, "Scene every room shows")->capture_default_str();
    cmd->add_option("--size", *size, "WIDTHxHEIGHT of every viewer")->check(kImageSize)->capture_default_str();
    cmd->add_option("--min-fps", options->min_fps, "Frame rate every viewer must get")->check(CLI::Range(1.0, 240.0))->capture_default_str();
    cmd->add_option("--max-viewers", options->max_viewers, "Last step")->check(CLI::Range(1, 64))->capture_default_str();
    cmd->add_option("--warmup", options->warmup_seconds, "Seconds before each measurement")->check(CLI::Range(0.0, 60.0))->capture_default_str();
    cmd->add_option("--seconds", options->seconds, "Seconds measured per step")->check(CLI::Range(1.0, 600.0))->capture_default_str();
    cmd->add_option("--jpeg-quality", options->jpeg_quality, "For the viewer steps")->check(CLI::Range(1, 100))->capture_default_str();
    cmd->add_option("--qualities", options->qualities, "JPEG qualities measured with one viewer each")
        ->delimiter(',')
        ->check(CLI::Range(1, 100));
    return {cmd, [options, size] {
        const auto [width, height] = parse_size(*size).value();  // checked by kImageSize
        options->width = width, options->height = height;
        return run_load(*options);
    }};
}

Command add_bench(CLI::App& app) {
    auto options = std::make_shared<BenchOptions>();
    auto* cmd = app.add_subcommand("bench", "Frame rate of every scene along a camera path, against the bare ray budget");
    cmd->add_option("--scenes", options->scenes, "Folder of scene files")->capture_default_str();
    cmd->add_option("--out", options->out, "Results (JSON)")->capture_default_str();
    cmd->add_option("--frames", options->frames, "Frames per path")->check(CLI::Range(1, 10000))->capture_default_str();
    cmd->add_option("--size", options->sizes, "WIDTHxHEIGHT, repeatable")->capture_default_str();
    cmd->add_option("--scene", options->only, "Run one scene only (no streaming part)");
    cmd->add_option("--web", options->web, "The built client, for the server the streaming part starts")->capture_default_str();
    cmd->add_option("--from", options->from, "Only write the tables and plots of an earlier run's JSON again")
        ->check(CLI::ExistingFile);
    cmd->add_option("--soak", options->soak_seconds, "Seconds four viewers walk for the memory measurement")
        ->check(CLI::Range(10.0, 3600.0))
        ->capture_default_str();
    cmd->add_flag("!--no-streaming", options->streaming, "Skip the server benchmarks");
    cmd->add_flag("!--no-rendering", options->rendering, "Skip the scenes' camera paths (the server benchmarks alone)");
    cmd->add_option("--frames-out", options->frames_out,
                    "Folder to write every frame rendered along the paths to (PNG), to look at or compare");
    return {cmd, [options] { return run_bench(*options); }};
}

Command add_bench_scale(CLI::App& app) {
    auto options = std::make_shared<ScaleBenchOptions>();
    auto size = std::make_shared<std::string>("800x600");
    auto* cmd = app.add_subcommand("bench-scale", "Set-up, frame time and memory against triangle count and portal depth");
    cmd->add_option("--out", options->out, "Results (JSON; tables beside it as .md, plots and pictures in a folder of its stem)")
        ->capture_default_str();
    cmd->add_option("--scenes", options->scenes, "Folder of scene files (the tunnel and Spot's scene)")->capture_default_str();
    cmd->add_option("--models", options->models, "Folder holding stanford-bunny.obj (left out if missing)")->capture_default_str();
    cmd->add_option("--triangles", options->triangle_counts, "Triangle counts of the generated scenes, repeatable")
        ->check(CLI::Range(10L, 100000000L))
        ->capture_default_str();
    cmd->add_option("--size", *size, "WIDTHxHEIGHT")->check(kImageSize)->capture_default_str();
    cmd->add_option("--frames", options->frames, "Frames per walk")->check(CLI::Range(1, 10000))->capture_default_str();
    return {cmd, [options, size] {
        const auto [width, height] = parse_size(*size).value();  // checked by kImageSize
        options->width = width, options->height = height;
        return run_scale_bench(*options);
    }};
}

Command add_bench_accuracy(CLI::App& app) {
    auto options = std::make_shared<AccuracyOptions>();
    auto size = std::make_shared<std::string>("400x300");
    auto* cmd = app.add_subcommand("bench-accuracy", "Run time against error for every quality knob, against reference renders");
    cmd->add_option("--views", options->views, "Fixed views (views.json format)")->capture_default_str();
    cmd->add_option("--out", options->out, "Report (JSON)")->capture_default_str();
    cmd->add_option("--plots", options->plots, "Folder for one SVG plot per scene")->capture_default_str();
    cmd->add_option("--cache", options->cache, "Folder of cached references")->capture_default_str();
    cmd->add_option("--size", *size, "WIDTHxHEIGHT of references and sweep")->check(kImageSize)->capture_default_str();
    cmd->add_option("--reference-spp", options->reference_samples, "Samples per pixel of the references")
        ->check(CLI::Range(1, 65536))
        ->capture_default_str();
    cmd->add_option("--repetitions", options->repetitions, "Timed runs of every setting")->check(CLI::Range(1, 1000))->capture_default_str();
    cmd->add_option("--scene", options->only, "One scene (file stem) only");
    cmd->add_flag("--fresh", options->fresh, "Render the references again even if cached");
    return {cmd, [options, size] {
        const auto [width, height] = parse_size(*size).value();  // checked by kImageSize
        options->width = width, options->height = height;
        return run_accuracy_bench(*options);
    }};
}

}  // namespace

std::vector<Command> add_commands(CLI::App& app) {
    // In this order in --help.
    return {add_render(app), add_check(app), add_compare(app), add_import_thesis(app), add_simulate(app), add_probe(app),
            add_serve(app), add_load(app), add_bench(app), add_bench_scale(app), add_bench_accuracy(app)};
}

int run_chosen(const std::vector<Command>& commands) {
    for (const Command& command : commands)
        if (command.options->parsed()) return command.run();
    return 0;
}

}  // namespace bolyai
