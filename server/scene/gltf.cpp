#include "scene/gltf.h"

#include <cstring>
#include <functional>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include "image/colour.h"
#include "scene/mesh.h"

namespace bolyai {
namespace {

struct ImageSink {
    std::vector<Image8>* images;
    ImageLimits limits;
};

// tinygltf hands every image's bytes (embedded or from its file) here: decoded by ours, with the
// scene's limits checked before decoding, into GltfFile::images.
bool decode_gltf_image(tinygltf::Image* image, const int index, std::string* error, std::string*, int, int,
                       const unsigned char* bytes, int size, void* user) {
    auto* sink = static_cast<ImageSink*>(user);
    auto decoded = decode_image({bytes, std::size_t(size)}, sink->limits);
    if (!decoded) {
        *error += "image " + std::to_string(index) + (image->uri.empty() ? "" : " ('" + image->uri + "')") + ": " +
                  decoded.error() + "\n";
        return false;
    }
    if (sink->images->size() <= std::size_t(index)) sink->images->resize(index + 1);
    image->width = decoded->width, image->height = decoded->height, image->component = 3, image->bits = 8;
    (*sink->images)[index] = std::move(decoded.value());
    return true;
}

class Reader {
public:
    Reader(const tinygltf::Model& model, std::string source) : model_(model), source_(std::move(source)) {}

    // Element i of an accessor as floats (normalised integers scaled to 0..1), count components.
    Expected<std::vector<float>> floats(int accessor_index, int components, const char* what) const {
        auto located = locate(accessor_index, what);
        if (!located) return Error{located.error()};
        const tinygltf::Accessor& accessor = model_.accessors[accessor_index];
        if (tinygltf::GetNumComponentsInType(accessor.type) != components)
            return fail(std::string(what) + ": expected " + std::to_string(components) + " components per element");
        std::vector<float> values(accessor.count * components);
        const int type = accessor.componentType;
        const std::size_t size = tinygltf::GetComponentSizeInBytes(type);
        for (std::size_t i = 0; i < accessor.count; ++i)
            for (int c = 0; c < components; ++c) {
                const unsigned char* at = located->first + i * located->second + c * size;
                float value;
                if (type == TINYGLTF_COMPONENT_TYPE_FLOAT) {
                    std::memcpy(&value, at, 4);
                } else if (accessor.normalized && type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
                    value = float(*at) / 255;
                } else if (accessor.normalized && type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
                    std::uint16_t v;
                    std::memcpy(&v, at, 2);
                    value = float(v) / 65535;
                } else {
                    return fail(std::string(what) + ": expected float or normalised unsigned components");
                }
                if (!std::isfinite(value)) return fail(std::string(what) + ": element " + std::to_string(i) + " is not finite");
                values[i * components + c] = value;
            }
        return values;
    }

    Expected<std::vector<std::uint32_t>> indices(int accessor_index, std::size_t vertex_count) const {
        auto located = locate(accessor_index, "indices");
        if (!located) return Error{located.error()};
        const tinygltf::Accessor& accessor = model_.accessors[accessor_index];
        std::vector<std::uint32_t> values(accessor.count);
        for (std::size_t i = 0; i < accessor.count; ++i) {
            const unsigned char* at = located->first + i * located->second;
            switch (accessor.componentType) {
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: values[i] = *at; break;
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                    std::uint16_t v;
                    std::memcpy(&v, at, 2);
                    values[i] = v;
                    break;
                }
                case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: std::memcpy(&values[i], at, 4); break;
                default: return fail("indices: expected unsigned byte, short or int components");
            }
            if (values[i] >= vertex_count)
                return fail("indices: index " + std::to_string(values[i]) + " is past the primitive's " +
                            std::to_string(vertex_count) + " vertices");
        }
        return values;
    }

    Error fail(const std::string& what) const { return Error{source_ + ": " + what}; }

private:
    // Where the accessor's first element starts and the stride between elements, with the whole
    // range checked against its buffer.
    Expected<std::pair<const unsigned char*, std::size_t>> locate(int index, const char* what) const {
        if (index < 0 || std::size_t(index) >= model_.accessors.size())
            return fail(std::string(what) + ": no accessor " + std::to_string(index));
        const tinygltf::Accessor& accessor = model_.accessors[index];
        if (accessor.sparse.isSparse) return fail(std::string(what) + ": sparse accessors are not supported");
        if (accessor.bufferView < 0 || std::size_t(accessor.bufferView) >= model_.bufferViews.size())
            return fail(std::string(what) + ": the accessor has no buffer view");
        const tinygltf::BufferView& view = model_.bufferViews[accessor.bufferView];
        if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size())
            return fail(std::string(what) + ": the buffer view has no buffer");
        const auto& data = model_.buffers[view.buffer].data;
        const int stride = accessor.ByteStride(view);
        const int element = tinygltf::GetComponentSizeInBytes(accessor.componentType) *
                            tinygltf::GetNumComponentsInType(accessor.type);
        if (stride <= 0 || element <= 0) return fail(std::string(what) + ": the accessor's layout is invalid");
        const std::size_t start = view.byteOffset + accessor.byteOffset;
        const std::size_t end = accessor.count == 0 ? start : start + (accessor.count - 1) * stride + element;
        if (end > view.byteOffset + view.byteLength || end > data.size())
            return fail(std::string(what) + ": the accessor reaches past its buffer");
        return std::make_pair(data.data() + start, std::size_t(stride));
    }

