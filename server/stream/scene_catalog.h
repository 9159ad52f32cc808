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
#include "space/world.h"
#include "util/expected.h"

namespace bolyai {

// A scene ready for rooms and their frames: its world and a renderer of it, sharing the world's
// Embree scene. Immutable once built, so simulation and render threads share it.
struct LoadedScene {
    explicit LoadedScene(Scene loaded) : world(std::move(loaded)), renderer(world.scene, world.rays) {}
    World world;
    Renderer renderer;
};

// The world of a loaded scene, sharing its ownership: what rooms need, without the renderer.
inline std::shared_ptr<const World> world_of(const std::shared_ptr<const LoadedScene>& loaded) {
    return std::shared_ptr<const World>(loaded, &loaded->world);
}

struct CatalogEntry {
    std::string id, name;
    std::string description, hint;  // the file's, for the page's start card; empty when absent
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
    // Loads (once) and returns the scene; a scene that fails to load says why, every time. Blocks
    // while it loads; safe to call from several threads.
    Expected<std::shared_ptr<const LoadedScene>> load(const std::string& id);
    // The scene if it is loaded already, else null; never blocks on a load.
    std::shared_ptr<const LoadedScene> loaded(const std::string& id) const;

private:
    std::vector<CatalogEntry> entries_;
    std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
    std::map<std::string, std::shared_ptr<const LoadedScene>> loaded_;
};

}  // namespace bolyai
