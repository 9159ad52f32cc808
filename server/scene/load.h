// Reads and validates a scene file (format bolyai-scene/1, documented in scenes/schema.json).
// Every failure names the file, the JSON path or OBJ line, and what was expected.
#pragma once

#include <filesystem>

#include "scene/scene.h"
#include "util/expected.h"

namespace bolyai {

Expected<Scene> load_scene(const std::filesystem::path& scene_file);

}  // namespace bolyai
