// The reference renderer and the accuracy sweep at tiny sizes: closed forms, convergence, float
// against double transport, the Pareto front, and a whole sweep's report.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "bench/accuracy.h"
#include "encode/jpeg.h"
#include "image/compare.h"
#include "image/colour.h"
#include "render/reference.h"
#include "scene/load.h"
#include "scene/mesh.h"

namespace bolyai {
namespace {

const std::filesystem::path kSource = BOLYAI_SOURCE_DIR;

Camera camera_at(const Scene& scene, glm::dvec3 position, double yaw, double pitch) {
    Camera camera;
    camera.position = position;
    camera.orientation = orientation_from_yaw_pitch(yaw, pitch);
    camera.fov_deg = scene.fov_deg;
    return camera;
}

Scene load(const char* path) {
    auto scene = load_scene(kSource / path);
    EXPECT_TRUE(scene.ok()) << scene.error();
    return std::move(scene.value());
}

std::filesystem::path temp_dir(const std::string& name) {
    auto dir = std::filesystem::temp_directory_path() / ("bolyai-" + name + "-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir);
    return dir;
}

TEST(Reference, FlatLitQuadMatchesTheClosedForm) {
    // A floor of albedo 0.5 under a distant light of intensity 1 straight down fills the view:
    // Lambert gives 0.5 * 1 * cos 0 = 0.5 in every sample, sRGB 188.
    Scene scene;
    scene.materials.push_back({"grey", glm::vec3(0.5f)});
    scene.objects.push_back({"floor", make_quad({-1000, 0, -1000}, {1000, 0, 1000}, 1, true, 0), 0});
    Light light;
    light.direction = {0, -1, 0};
    scene.lights.push_back(light);
    Renderer renderer(scene);
    ReferenceSettings settings;
    settings.width = 32, settings.height = 24, settings.shading = Shading::Lambert;
    int rows_reported = 0;
    settings.progress = [&](int done, int rows) {
        EXPECT_EQ(done, rows_reported + 1);  // in order, one call per row
        EXPECT_EQ(rows, 24);
        rows_reported = done;
    };
    Image8 image = ReferenceRenderer(renderer).render(camera_at(scene, {0, 10, 0}, 0, -90), settings);
    EXPECT_EQ(rows_reported, 24);
    ASSERT_EQ(image.width, 32);
    ASSERT_EQ(image.height, 24);
    EXPECT_EQ(linear_to_srgb8(0.5f), 188);
    for (std::uint8_t value : image.pixels) ASSERT_EQ(value, 188);
}

TEST(Reference, MoreSamplesComeCloserToTheReference) {
    Scene scene = load("scenes/thesis/1-3d-portal.json");
    Renderer renderer(scene);
    Camera camera = camera_at(scene, {0, 0, -300}, 180, -10);  // the References "portal" view
    ReferenceSettings reference;
    reference.width = 48, reference.height = 36;
    Image8 truth = ReferenceRenderer(renderer).render(camera, reference);
    double previous = 0;
    for (int spp : {1, 4, 16}) {
        RenderSettings settings;
        settings.width = 48, settings.height = 36, settings.samples_per_pixel = spp;
        auto difference = compare_images(renderer.render(camera, settings), truth);
        ASSERT_TRUE(difference.ok());
        SCOPED_TRACE(spp);
        EXPECT_GT(difference->psnr_db, previous + 1);  // each fourfold step gains more than 1 dB
        previous = difference->psnr_db;
    }
}

TEST(Reference, DoubleAndFloatTransportAgreeDownTheInfiniteTunnel) {
    Scene scene = load("scenes/thesis/3-infinite-tunnel.json");
    Renderer renderer(scene);
    ReferenceSettings settings;
    settings.width = 32, settings.height = 24, settings.samples_per_pixel = 4;
    Camera camera = camera_at(scene, {0, 0, 0}, 0, 0);
    settings.precision = Precision::Float;
    Image8 in_float = ReferenceRenderer(renderer).render(camera, settings);
    settings.precision = Precision::Double;
    Image8 in_double = ReferenceRenderer(renderer).render(camera, settings);
    auto difference = compare_images(in_float, in_double);
    ASSERT_TRUE(difference.ok());
    EXPECT_GE(difference->psnr_db, 45);
    EXPECT_LE(difference->bad_pixel_fraction, 0.01);
}

TEST(Reference, DoublePathKeepsTheTunnelDistanceOver256Crossings) {
    // Slightly off the axis from z = 0: 1150 along z to the far portal, then 1480 per pass (it
    // leads to z = 330), and the 257th arrival finds no crossing left; the length along the ray is
    // that times |d| / |d_z|. Float paths sum 257 rounded segments; double ones keep it exact.
    Scene scene = load("scenes/thesis/3-infinite-tunnel.json");
    RayScene rays(scene);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.001, 0.0005, -1));
    const double expected = (1150 + 256 * 1480.0) / -d.z;
    auto in_double = trace_light_path<double>(scene, rays, {{0, 0, 0}, d, -1, 1}, 256, context);
    auto in_float = trace_light_path<float>(scene, rays, {{0, 0, 0}, glm::vec3(d), -1, 1}, 256, context);
    ASSERT_EQ(in_double.kind, PathEndKind::Exhausted);
    ASSERT_EQ(in_float.kind, PathEndKind::Exhausted);
    EXPECT_EQ(in_double.portal_crossings, 256);
    EXPECT_NEAR(in_double.intended_distance / expected, 1, 1e-9);
    EXPECT_NEAR(in_float.intended_distance / expected, 1, 1e-5);
}

TEST(ResolutionScale, UpsamplesBilinearlyBetweenPixelCentres) {
    // Traced 2x1 (linear 0 and 1), shown 4x2: centres at x = 0.5, 1.5, 2.5, 3.5 map to traced
    // x = -0.25, 0.25, 0.75, 1.25, clamped at the edges: 0, 0.25, 0.75, 1.
    RenderSettings settings;
    settings.width = 4, settings.height = 2, settings.resolution_scale = 0.5;
    ASSERT_EQ(traced_size(settings), glm::ivec2(2, 1));
    Image8 image = resolve({glm::vec3(0), glm::vec3(2)}, 2, settings);
    const float expected[4] = {0, 0.25f, 0.75f, 1};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) EXPECT_NEAR(image.at(x, y)[0], linear_to_srgb8(expected[x]), 1) << x << "," << y;
}

