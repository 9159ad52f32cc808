#include "scene/load.h"

#include <cmath>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "image/procedural.h"
#include "scene/gltf.h"
#include "scene/mesh.h"
#include "scene/obj.h"
#include "scene/scene_nodes.h"
#include "util/json_node.h"

namespace bolyai {
namespace {

using nlohmann::json;

// Images are checked against these before they are decoded. A texture of 4096 x 4096 pixels,
// its mip levels and borders hold some 22 million texels, and 64 of them stay below the 2^31
// that the renderer's texel gathers can index (render/texture.h).
constexpr ImageLimits kTextureLimits{16384, std::size_t(1) << 24};
constexpr std::size_t kMaxTextures = 64;
// A cross of six faces of at most 4096 x 4096.
constexpr ImageLimits kCubeCrossLimits{4 * 4096, 12 * (std::size_t(1) << 24)};

// The loader's complaints are JsonNode's (util/json_node.h), with its own about files and meshes.
using SceneError = JsonError;
using Node = JsonNode;

class SceneReader {
public:
    explicit SceneReader(const std::filesystem::path& path) : path_(path), dir_(path.parent_path()) {}

    Scene read() {
        const json document = read_scene_document(path_);
        Node root(document, path_.string(), "");
        root.object({"format", "name", "description", "hint", "floor_y", "eye_height", "body_radius", "walk_speed", "fov_deg",
                     "start", "ambient", "max_portal_depth", "exhausted_colour", "sky", "textures", "materials",
                     "objects", "imports", "lights", "portals", "regions"});
        if (root["format"].string() != "bolyai-scene/1") root["format"].fail("expected \"bolyai-scene/1\"");
        read_ahead_obj_files(document);
        scene_.source_path = path_.string();
        scene_.name = root["name"].string();
        if (scene_.name.empty()) root["name"].fail("expected a non-empty name");
        if (root.has("description")) scene_.description = root["description"].string();
        if (root.has("hint")) root["hint"].string();  // what to try: shown by the page, from the catalog
        if (root.has("floor_y")) scene_.floor_y = root["floor_y"].number();
        if (root.has("eye_height")) scene_.eye_height = root["eye_height"].positive();
        if (root.has("body_radius")) scene_.body_radius = root["body_radius"].positive();
        if (root.has("walk_speed")) scene_.walk_speed = root["walk_speed"].positive();
        if (root.has("fov_deg")) {
            scene_.fov_deg = root["fov_deg"].positive();
            if (scene_.fov_deg >= 180) root["fov_deg"].fail("expected a field of view below 180 degrees");
        }
        if (root.has("start")) read_start(root["start"]);
        choose_anchor();
        if (root.has("ambient")) scene_.ambient = root["ambient"].colour();
        if (root.has("max_portal_depth")) scene_.max_portal_depth = int(root["max_portal_depth"].integer(0, 4096));
        if (root.has("exhausted_colour")) scene_.exhausted_colour = root["exhausted_colour"].colour();
        if (root.has("sky")) read_sky(root["sky"]);
        if (root.has("textures")) read_textures(root["textures"]);
        if (root.has("materials")) read_materials(root["materials"]);
        if (root.has("objects")) read_objects(root["objects"]);
        if (root.has("lights")) read_lights(root["lights"]);
        if (root.has("portals")) read_portals(root["portals"]);
        if (root.has("regions")) read_regions(root["regions"]);
        if (root.has("imports")) read_imports(root["imports"]);
        if (scene_.objects.empty() && !root.has("objects")) root["objects"];  // reports the missing objects
        return std::move(scene_);
    }

private:
    std::filesystem::path resolve(const Node& node) const {
        std::filesystem::path relative = node.string();
        std::filesystem::path full = dir_ / relative;
        if (!std::filesystem::is_regular_file(full)) node.fail("file not found: '" + full.string() + "'");
        return full;
    }

