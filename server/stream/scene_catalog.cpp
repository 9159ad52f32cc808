#include "stream/scene_catalog.h"

#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>

#include "scene/load.h"

namespace bolyai {

Expected<SceneCatalog> SceneCatalog::scan(const std::filesystem::path& dir) {
    std::error_code error;
    if (!std::filesystem::is_directory(dir, error)) return Error{dir.string() + ": not a folder of scenes"};
    SceneCatalog catalog;
    for (const auto& file : std::filesystem::recursive_directory_iterator(dir, error)) {
        if (!file.is_regular_file() || file.path().extension() != ".json") continue;
        std::ifstream in(file.path());
        nlohmann::json document = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
        if (!document.is_object() || document.value("format", "") != "bolyai-scene/1") continue;  // schema.json and others
        CatalogEntry entry;
        entry.id = file.path().stem().string();
        entry.name = document.value("name", entry.id);
        // Loading the scene checks these fields; the catalog only passes on the ones that are text.
        auto text = [&](const char* key) {
            auto found = document.find(key);
            return found != document.end() && found->is_string() ? found->get<std::string>() : std::string();
        };
        entry.description = text("description");
        entry.hint = text("hint");
        entry.path = file.path();
        bool thesis = file.path().parent_path().filename() == "thesis";
        if (thesis && !entry.id.empty() && entry.id[0] >= '1' && entry.id[0] <= '8') entry.key = entry.id[0] - '0';
        for (const auto& other : catalog.entries_)
            if (other.id == entry.id)
                return Error{entry.path.string() + ": scene id '" + entry.id + "' is also " + other.path.string()};
        catalog.entries_.push_back(std::move(entry));
    }
    if (error) return Error{dir.string() + ": " + error.message()};
    std::sort(catalog.entries_.begin(), catalog.entries_.end(), [](const CatalogEntry& a, const CatalogEntry& b) {
        return std::make_pair(a.key == 0, a.id) < std::make_pair(b.key == 0, b.id);
    });
    return catalog;
}

const CatalogEntry* SceneCatalog::find(const std::string& id) const {
    for (const auto& entry : entries_)
        if (entry.id == id) return &entry;
    return nullptr;
}

std::shared_ptr<const LoadedScene> SceneCatalog::loaded(const std::string& id) const {
    std::lock_guard lock(*mutex_);
    auto found = loaded_.find(id);
    return found == loaded_.end() ? nullptr : found->second;
}

Expected<std::shared_ptr<const LoadedScene>> SceneCatalog::load(const std::string& id) {
    const CatalogEntry* entry = find(id);
    if (!entry) return Error{"no scene '" + id + "' in the catalog"};
    {
        std::lock_guard lock(*mutex_);
        if (auto found = loaded_.find(id); found != loaded_.end()) return found->second;
    }
    // Loading takes a while (textures, the sky): outside the lock, so other scenes stay available.
    auto scene = load_scene(entry->path);
    if (!scene) return Error{scene.error()};
    auto loaded = std::make_shared<const LoadedScene>(std::move(scene.value()));
    std::lock_guard lock(*mutex_);
    return loaded_.try_emplace(id, loaded).first->second;
}

}  // namespace bolyai
