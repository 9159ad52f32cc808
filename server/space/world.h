// A scene with what transport needs of it: the Embree scene and the body space. Immutable once
// built, so simulation and render threads share it.
#pragma once

#include "scene/scene.h"
#include "space/body.h"
#include "space/ray_scene.h"

namespace bolyai {

struct World {
    explicit World(Scene loaded) : scene(std::move(loaded)), rays(scene), bodies(scene, rays) {}
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    Scene scene;
    RayScene rays;
    BodySpace bodies;
};

}  // namespace bolyai