    const tinygltf::Model& model_;
    std::string source_;
};

glm::dmat4 local_transform(const tinygltf::Node& node) {
    if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major, as glm
    glm::dmat4 m(1.0);
    if (node.translation.size() == 3) m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (node.rotation.size() == 4)  // x, y, z, w
        m *= glm::mat4_cast(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
    if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

// A primitive's triangles as the mode lists them: triangles, strips or fans.
Expected<std::vector<glm::uvec3>> triangles_of(int mode, const std::vector<std::uint32_t>& order, const Reader& reader) {
    std::vector<glm::uvec3> triangles;
    const std::size_t n = order.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) return reader.fail("a triangle list's index count is not a multiple of 3");
        for (std::size_t i = 0; i + 2 < n; i += 3) triangles.emplace_back(order[i], order[i + 1], order[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < n; ++i)
            triangles.push_back(i % 2 == 0 ? glm::uvec3(order[i], order[i + 1], order[i + 2])
                                           : glm::uvec3(order[i + 1], order[i], order[i + 2]));
    } else {
        for (std::size_t i = 1; i + 1 < n; ++i) triangles.emplace_back(order[0], order[i], order[i + 1]);
    }
    return triangles;
}

Expected<GltfPrimitive> read_primitive(const tinygltf::Primitive& primitive, int node, const glm::dmat4& world,
                                       const Reader& reader, std::size_t& degenerate) {
    auto attribute = [&](const char* name) {
        auto found = primitive.attributes.find(name);
        return found == primitive.attributes.end() ? -1 : found->second;
    };
    GltfPrimitive result;
    result.node = node;
    result.material = primitive.material;
    TriangleMesh& mesh = result.mesh;
    auto positions = reader.floats(attribute("POSITION"), 3, "POSITION");
    if (!positions) return Error{positions.error()};
    const std::size_t count = positions->size() / 3;
    // Positions by the full transform; normals by its inverse transpose (non-uniform scales too);
    // a mirroring transform turns the winding over, so faces are wound back.
    const glm::dmat3 normal_map = glm::transpose(glm::inverse(glm::dmat3(world)));
    const bool mirrored = glm::determinant(glm::dmat3(world)) < 0;
    for (std::size_t v = 0; v < count; ++v)
        mesh.positions.push_back(glm::vec3(world * glm::dvec4((*positions)[3 * v], (*positions)[3 * v + 1], (*positions)[3 * v + 2], 1)));
    if (attribute("NORMAL") >= 0) {
        auto normals = reader.floats(attribute("NORMAL"), 3, "NORMAL");
        if (!normals) return Error{normals.error()};
        if (normals->size() != positions->size()) return reader.fail("NORMAL and POSITION differ in count");
        for (std::size_t v = 0; v < count; ++v) {
            const glm::dvec3 n = normal_map * glm::dvec3((*normals)[3 * v], (*normals)[3 * v + 1], (*normals)[3 * v + 2]);
            const double length = glm::length(n);
            mesh.normals.push_back(length > 0 ? glm::vec3(n / length) : glm::vec3(0));
        }
    }
    if (attribute("TEXCOORD_0") >= 0) {
        auto uvs = reader.floats(attribute("TEXCOORD_0"), 2, "TEXCOORD_0");
        if (!uvs) return Error{uvs.error()};
        if (uvs->size() / 2 != count) return reader.fail("TEXCOORD_0 and POSITION differ in count");
        // glTF's v counts down from the image's top row, as our texture lookups do.
        for (std::size_t v = 0; v < count; ++v) mesh.uvs.emplace_back((*uvs)[2 * v], (*uvs)[2 * v + 1]);
    }
    std::vector<std::uint32_t> order;
    if (primitive.indices >= 0) {
        auto indices = reader.indices(primitive.indices, count);
        if (!indices) return Error{indices.error()};
        order = std::move(indices.value());
    } else {
        for (std::size_t v = 0; v < count; ++v) order.push_back(std::uint32_t(v));
    }
    auto triangles = triangles_of(primitive.mode, order, reader);
    if (!triangles) return Error{triangles.error()};
    for (glm::uvec3 t : *triangles) {
        mesh.triangles.push_back(mirrored ? glm::uvec3(t.x, t.z, t.y) : t);
        if (is_degenerate_triangle(mesh, mesh.triangles.size() - 1)) {
            mesh.triangles.pop_back();
            ++degenerate;
        }
    }
    mesh.source_lines.assign(mesh.triangles.size(), 0);
    // A vertex whose normal is zero gets its face's, through the creases of a flat mesh.
    if (!mesh.normals.empty()) {
        const std::vector<glm::vec3> faces = crease_normals(mesh, 0);
        for (std::size_t c = 0; c < 3 * mesh.triangles.size(); ++c) {
            glm::vec3& n = mesh.normals[mesh.triangles[c / 3][c % 3]];
            if (n == glm::vec3(0)) n = faces[c];
        }
        drop_flat_normals(mesh);
    }
    return result;
}

}  // namespace