    // Scene coordinates start at the anchor, a point near the start: rays and geometry are float,
    // and floats far from their origin are coarse (1e6 units out, a float's step is 1/16). It
    // is the start rounded to whole multiples of kAnchorGrid, a power of two, so that subtracting
    // it from the file's numbers is exact and a scene that starts within half of it from the
    // origin keeps the file's coordinates exactly; 2048 units is the size of the scenes here (the
    // thesis' tunnels start 650 and 750 units out), so what is left relative to the anchor is no
    // larger than such a scene's own coordinates.
    void choose_anchor() {
        constexpr double kAnchorGrid = 2048;
        scene_.anchor = glm::round(scene_.start.position / kAnchorGrid) * kAnchorGrid;
        scene_.start.position -= scene_.anchor;
        scene_.floor_y -= scene_.anchor.y;
    }
    // The same map in scene coordinates: x -> M(x + A) - A.
    Similarity relative(const Similarity& m) const {
        Similarity r = m;
        r.translation = m.apply_point(scene_.anchor) - scene_.anchor;
        return r;
    }

    void read_start(const Node& node) {
        node.object({"position", "yaw_deg", "pitch_deg"});
        if (node.has("position")) scene_.start.position = node["position"].vec3();
        if (node.has("yaw_deg")) scene_.start.yaw_deg = node["yaw_deg"].number();
        if (node.has("pitch_deg")) {
            scene_.start.pitch_deg = node["pitch_deg"].number();
            if (std::abs(scene_.start.pitch_deg) > 89.9) node["pitch_deg"].fail("expected a pitch from -89.9 to 89.9 degrees");
        }
    }

    void read_sky(const Node& node) {
        node.object({"colour", "cube_cross", "procedural", "size", "seed"});
        int sources = node.has("colour") + node.has("cube_cross") + node.has("procedural");
        if (sources != 1) node.fail("expected exactly one of 'colour', 'cube_cross', 'procedural'");
        if (node.has("colour")) {
            scene_.sky.kind = SkyKind::Colour;
            scene_.sky.colour = node["colour"].colour();
            return;
        }
        scene_.sky.kind = SkyKind::CubeCross;
        if (node.has("cube_cross")) {
            auto image = read_image(resolve(node["cube_cross"]), kCubeCrossLimits);
            if (!image) node["cube_cross"].fail(image.error());
            if (image->width % 4 != 0 || image->height % 3 != 0 || image->width / 4 != image->height / 3)
                node["cube_cross"].fail("expected a 4:3 cross layout image (width/4 == height/3), got " +
                                        std::to_string(image->width) + "x" + std::to_string(image->height));
            scene_.sky.cube_cross = std::move(image.value());
            return;
        }
        node["procedural"].one_of({"stars"});
        int size = node.has("size") ? int(node["size"].integer(8, 2048)) : 512;
        auto seed = node.has("seed") ? std::uint32_t(node["seed"].integer(0, 0xffffffffL)) : 1u;
        scene_.sky.cube_cross = *shared_star_sky(size, seed);
    }

    void read_textures(const Node& node) {
        node.raw().is_object() ? void() : node.fail("expected an object of named textures");
        if (node.raw().size() > kMaxTextures)
            node.fail("expected at most " + std::to_string(kMaxTextures) + " textures, got " + std::to_string(node.raw().size()));
        for (const auto& item : node.raw().items()) {
            Node texture = node[item.key()];
            texture.object({"file", "procedural", "size", "seed"});
            if (texture.has("file") == texture.has("procedural")) texture.fail("expected exactly one of 'file', 'procedural'");
            TextureImage loaded{item.key(), {}};
            if (texture.has("file")) {
                if (texture.has("size") || texture.has("seed")) texture.fail("'size' and 'seed' apply to procedural textures only");
                auto image = read_image(resolve(texture["file"]), kTextureLimits);
                if (!image) texture["file"].fail(image.error());
                loaded.image = std::move(image.value());
            } else {
                const Expected<ProceduralTexture> kind = parse_procedural_texture(texture["procedural"].string());
                if (!kind) texture["procedural"].fail(kind.error());
                int size = texture.has("size") ? int(texture["size"].integer(8, 4096)) : 512;
                auto seed = texture.has("seed") ? std::uint32_t(texture["seed"].integer(0, 0xffffffffL)) : 1u;
                loaded.image = generate_texture(*kind, size, seed);
            }
            texture_index_[item.key()] = int(scene_.textures.size());
            scene_.textures.push_back(std::move(loaded));
        }
    }

