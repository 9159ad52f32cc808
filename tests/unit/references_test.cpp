// Renders the fixed views of tests/references/views.json and compares them with the stored
// images, and renders the same views of the scenes imported from the thesis-format fixtures.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "image/compare.h"
#include "render/renderer.h"
#include "scene/load.h"
#include "views.h"

namespace bolyai {
namespace {

const std::filesystem::path kSource = BOLYAI_SOURCE_DIR;
// Cached against traced shadows: a few pixels of a shadow edge may fall either way.
constexpr double kCachedShadowMinPsnr = 50, kCachedShadowMaxBad = 0.0005;

nlohmann::json read_views() {
    std::ifstream file(kSource / "tests/references/views.json");
    EXPECT_TRUE(file) << "cannot open tests/references/views.json";
    return nlohmann::json::parse(file);
}

std::string view_name(const nlohmann::json& view) {
    return std::filesystem::path(view["scene"].get<std::string>()).stem().string() + "-" + view["view"].get<std::string>();
}

Image8 render_view(const Scene& scene, const nlohmann::json& view, int width, int height) {
    Renderer renderer(scene);
    return render_view(scene, renderer, view, width, height);
}

void expect_close(const Image8& image, const Image8& reference, const nlohmann::json& spec) {
    auto difference = compare_images(image, reference);
    ASSERT_TRUE(difference.ok()) << difference.error();
    EXPECT_GE(difference->psnr_db, spec["min_psnr_db"].get<double>());
    EXPECT_LE(difference->bad_pixel_fraction, spec["max_bad_fraction"].get<double>());
}

std::filesystem::path artifact_dir(const std::string& name) {
    auto dir = std::filesystem::current_path() / "build/test-artifacts" / name;
    std::filesystem::create_directories(dir);
    return dir;
}

TEST(References, ThesisScenesMatchStoredImages) {
    nlohmann::json spec = read_views();
    const bool update = std::getenv("BOLYAI_UPDATE_REFERENCES") != nullptr;
    const auto artifacts = artifact_dir("references");
    for (const auto& view : spec["views"]) {
        std::string name = view_name(view);
        SCOPED_TRACE(name);
        auto scene = load_scene(kSource / view["scene"].get<std::string>());
        ASSERT_TRUE(scene.ok()) << scene.error();
        Image8 image = render_view(scene.value(), view, spec["size"][0], spec["size"][1]);
        ASSERT_TRUE(write_image(artifacts / (name + ".png"), image).ok());

        std::filesystem::path reference_path = kSource / "tests/references" / (name + ".png");
        if (update || !std::filesystem::exists(reference_path)) {
            ASSERT_TRUE(write_image(reference_path, image).ok());
            if (!update) ADD_FAILURE() << "no reference existed; wrote " << reference_path << ": look at it and commit it";
            continue;
        }
        auto reference = read_image(reference_path);
        ASSERT_TRUE(reference.ok()) << reference.error();
        expect_close(image, reference.value(), spec);
    }
}

// Every view three ways: the scene's own kernel with cached shadows (the default), the general
// kernel, and a shadow ray for every lit point. The specialised kernel must draw exactly what the
// general one draws; the cache may only miss occluders smaller than a cell, which these views,
// and an avatar standing in them, must not show.
TEST(References, KernelVariantsAndCachedShadowsAgree) {
    nlohmann::json spec = read_views();
    const int width = spec["size"][0], height = spec["size"][1];
    const auto artifacts = artifact_dir("cached-shadows");
    std::string loaded_path;
    std::optional<Scene> scene;
    std::optional<Renderer> renderer;
    for (const auto& view : spec["views"]) {
        std::string name = view_name(view);
        SCOPED_TRACE(name);
        if (loaded_path != view["scene"].get<std::string>()) {
            loaded_path = view["scene"].get<std::string>();
            renderer.reset();
            auto loaded = load_scene(kSource / loaded_path);
            ASSERT_TRUE(loaded.ok()) << loaded.error();
            scene.emplace(std::move(loaded.value()));
            renderer.emplace(*scene);
        }
        RenderSettings general, exact;
        general.specialised_kernel = false;
        exact.cached_shadows = false;
        Image8 image = render_view(*scene, *renderer, view, width, height);
        EXPECT_EQ(image.pixels, render_view(*scene, *renderer, view, width, height, 1, {}, general).pixels)
            << "the specialised kernel drew something the general one did not";
        Image8 traced = render_view(*scene, *renderer, view, width, height, 1, {}, exact);
        ASSERT_TRUE(write_image(artifacts / (name + "-exact.png"), traced).ok());
        auto difference = compare_images(image, traced);
        ASSERT_TRUE(difference.ok()) << difference.error();
        EXPECT_GE(difference->psnr_db, kCachedShadowMinPsnr);
        EXPECT_LE(difference->bad_pixel_fraction, kCachedShadowMaxBad);
    }
}

}  // namespace
}  // namespace bolyai
