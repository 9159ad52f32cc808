// The scenes a server offers: every scene file under a folder, by id (the file's stem), loaded
// on first use and then shared read-only by every room that shows it.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "scene/scene.h"
#include "space/body.h"
#include "space/ray_scene.h"
#include "util/expected.h"

namespace bolyai {

// A scene ready for rooms: immutable once built, so render and simulation threads share it.
struct LoadedScene {
    explicit LoadedScene(Scene loaded) : scene(std::move(loaded)), rays(scene), bodies(scene, rays), renderer(scene) {}
    Scene scene;
    RayScene rays;
    BodySpace bodies;
    Renderer renderer;
};

struct CatalogEntry {
    std::string id, name;
    int key = 0;  // 1-8 for the thesis scenes (their file names start with the digit), else 0
    std::filesystem::path path;
};

class SceneCatalog {
public:
    // Lists scene files in dir and its subfolders (not loading them yet): *.json with
    // "format": "bolyai-scene/1". Ids must be unique.
    static Expected<SceneCatalog> scan(const std::filesystem::path& dir);

    const std::vector<CatalogEntry>& entries() const { return entries_; }
    const CatalogEntry* find(const std::string& id) const;
    // Loads (once) and returns the scene; a scene that fails to load says why, every time.
    Expected<std::shared_ptr<const LoadedScene>> load(const std::string& id);

private:
    std::vector<CatalogEntry> entries_;
    std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
    std::map<std::string, std::shared_ptr<const LoadedScene>> loaded_;
};

}  // namespace bolyai