    void read_materials(const Node& node) {
        node.raw().is_object() ? void() : node.fail("expected an object of named materials");
        for (const auto& item : node.raw().items()) {
            Node m = node[item.key()];
            m.object({"albedo", "texture", "ka", "kd", "ks", "ns"});
            Material material;
            material.name = item.key();
            if (m.has("albedo")) material.albedo = m["albedo"].colour();
            if (m.has("texture")) {
                std::string name = m["texture"].string();
                auto found = texture_index_.find(name);
                if (found == texture_index_.end()) m["texture"].fail("no texture named '" + name + "' in /textures");
                material.texture = found->second;
            }
            if (m.has("ka")) material.ka = m["ka"].single(m["ka"].non_negative());
            if (m.has("kd")) material.kd = m["kd"].single(m["kd"].non_negative());
            if (m.has("ks")) material.ks = m["ks"].single(m["ks"].non_negative());
            if (m.has("ns")) material.ns = m["ns"].single(m["ns"].non_negative());
            material_index_[item.key()] = int(scene_.materials.size());
            scene_.materials.push_back(material);
        }
    }

    // A mesh for a portal or region (not shaded): any source, one mesh.
    TriangleMesh read_mesh(const Node& node) {
        node.object({"obj", "box", "quad", "uv_scale", "transform", "crease_deg"});
        int sources = node.has("obj") + node.has("box") + node.has("quad");
        if (sources != 1) node.fail("expected exactly one of 'obj', 'box', 'quad'");
        if (node.has("obj")) {
            std::vector<ObjPart> parts = read_obj_parts(node);
            std::vector<const TriangleMesh*> meshes;
            for (const ObjPart& part : parts) meshes.push_back(&part.mesh);
            return merge_meshes(meshes);
        }
        if (node.has("crease_deg")) node["crease_deg"].fail("'crease_deg' applies to obj meshes only");
        float uv_scale = node.has("uv_scale") ? node["uv_scale"].single(node["uv_scale"].positive()) : 0;
        std::string where = node.file() + ": at " + node.pointer();
        // Boxes and quads without a transform are made relative to the anchor from their double
        // corners; with one, on the way through transform_mesh, in double too.
        const bool transformed = node.has("transform");
        const glm::dvec3 offset = transformed ? glm::dvec3(0) : scene_.anchor;
        TriangleMesh mesh = node.has("box") ? read_box(node["box"], uv_scale, offset) : read_quad(node["quad"], uv_scale, offset);
        if (transformed) transform_mesh(mesh, read_similarity(node["transform"]), scene_.anchor);
        if (auto checked = check_mesh_geometry(mesh, where); !checked) throw SceneError{checked.error()};
        return mesh;
    }

    // An OBJ mesh node's file, its faces by material, placed in the scene and checked.
    std::vector<ObjPart> read_obj_parts(const Node& node, ObjFile* file_out = nullptr) {
        if (node.has("uv_scale")) node["uv_scale"].fail("'uv_scale' applies to box and quad meshes only");
        ObjOptions options;
        if (node.has("crease_deg")) {
            options.crease_deg = node["crease_deg"].non_negative();
            if (options.crease_deg > 180) node["crease_deg"].fail("expected an angle from 0 to 180 degrees");
        }
        const auto path = resolve(node["obj"]);
        auto loaded = obj_read_ahead_ ? obj_read_ahead_->take(path, options) : read_obj_file(path, options);
        if (!loaded) throw SceneError{loaded.error()};
        scene_.warnings.insert(scene_.warnings.end(), loaded->warnings.begin(), loaded->warnings.end());
        const Similarity transform = node.has("transform") ? read_similarity(node["transform"]) : Similarity{};
        for (ObjPart& part : loaded->parts) {
            transform_mesh(part.mesh, transform, scene_.anchor);
            if (auto checked = check_mesh_geometry(part.mesh, path.string()); !checked) throw SceneError{checked.error()};
        }
        std::vector<ObjPart> parts = std::move(loaded->parts);
        if (file_out) *file_out = std::move(loaded.value());
        return parts;
    }

