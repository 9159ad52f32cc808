// The scene format's nodes that stand on their own (scenes/schema.json), each read into its
// value: the file's JSON, boxes and quads as meshes, transforms, lights, a region's kind and
// parameters, and Blender's dotted custom properties. scene/load.cpp builds a scene from them.
// Each throws JsonError, naming the file, the JSON path and what was expected.
#pragma once

#include <filesystem>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "scene/scene.h"
#include "util/json_node.h"

namespace bolyai {

// The scene file's JSON; a syntax error is named by its line and column.
nlohmann::json read_scene_document(const std::filesystem::path& path);

// A box or quad whose corners are taken relative to offset (the anchor, or 0 for a mesh that is
// transformed later); textures tile as make_box and make_quad tile them (scene/mesh.h).
TriangleMesh read_box(const JsonNode& node, float uv_scale, const glm::dvec3& offset);
TriangleMesh read_quad(const JsonNode& node, float uv_scale, const glm::dvec3& offset);

Similarity read_similarity(const JsonNode& node);

// A point light's position is taken relative to the anchor.
Light read_light(const JsonNode& node, const glm::dvec3& anchor);

// A region's kind and parameters (its mesh left empty) from r, whose other allowed fields are
// name, kind and extra; a scaling region's ceiling is taken relative to the anchor's height.
Region region_fields(const JsonNode& r, std::vector<const char*> extra, double anchor_y);

// Blender's custom properties are flat: "transform.translation" stands for
// {"transform": {"translation": ...}}, so that every field can be typed in its panel.
nlohmann::json nested_at_dots(const nlohmann::json& flat, const JsonNode& where);

}  // namespace bolyai
