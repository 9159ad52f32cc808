// A scene with its Embree scene and body space, for tests of bodies.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "scene/load.h"
#include "space/body.h"
#include "space/ray_scene.h"

namespace bolyai {

struct BodyWorld {
    Scene scene;
    std::unique_ptr<RayScene> rays;
    std::unique_ptr<BodySpace> space;

    explicit BodyWorld(Scene s) : scene(std::move(s)) {
        rays = std::make_unique<RayScene>(scene);
        space = std::make_unique<BodySpace>(scene, *rays);
    }
};

// A thesis scene of scenes/thesis/, as the loader reads it.
inline Scene thesis_scene(const std::string& name) {
    auto loaded = load_scene(std::filesystem::path(BOLYAI_SOURCE_DIR) / "scenes/thesis" / name);
    EXPECT_TRUE(loaded.ok()) << loaded.error();
    return std::move(loaded.value());
}

}  // namespace bolyai