TEST(AccuracyBench, ParetoFrontOfKnownPoints) {
    const std::vector<TradeOff> points{{10, 30}, {20, 35}, {15, 29}, {20, 34}, {5, 20}};
    EXPECT_EQ(pareto_front(points), (std::vector<bool>{true, true, false, false, true}));
    EXPECT_EQ(faster_and_as_accurate(points[2], points, 0.05), (std::vector<std::size_t>{0}));
    EXPECT_TRUE(faster_and_as_accurate(points[3], points, 0.05).empty());  // (20, 35) is not 5% faster
    EXPECT_EQ(faster_and_as_accurate({10.4, 30}, points, 0.05), (std::vector<std::size_t>{}));
    EXPECT_EQ(faster_and_as_accurate({10.5, 30}, points, 0.05), (std::vector<std::size_t>{0}));
}

TEST(AccuracyBench, TinySweepWritesAConsistentReport) {
    auto dir = temp_dir("accuracy");
    {
        nlohmann::json views = {{"views",
                                 {{{"scene", (kSource / "scenes/thesis/2-simple-portal.json").string()},
                                   {"view", "through"},
                                   {"pose", {0, 0, -250, 0, 0}}}}}};
        std::ofstream(dir / "views.json") << views.dump();
    }
    AccuracyOptions options;
    options.views = dir / "views.json";
    options.out = dir / "accuracy.json";
    options.plots = dir / "plots";
    options.cache = dir / "cache";
    options.width = 32, options.height = 24;
    options.reference_samples = 16;
    options.repetitions = 1;
    ASSERT_EQ(run_accuracy_bench(options), 0);
    ASSERT_EQ(std::distance(std::filesystem::directory_iterator(options.cache), {}), 1);  // one reference, cached

    std::ifstream file(options.out);
    nlohmann::json report = nlohmann::json::parse(file);
    ASSERT_EQ(report["scenes"].size(), 1u);
    const auto& scene = report["scenes"][0];
    EXPECT_EQ(scene["scene"], "2-simple-portal");
    std::map<std::string, nlohmann::json> by_label;
    std::set<std::string> knobs;
    std::vector<TradeOff> distinct;
    std::vector<bool> distinct_on_front;
    for (const auto& s : scene["settings"]) {
        by_label[s["label"]] = s;
        knobs.insert(s["knob"].get<std::string>());
        if (s["same_image_as_default"].get<bool>()) {
            EXPECT_FALSE(s["on_front"].get<bool>());
            EXPECT_EQ(s["psnr_db"], scene["settings"][0]["psnr_db"]);
            continue;
        }
        distinct.push_back({s["time_ms"], s["psnr_db"]});
        distinct_on_front.push_back(s["on_front"]);
    }
    for (const char* knob : {"default", "resolution_scale", "samples_per_pixel", "crossing_limit", "transport",
                             "jpeg_quality", "refinement"})
        EXPECT_TRUE(knobs.contains(knob)) << knob;
    EXPECT_EQ(scene["settings"][0]["label"], "default");
    // The report's front is the front of its own numbers, and the default's verdict follows from it.
    EXPECT_EQ(pareto_front(distinct), distinct_on_front);
    EXPECT_EQ(scene["default_within_5_percent"].get<bool>(), faster_and_as_accurate(distinct[0], distinct, 0.05).empty());
    // Scene 2 has one portal: a limit of 2 crossings or more changes nothing a path meets.
    EXPECT_TRUE(by_label["2 crossings"]["same_image_as_default"].get<bool>());
    EXPECT_TRUE(by_label["256 crossings"]["same_image_as_default"].get<bool>());
    EXPECT_FALSE(by_label["JPEG 90"]["same_image_as_default"].get<bool>());
    // The scene's own crossing limit is the default, not swept again.
    EXPECT_EQ(scene["default_crossing_limit"], 16);
    EXPECT_FALSE(by_label.contains("16 crossings"));
    // Refinement adds the same samples a one-shot render takes: the same image before encoding.
    EXPECT_EQ(by_label["refined 16"]["unencoded_psnr_db"], by_label["16 spp"]["unencoded_psnr_db"]);
    // The scalar float path at the interactive limits renders what the packets render.
    EXPECT_NEAR(by_label["scalar float"]["unencoded_psnr_db"].get<double>(), by_label["default"]["unencoded_psnr_db"].get<double>(), 0.5);
    EXPECT_GT(by_label["16 spp"]["unencoded_psnr_db"].get<double>(), by_label["default"]["unencoded_psnr_db"].get<double>());
    EXPECT_GT(by_label["JPEG 95"]["psnr_db"].get<double>(), by_label["JPEG 50"]["psnr_db"].get<double>());

    // What a viewer receives, encoded here as the server's defaults say: a moving view's frame at
    // quality 80 with 4:2:0 chroma, the refinement's last frame at quality 100 with 4:4:4.
    auto reference = read_image(std::filesystem::directory_iterator(options.cache)->path());
    ASSERT_TRUE(reference.ok()) << reference.error();
    Scene portal = load("scenes/thesis/2-simple-portal.json");
    Renderer renderer(portal);
    auto psnr_as_sent = [&](int samples, int quality, bool full_chroma) {
        RenderSettings settings;
        settings.width = 32, settings.height = 24, settings.samples_per_pixel = samples;
        std::vector<std::uint8_t> jpeg;
        JpegEncoder encoder;
        EXPECT_TRUE(encoder.encode(renderer.render(camera_at(portal, {0, 0, -250}, 0, 0), settings), quality, jpeg, full_chroma));
        auto decoded = decode_image(jpeg);
        EXPECT_TRUE(decoded.ok()) << decoded.error();
        return compare_images(decoded.value(), reference.value())->psnr_db;
    };
    EXPECT_EQ(options.jpeg_quality, 80);
    EXPECT_EQ(options.final_jpeg_quality, 100);
    EXPECT_EQ(options.refine_samples, 64);
    EXPECT_DOUBLE_EQ(by_label["default"]["psnr_db"].get<double>(), psnr_as_sent(1, 80, false));
    EXPECT_DOUBLE_EQ(by_label["refined 32"]["psnr_db"].get<double>(), psnr_as_sent(32, 80, false));
    const double converged = psnr_as_sent(64, 100, true);
    EXPECT_DOUBLE_EQ(by_label["refined 64"]["psnr_db"].get<double>(), converged);
    EXPECT_GT(converged, psnr_as_sent(64, 80, false));  // the last frame is not sent like the others

    // The converged image per view and its worst against the bound, in the scene and the report.
    const auto& last = scene["converged"];
    EXPECT_EQ(last["setting"], "refined 64");
    EXPECT_EQ(last["jpeg_quality"], 100);
    EXPECT_EQ(last["chroma"], "4:4:4");
    EXPECT_DOUBLE_EQ(last["psnr_db_by_view"]["through"].get<double>(), converged);
    EXPECT_DOUBLE_EQ(last["min_psnr_db"].get<double>(), converged);
    EXPECT_DOUBLE_EQ(last["min_psnr_db_by_encoding"]["4:4:4 q100"].get<double>(), converged);
    EXPECT_DOUBLE_EQ(last["min_psnr_db_by_encoding"]["4:2:0 q80"].get<double>(), psnr_as_sent(64, 80, false));
    EXPECT_EQ(last["at_least_bound"].get<bool>(), converged >= 40);
    EXPECT_EQ(report["converged_bound_db"], 40);
    EXPECT_DOUBLE_EQ(report["converged_min_psnr_db"].get<double>(), converged);
    EXPECT_EQ(report["converged_worst_view"], "2-simple-portal-through");
    EXPECT_EQ(report["all_converged_at_least_40_db"].get<bool>(), converged >= 40);

    std::ifstream svg(options.plots / "2-simple-portal.svg");
    std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find(">default</text>"), std::string::npos);
    EXPECT_NE(text.find(">40.00 dB: bound on each view's converged image</text>"), std::string::npos) << text;
    EXPECT_NE(text.find("sent as JPEG 100 4:4:4, per view:"), std::string::npos);
    char through[64];
    std::snprintf(through, sizeof through, ">  through %.2f dB</text>", converged);
    EXPECT_NE(text.find(through), std::string::npos) << through;
    std::filesystem::remove_all(dir);
}

TEST(AccuracyCli, RenderReferenceShowsProgressAndWritesTheImage) {
    auto dir = temp_dir("reference-cli");
    std::string command = std::string(BOLYAI_BINARY) + " render " + (kSource / "scenes/thesis/2-simple-portal.json").string() +
                          " --reference --spp 4 --size 32x24 --out " + (dir / "ref.png").string() + " 2>" +
                          (dir / "stderr.txt").string() + " >/dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0);
    std::ifstream err(dir / "stderr.txt");
    std::string progress((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    EXPECT_NE(progress.find("reference: 100% (24/24 rows)"), std::string::npos) << progress;
    auto image = read_image(dir / "ref.png");
    ASSERT_TRUE(image.ok()) << image.error();
    EXPECT_EQ(image->width, 32);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace bolyai