    // Starts reading the objects' OBJ files, on threads of their own beside the sky and the rest
    // of the scene; read_obj_parts takes them. Their nodes are checked there, in order, as ever:
    // a node that will fail is simply not read ahead, or read for nothing.
    void read_ahead_obj_files(const json& document) {
        const auto objects = document.find("objects");
        if (objects == document.end() || !objects->is_array()) return;
        std::vector<ObjReadAhead::Request> requests;
        for (const json& object : *objects) {
            const auto mesh = object.is_object() ? object.find("mesh") : object.end();
            if (mesh == object.end() || !mesh->is_object()) continue;
            const auto obj = mesh->find("obj");
            if (obj == mesh->end() || !obj->is_string()) continue;
            ObjOptions options;
            if (const auto crease = mesh->find("crease_deg"); crease != mesh->end()) {
                if (!crease->is_number()) continue;
                options.crease_deg = crease->get<double>();
            }
            const std::filesystem::path path = dir_ / std::filesystem::path(obj->get<std::string>());
            std::error_code error;
            if (std::filesystem::is_regular_file(path, error)) requests.push_back({path, options});
        }
        if (!requests.empty()) obj_read_ahead_.emplace(std::move(requests));
    }

    int material_named(const Node& node) {
        std::string material = node.string();
        auto found = material_index_.find(material);
        if (found == material_index_.end()) node.fail("no material named '" + material + "' in /materials");
        return found->second;
    }

    int add_texture_file(const Node& where, const std::string& name, const std::filesystem::path& file) {
        auto image = read_image(file, kTextureLimits);
        if (!image) where.fail(image.error());
        return add_texture_image(where, name, std::move(image.value()));
    }

    int add_texture_image(const Node& where, const std::string& name, Image8 image) {
        if (scene_.textures.size() >= kMaxTextures)
            where.fail("expected at most " + std::to_string(kMaxTextures) + " textures in all; '" + name +
                       "' would be one more");
        scene_.textures.push_back({name, std::move(image)});
        return int(scene_.textures.size()) - 1;
    }

    // A material of an OBJ's MTL as a scene material: Kd the albedo (map_Kd replacing it, as the
    // renderer's textures do), the mean of Ks the specular factor, Ns the exponent.
    int material_from_obj(const Node& where, const std::string& file, const ObjMaterial& source) {
        const std::string name = file + ":" + source.name;
        if (auto found = material_index_.find(name); found != material_index_.end()) return found->second;
        Material material;
        material.name = name;
        material.albedo = glm::max(source.diffuse, glm::vec3(0));
        material.ks = std::max(0.0f, (source.specular.x + source.specular.y + source.specular.z) / 3);
        material.ns = std::max(0.0f, source.shininess);
        if (!source.diffuse_map.empty()) {
            if (!std::filesystem::is_regular_file(source.diffuse_map))
                where.fail(file + ": material '" + source.name + "': map_Kd file not found: '" +
                           source.diffuse_map.string() + "'");
            material.texture = add_texture_file(where, name, source.diffuse_map);
        }
        material_index_[name] = int(scene_.materials.size());
        scene_.materials.push_back(material);
        return material_index_[name];
    }

    void read_objects(const Node& node) {
        node.array();
        for (std::size_t i = 0; i < node.size(); ++i) {
            Node o = node.at(i);
            o.object({"name", "mesh", "material"});
            const std::string name = o.has("name") ? o["name"].string() : "object " + std::to_string(i);
            Node mesh = o["mesh"];
            if (!(mesh.raw().is_object() && mesh.has("obj"))) {
                SceneObject object;
                object.name = name;
                object.material = material_named(o["material"]);
                object.mesh = read_mesh(mesh);
                scene_.objects.push_back(std::move(object));
                continue;
            }
            // An OBJ: one object per material its faces use, unless the scene gives one.
            mesh.object({"obj", "uv_scale", "transform", "crease_deg"});
            const int given = o.has("material") ? material_named(o["material"]) : -1;
            ObjFile file;
            std::vector<ObjPart> parts = read_obj_parts(mesh, &file);
            const std::string file_name = mesh["obj"].string();
            if (given < 0 && file.materials.empty())
                o.fail("missing field 'material': " + file_name + " names no materials of its own (mtllib, usemtl)");
            for (ObjPart& part : parts) {
                SceneObject object;
                object.name = parts.size() > 1 && part.material >= 0 ? name + "/" + file.materials[part.material].name : name;
                object.material = given >= 0        ? given
                                  : part.material >= 0 ? material_from_obj(o, file_name, file.materials[part.material])
                                                       : default_material();
                object.mesh = std::move(part.mesh);
                scene_.objects.push_back(std::move(object));
            }
        }
    }

