// glTF 2.0 files (.gltf with its buffers and images, or one .glb), read with tinygltf: the
// triangles of every mesh node of the file's scene in world space (node transforms applied),
// their normals and base-colour texture coordinates, materials' base colour (factor, texture),
// and each node's custom properties (glTF "extras", Blender's custom properties), through which
// a node says it is a portal or a region (scene/load.cpp reads them).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.h"
#include "scene/scene.h"
#include "util/expected.h"

namespace bolyai {

struct GltfMaterial {
    std::string name;
    glm::vec4 base_colour{1};  // linear RGBA factor
    int image = -1;            // base-colour texture: into GltfFile::images, or -1
    float metallic = 1, roughness = 1;
};

// One primitive of a mesh node, in the file's world coordinates.
struct GltfPrimitive {
    int node = 0;
    TriangleMesh mesh;  // normals where the file gives them; none means flat, as glTF says
    int material = -1;  // into GltfFile::materials, or -1 (glTF's default material)
};

struct GltfNode {
    std::string name;
    std::string extras;  // the node's extras as JSON text, empty if it has none
};

struct GltfFile {
    std::vector<GltfNode> nodes;  // every node of the file, by glTF index
    std::vector<GltfPrimitive> primitives;
    std::vector<GltfMaterial> materials;
    std::vector<Image8> images;  // sRGB, as decoded (empty where no material uses one)
    std::size_t degenerate_triangles = 0;  // dropped: zero area
    std::vector<std::string> warnings;
};

// images_limits bounds each image before it is decoded.
Expected<GltfFile> read_gltf(const std::filesystem::path& path, const ImageLimits& image_limits);

// The image with each pixel's linear colour multiplied by factor (a material's base colour
// factor applied to its texture), back in sRGB.
Image8 tinted_image(const Image8& srgb, const glm::vec3& factor);

}  // namespace bolyai