Image8 tinted_image(const Image8& srgb, const glm::vec3& factor) {
    Image8 tinted = srgb;
    std::uint8_t table[3][256];
    for (int c = 0; c < 3; ++c)
        for (int level = 0; level < 256; ++level)
            table[c][level] = linear_to_srgb8(srgb_to_linear(float(level) / 255) * factor[c]);
    for (std::size_t i = 0; i < tinted.pixels.size(); ++i) tinted.pixels[i] = table[i % 3][tinted.pixels[i]];
    return tinted;
}

Expected<GltfFile> read_gltf(const std::filesystem::path& path, const ImageLimits& image_limits) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    GltfFile file;
    ImageSink sink{&file.images, image_limits};
    loader.SetImageLoader(&decode_gltf_image, &sink);
    loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
    std::string errors, warnings;
    const std::string extension = path.extension().string();
    const bool binary = extension == ".glb" || extension == ".GLB";
    const bool loaded = binary ? loader.LoadBinaryFromFile(&model, &errors, &warnings, path.string())
                               : loader.LoadASCIIFromFile(&model, &errors, &warnings, path.string());
    if (!loaded || !errors.empty())
        return Error{path.string() + ": " + (errors.empty() ? "not a readable glTF file" : errors)};
    if (!warnings.empty()) file.warnings.push_back(path.string() + ": " + warnings);
    file.images.resize(model.images.size());

    for (const tinygltf::Material& material : model.materials) {
        GltfMaterial result;
        result.name = material.name;
        const auto& pbr = material.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
            result.base_colour = {pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2], pbr.baseColorFactor[3]};
        result.metallic = float(pbr.metallicFactor), result.roughness = float(pbr.roughnessFactor);
        const int texture = pbr.baseColorTexture.index;
        if (texture >= 0 && std::size_t(texture) < model.textures.size()) {
            const int source = model.textures[texture].source;
            if (source >= 0 && std::size_t(source) < file.images.size()) result.image = source;
            if (pbr.baseColorTexture.texCoord != 0)
                file.warnings.push_back(path.string() + ": material '" + material.name +
                                        "' reads its base colour through TEXCOORD_" +
                                        std::to_string(pbr.baseColorTexture.texCoord) + "; TEXCOORD_0 is used");
        }
        file.materials.push_back(result);
    }
    for (const tinygltf::Node& node : model.nodes) file.nodes.push_back({node.name, node.extras_json_string});

    Reader reader(model, path.string());
    std::vector<bool> visited(model.nodes.size(), false);
    std::function<Expected<void>(int, const glm::dmat4&)> visit = [&](int index, const glm::dmat4& parent) -> Expected<void> {
        if (index < 0 || std::size_t(index) >= model.nodes.size()) return reader.fail("no node " + std::to_string(index));
        if (visited[index]) return reader.fail("node " + std::to_string(index) + " is reached twice (a cycle, or shared)");
        visited[index] = true;
        const tinygltf::Node& node = model.nodes[index];
        const glm::dmat4 world = parent * local_transform(node);
        if (node.mesh >= 0 && std::size_t(node.mesh) < model.meshes.size())
            for (const tinygltf::Primitive& primitive : model.meshes[node.mesh].primitives) {
                const bool triangles = primitive.mode == TINYGLTF_MODE_TRIANGLES || primitive.mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
                                       primitive.mode == TINYGLTF_MODE_TRIANGLE_FAN;
                if (!triangles) {
                    file.warnings.push_back(path.string() + ": node '" + node.name + "': a primitive of points or lines is left out");
                    continue;
                }
                auto read = read_primitive(primitive, index, world, reader, file.degenerate_triangles);
                if (!read) return Error{path.string() + ": node '" + node.name + "': " + read.error().substr(path.string().size() + 2)};
                if (!read->mesh.triangles.empty()) file.primitives.push_back(std::move(read.value()));
            }
        for (int child : node.children)
            if (auto done = visit(child, world); !done) return done;
        return {};
    };
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (std::size_t(scene) < model.scenes.size())
        for (int root : model.scenes[scene].nodes)
            if (auto done = visit(root, glm::dmat4(1.0)); !done) return Error{done.error()};
    if (file.primitives.empty()) return Error{path.string() + ": the file's scene has no triangles"};
    if (file.degenerate_triangles > 0)
        file.warnings.push_back(path.string() + ": dropped " + std::to_string(file.degenerate_triangles) +
                                " degenerate triangles (zero area)");
    return file;
}

}  // namespace bolyai