    // For faces of an OBJ with materials that come before any usemtl (or name an unknown one).
    int default_material() {
        const std::string name = "(default)";
        if (auto found = material_index_.find(name); found != material_index_.end()) return found->second;
        material_index_[name] = int(scene_.materials.size());
        scene_.materials.push_back(Material{name});
        return material_index_[name];
    }

    void read_lights(const Node& node) {
        node.array();
        for (std::size_t i = 0; i < node.size(); ++i) scene_.lights.push_back(read_light(node.at(i), scene_.anchor));
    }

    void read_portals(const Node& node) {
        node.array();
        for (std::size_t i = 0; i < node.size(); ++i) {
            Node p = node.at(i);
            p.object({"name", "mesh", "centre", "exit", "transform", "two_way"});
            add_portal(p, read_mesh(p["mesh"]), "portal " + std::to_string(i));
        }
    }

    // p's fields (less its mesh, which is given) make the portal.
    void add_portal(const Node& p, TriangleMesh mesh, const std::string& default_name) {
        Portal portal;
        portal.name = p.has("name") ? p["name"].string() : default_name;
        portal.mesh = std::move(mesh);
        bool thesis_form = p.has("centre") || p.has("exit");
        if (thesis_form == p.has("transform")) p.fail("expected either 'centre' and 'exit' (thesis form) or 'transform'");
        if (thesis_form) {
            portal.transform.translation = p["exit"].vec3() - p["centre"].vec3();
        } else {
            portal.transform = read_similarity(p["transform"]);
        }
        portal.transform = relative(portal.transform);
        bool two_way = p.has("two_way") && p["two_way"].boolean();
        int index = int(scene_.portals.size());
        if (two_way) portal.twin = index + 1;
        scene_.portals.push_back(portal);
        if (two_way) {
            // The twin is the image of this surface; crossing it maps back by the inverse.
            Portal twin;
            twin.name = portal.name + " (return)";
            twin.mesh = portal.mesh;
            const Similarity& m = portal.transform;
            for (auto& v : twin.mesh.positions) v = glm::vec3(m.apply_point(glm::dvec3(v)));
            twin.transform = m.inverse();
            twin.twin = index;
            scene_.portals.push_back(std::move(twin));
        }
    }

    void read_regions(const Node& node) {
        node.array();
        for (std::size_t i = 0; i < node.size(); ++i) {
            Node r = node.at(i);
            // The fields first, so that a wrong one is named before the mesh is read.
            Region region = region_fields(r, {"mesh"}, scene_.anchor.y);
            add_region(r, std::move(region), read_mesh(r["mesh"]), r.pointer() + "/mesh", std::to_string(i));
        }
    }

    void add_region(const Node& r, Region region, TriangleMesh mesh, const std::string& mesh_pointer,
                    const std::string& default_suffix) {
        if (!r.has("name")) region.name += default_suffix;
        region.mesh = std::move(mesh);
        if (auto closed = check_mesh_closed(region.mesh, r.file() + ": at " + mesh_pointer); !closed)
            throw SceneError{closed.error()};
        for (std::size_t other = 0; other < scene_.regions.size(); ++other) {
            const Region& earlier = scene_.regions[other];
            if (region.warps_light() && earlier.warps_light() && closed_meshes_overlap(region.mesh, earlier.mesh))
                r.fail("this warped region overlaps the warped region at " + region_places_[other] +
                       "; regions that bend rays may not overlap");
        }
        region_places_.push_back(r.file() == path_.string() ? r.pointer() : r.file() + " " + r.pointer());
        scene_.regions.push_back(std::move(region));
    }

    // ---- glTF imports: meshes with their materials; nodes whose extras say "bolyai": "portal"
    // or "region" are elements, with the fields of the scene format's portals and regions.

    void read_imports(const Node& node) {
        node.array();
        for (std::size_t i = 0; i < node.size(); ++i) {
            Node entry = node.at(i);
            entry.object({"gltf"});
            const auto path = resolve(entry["gltf"]);
            auto file = read_gltf(path, kTextureLimits);
            if (!file) throw SceneError{file.error()};
            scene_.warnings.insert(scene_.warnings.end(), file->warnings.begin(), file->warnings.end());
            import_gltf(entry["gltf"], path, file.value());
        }
    }

    void import_gltf(const Node& where, const std::filesystem::path& path, GltfFile& file) {
        std::map<int, std::vector<GltfPrimitive*>> by_node;
        for (GltfPrimitive& primitive : file.primitives) {
            transform_mesh(primitive.mesh, Similarity{}, scene_.anchor);
            if (auto checked = check_mesh_geometry(primitive.mesh, path.string()); !checked) throw SceneError{checked.error()};
            by_node[primitive.node].push_back(&primitive);
        }
        std::map<int, int> materials;  // glTF material -> scene material
        for (auto& [index, primitives] : by_node) {
            const GltfNode& gltf_node = file.nodes[index];
            const std::string name = gltf_node.name.empty() ? "node " + std::to_string(index) : gltf_node.name;
            const std::string place = path.string() + " (node '" + name + "')";
            const std::string pointer = "/nodes/" + std::to_string(index) + "/extras";
            json extras = gltf_node.extras.empty() ? json::object() : json::parse(gltf_node.extras, nullptr, false);
            if (extras.is_discarded()) throw SceneError{place + ": at " + pointer + ": invalid JSON"};
            if (!extras.is_object() || !extras.contains("bolyai")) {
                for (GltfPrimitive* primitive : primitives) {
                    SceneObject object;
                    object.name = name;
                    auto [known, added] = materials.try_emplace(primitive->material, -1);
                    if (added) known->second = material_from_gltf(where, path, file, primitive->material);
                    object.material = known->second;
                    object.mesh = std::move(primitive->mesh);
                    scene_.objects.push_back(std::move(object));
                }
                continue;
            }
            extras = nested_at_dots(extras, Node(extras, place, pointer));
            Node fields(extras, place, pointer);
            std::vector<const TriangleMesh*> meshes;
            for (GltfPrimitive* primitive : primitives) meshes.push_back(&primitive->mesh);
            TriangleMesh mesh = merge_meshes(meshes);
            const std::string role = fields["bolyai"].one_of({"portal", "region"});
            if (role == "portal") {
                fields.object({"bolyai", "name", "centre", "exit", "transform", "two_way"});
                if (!fields.has("name")) extras["name"] = name;
                add_portal(Node(extras, place, pointer), std::move(mesh), name);
            } else {
                if (!fields.has("name")) extras["name"] = name;
                Node named(extras, place, pointer);
                Region region = region_fields(named, {"bolyai"}, scene_.anchor.y);
                add_region(named, std::move(region), std::move(mesh), pointer + " (its mesh)", "");
            }
        }
    }

    // glTF's base colour as the albedo (its factor baked into the texture, which replaces the
    // albedo in the renderer); its roughness as a highlight: ks = (1 - roughness) / 2 and the
    // Blinn-Phong exponent of the same width, 2 / roughness^4 - 2.
    int material_from_gltf(const Node& where, const std::filesystem::path& path, const GltfFile& file, int index) {
        if (index < 0 || std::size_t(index) >= file.materials.size()) return default_material();
        const GltfMaterial& source = file.materials[index];
        Material material;
        material.name = path.filename().string() + ":" + (source.name.empty() ? std::to_string(index) : source.name);
        material.albedo = glm::clamp(glm::vec3(source.base_colour), 0.0f, 1.0f);
        const float roughness = std::clamp(source.roughness, 0.01f, 1.0f);
        material.ks = (1 - roughness) / 2;
        material.ns = std::min(10000.0f, 2 / std::pow(roughness, 4.0f) - 2);
        if (source.image >= 0 && !file.images[source.image].pixels.empty()) {
            const Image8& image = file.images[source.image];
            material.texture = add_texture_image(where, material.name, material.albedo == glm::vec3(1)
                                                                            ? image
                                                                            : tinted_image(image, material.albedo));
        }
        material_index_[material.name] = int(scene_.materials.size());
        scene_.materials.push_back(material);
        return int(scene_.materials.size()) - 1;
    }

    std::filesystem::path path_, dir_;
    Scene scene_;
    std::optional<ObjReadAhead> obj_read_ahead_;
    std::map<std::string, int> texture_index_, material_index_;
    std::vector<std::string> region_places_;  // where each region was given, for messages
};

}  // namespace

Expected<Scene> load_scene(const std::filesystem::path& scene_file) {
    try {
        return SceneReader(scene_file).read();
    } catch (const SceneError& e) {
        return Error{e.message};
    }
}

}  // namespace bolyai
