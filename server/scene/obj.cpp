#include "scene/obj.h"

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <tiny_obj_loader.h>

#include "scene/mesh.h"

namespace bolyai {
namespace {

// A face corner's indices into the file's v, vt and vn lists, 0-based; -1 where it gives none.
struct Corner {
    int position = -1, texcoord = -1, normal = -1;
};

// The faces of one material as the file gives them, triangulated, before vertices are shared.
struct PartCorners {
    int material = -1;
    std::vector<Corner> corners;  // three per triangle
    std::vector<int> lines;       // per triangle
};

// tinyobjloader's callbacks give faces in file order but not their lines: the lines of the
// statements it reads as faces ("f" and a space or tab, then something), in order.
std::vector<int> face_lines(const std::string& text) {
    std::vector<int> lines;
    int number = 1;
    for (std::size_t start = 0; start < text.size(); ++number) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::size_t first = text.find_first_not_of(" \t", start);
        if (first < end && text[first] == 'f' && first + 1 < end && (text[first + 1] == ' ' || text[first + 1] == '\t')) {
            std::size_t rest = text.find_first_not_of(" \t\r", first + 1);
            if (rest < end) lines.push_back(number);
        }
        start = end + 1;
    }
    return lines;
}

// Ear clipping in the plane of the polygon's Newell normal, for polygons that are not convex;
// a convex one is fanned from its first corner. Sets triangles to corner indices, three per
// triangle (a vector kept from face to face: a million quads allocate nothing).
void triangulate_polygon(const std::vector<glm::vec3>& points, std::vector<int>& triangles) {
    const int n = int(points.size());
    triangles.clear();
    glm::dvec3 normal(0);
    for (int i = 0; i < n; ++i) {
        const glm::dvec3 a(points[i]), b(points[(i + 1) % n]);
        normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    // Coordinates in the plane: drop the normal's largest axis (orientation kept by its sign).
    const glm::dvec3 magnitude = glm::abs(normal);
    const int drop = magnitude.x >= magnitude.y && magnitude.x >= magnitude.z ? 0 : magnitude.y >= magnitude.z ? 1 : 2;
    const int u_axis = (drop + 1) % 3, v_axis = (drop + 2) % 3;
    const double sign = normal[drop] >= 0 ? 1 : -1;
    auto planar = [&](int i) { return glm::dvec2(points[i][u_axis], points[i][v_axis]); };
    auto turn = [&](int a, int b, int c) {
        const glm::dvec2 p = planar(a), q = planar(b), r = planar(c);
        return sign * ((q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x));
    };
    bool convex = true;
    for (int i = 0; i < n && convex; ++i) convex = turn(i, (i + 1) % n, (i + 2) % n) >= 0;
    // Ear clipping looks at every corner for each ear it cuts: cubic at worst. A concave polygon
    // of thousands of corners is no modeller's (a capped cylinder's cap is convex); it is fanned,
    // so that no file can hold loading up for minutes.
    constexpr int kMaxEarClipped = 2048;
    if (convex || n > kMaxEarClipped) {
        for (int i = 1; i + 1 < n; ++i) triangles.insert(triangles.end(), {0, i, i + 1});
        return;
    }
    std::vector<int> ring(n);
    for (int i = 0; i < n; ++i) ring[i] = i;
    auto inside = [&](int p, int a, int b, int c) { return turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0; };
    while (ring.size() > 3) {
        const int m = int(ring.size());
        int ear = -1;
        for (int i = 0; i < m && ear < 0; ++i) {
            const int a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
            if (turn(a, b, c) <= 0) continue;  // reflex or flat: no ear
            bool empty = true;
            for (int j = 0; j < m && empty; ++j) {
                const int p = ring[j];
                empty = p == a || p == b || p == c || !inside(p, a, b, c);
            }
            if (empty) ear = i;
        }
        // A self-intersecting polygon may have no ear left: cut the rest as a fan, as a viewer would.
        if (ear < 0) break;
        triangles.insert(triangles.end(), {ring[(ear + m - 1) % m], ring[ear], ring[(ear + 1) % m]});
        ring.erase(ring.begin() + ear);
    }
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) triangles.insert(triangles.end(), {ring[0], ring[i], ring[i + 1]});
}

class Reader {
public:
    Reader(std::string source, std::vector<int> lines) : source_(std::move(source)), face_lines_(std::move(lines)) {}

    static void vertex(void* self, float x, float y, float z, float) { static_cast<Reader*>(self)->positions_.emplace_back(x, y, z); }
    static void normal(void* self, float x, float y, float z) { static_cast<Reader*>(self)->normals_.emplace_back(x, y, z); }
    static void texcoord(void* self, float u, float v, float) { static_cast<Reader*>(self)->texcoords_.emplace_back(u, v); }
    static void face(void* self, tinyobj::index_t* indices, int count) { static_cast<Reader*>(self)->add_face(indices, count); }
    static void use_material(void* self, const char* name, int material) {
        auto* reader = static_cast<Reader*>(self);
        if (material < 0) reader->unknown_materials_.insert(name);
        reader->select_part(material);
    }
    static void material_library(void* self, const tinyobj::material_t* materials, int count) {
        static_cast<Reader*>(self)->materials_.assign(materials, materials + count);
    }

    const std::optional<Error>& error() const { return error_; }
    const std::vector<glm::vec3>& positions() const { return positions_; }
    const std::vector<glm::vec2>& texcoords() const { return texcoords_; }
    const std::vector<glm::vec3>& normals() const { return normals_; }
    std::vector<PartCorners>& parts() { return parts_; }
    const std::vector<tinyobj::material_t>& materials() const { return materials_; }
    const std::set<std::string>& unknown_materials() const { return unknown_materials_; }

    std::string where(int line) const { return line > 0 ? source_ + ":" + std::to_string(line) : source_; }

private:
    void select_part(int material) {
        for (std::size_t p = 0; p < parts_.size(); ++p)
            if (parts_[p].material == material) {
                part_ = int(p);
                return;
            }
        part_ = int(parts_.size());
        parts_.push_back({material, {}, {}});
    }

    // OBJ indices count from 1, or back from the last element defined so far when negative; 0
    // is none (tinyobjloader's answer for an absent or unreadable index).
    static int resolve(int index, std::size_t defined) {
        if (index > 0) return index - 1;  // may point forward; checked once the file is read
        if (index < 0 && std::size_t(-static_cast<long long>(index)) <= defined) return int(defined) + index;
        return index == 0 ? -1 : -2;
    }

    void add_face(const tinyobj::index_t* indices, int count) {
        const int line = face_number_ < face_lines_.size() ? face_lines_[face_number_] : 0;
        ++face_number_;
        if (error_) return;
        if (count < 3) {
            error_ = Error{where(line) + ": a face needs at least 3 vertices, got " + std::to_string(count)};
            return;
        }
        polygon_.clear();
        for (int c = 0; c < count; ++c) {
            Corner corner{resolve(indices[c].vertex_index, positions_.size()),
                          resolve(indices[c].texcoord_index, texcoords_.size()),
                          resolve(indices[c].normal_index, normals_.size())};
            if (corner.position < 0 || corner.texcoord < -1 || corner.normal < -1) {
                error_ = Error{where(line) + ": face corner " + std::to_string(c + 1) +
                               " is not a valid reference; expected v, v/vt, v//vn or v/vt/vn with indices from 1 (or"
                               " negative, counting back from the last one defined)"};
                return;
            }
            polygon_.push_back(corner);
        }
        if (part_ < 0) select_part(-1);
        PartCorners& part = parts_[part_];
        if (count == 3) {
            part.corners.insert(part.corners.end(), polygon_.begin(), polygon_.end());
            part.lines.push_back(line);
            return;
        }
        // Forward references cannot be placed yet; fan those (the file is unusual anyway).
        points_.clear();
        bool known = true;
        for (const Corner& corner : polygon_) {
            known = known && std::size_t(corner.position) < positions_.size();
            points_.push_back(known ? positions_[corner.position] : glm::vec3(0));
        }
        if (known) {
            triangulate_polygon(points_, order_);
        } else {
            order_.clear();
            for (int i = 1; i + 1 < count; ++i) order_.insert(order_.end(), {0, i, i + 1});
        }
        for (int index : order_) part.corners.push_back(polygon_[index]);
        part.lines.insert(part.lines.end(), order_.size() / 3, line);
    }

    std::string source_;
    std::vector<int> face_lines_;
    std::size_t face_number_ = 0;
    std::optional<Error> error_;
    std::vector<glm::vec3> positions_, normals_;
    std::vector<glm::vec2> texcoords_;
    std::vector<tinyobj::material_t> materials_;
    std::set<std::string> unknown_materials_;
    std::vector<PartCorners> parts_;
    int part_ = -1;
    std::vector<Corner> polygon_;
    std::vector<glm::vec3> points_;
    std::vector<int> order_;
};

Expected<void> check_references(const Reader& reader, const PartCorners& part) {
    for (std::size_t c = 0; c < part.corners.size(); ++c) {
        const Corner& corner = part.corners[c];
        auto missing = [&](const char* what, int index, std::size_t defined) {
            return Error{reader.where(part.lines[c / 3]) + ": " + what + " " + std::to_string(index + 1) +
                         " does not exist (the file has " + std::to_string(defined) + ")"};
        };
        if (std::size_t(corner.position) >= reader.positions().size())
            return missing("vertex", corner.position, reader.positions().size());
        // Before degenerate triangles are dropped: a non-finite corner is an error, not zero area.
        const glm::vec3& p = reader.positions()[corner.position];
        if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
            return Error{reader.where(part.lines[c / 3]) + ": vertex " + std::to_string(corner.position + 1) +
                         " has a non-finite coordinate"};
        if (corner.texcoord >= 0 && std::size_t(corner.texcoord) >= reader.texcoords().size())
            return missing("texture coordinate", corner.texcoord, reader.texcoords().size());
        if (corner.normal >= 0 && std::size_t(corner.normal) >= reader.normals().size())
            return missing("normal", corner.normal, reader.normals().size());
    }
    return {};
}

// The triangles of each part that have an area, and the number that have none.
std::vector<std::vector<std::size_t>> triangles_with_area(const Reader& reader, const std::vector<PartCorners>& parts,
                                                          TriangleMesh& faces, std::size_t& dropped) {
    faces.positions = reader.positions();
    std::vector<std::vector<std::size_t>> kept(parts.size());
    for (std::size_t p = 0; p < parts.size(); ++p)
        for (std::size_t t = 0; t < parts[p].lines.size(); ++t) {
            const Corner* c = &parts[p].corners[3 * t];
            faces.triangles.emplace_back(c[0].position, c[1].position, c[2].position);
            if (is_degenerate_triangle(faces, faces.triangles.size() - 1)) {
                faces.triangles.pop_back();
                ++dropped;
            } else {
                kept[p].push_back(t);
            }
        }
    return kept;
}

// Vertices shared by corners that agree in position, texture coordinate and normal; normals
// from the file where a corner names one, else corner_normals' (three per kept triangle).
// first_variant: one entry per file position, all -1, and left so.
TriangleMesh build_mesh(const Reader& reader, const PartCorners& part, const std::vector<std::size_t>& kept,
                        const glm::vec3* corner_normals, std::vector<int>& first_variant) {
    const auto& positions = reader.positions();
    TriangleMesh mesh;
    const bool textured = std::any_of(part.corners.begin(), part.corners.end(), [](const Corner& c) { return c.texcoord >= 0; });
    // Per file position, the vertices made from it so far (usually one or a few): a chain
    // through variants, searched linearly.
    struct Variant {
        int texcoord;
        glm::vec3 normal;
        std::uint32_t vertex;
        int next;
    };
    std::vector<Variant> variants;
    variants.reserve(3 * kept.size() / 2);
    mesh.triangles.reserve(kept.size());
    mesh.source_lines.reserve(kept.size());
    for (std::size_t k = 0; k < kept.size(); ++k) {
        const std::size_t t = kept[k];
        glm::uvec3 triangle;
        for (int i = 0; i < 3; ++i) {
            const Corner& corner = part.corners[3 * t + i];
            glm::vec3 normal = corner_normals[3 * k + i];
            if (corner.normal >= 0) {
                const glm::vec3 given = reader.normals()[corner.normal];
                const float length = glm::length(given);
                // A zero or non-finite vn says nothing: the crease normal stands.
                if (length > 0 && std::isfinite(length)) normal = given / length;
            }
            int* link = &first_variant[corner.position];
            while (*link >= 0 && (variants[*link].texcoord != corner.texcoord || variants[*link].normal != normal))
                link = &variants[*link].next;
            // By index from here: link may point into variants, which the push_back moves.
            int variant = *link;
            if (variant < 0) {
                variant = *link = int(variants.size());
                variants.push_back({corner.texcoord, normal, std::uint32_t(mesh.positions.size()), -1});
                mesh.positions.push_back(positions[corner.position]);
                mesh.normals.push_back(normal);
                if (textured) {
                    glm::vec2 uv(0);
                    if (corner.texcoord >= 0) {
                        const glm::vec2 given = reader.texcoords()[corner.texcoord];
                        uv = {given.x, 1 - given.y};  // OBJ's v points up, our images' rows go down
                    }
                    mesh.uvs.push_back(uv);
                }
            }
            triangle[i] = variants[variant].vertex;
        }
        mesh.triangles.push_back(triangle);
        mesh.source_lines.push_back(part.lines[t]);
    }
    for (std::size_t t : kept)
        for (int i = 0; i < 3; ++i) first_variant[part.corners[3 * t + i].position] = -1;
    drop_flat_normals(mesh);
    return mesh;
}

ObjMaterial material_of(const tinyobj::material_t& material, const std::filesystem::path& folder) {
    ObjMaterial result;
    result.name = material.name;
    result.diffuse = {material.diffuse[0], material.diffuse[1], material.diffuse[2]};
    result.specular = {material.specular[0], material.specular[1], material.specular[2]};
    result.shininess = material.shininess;
    if (!material.diffuse_texname.empty()) {
        std::string name = material.diffuse_texname;
        std::replace(name.begin(), name.end(), '\\', '/');  // written on Windows
        result.diffuse_map = folder / name;
    }
    return result;
}

}  // namespace

Expected<ObjFile> read_obj_file(const std::filesystem::path& path, const ObjOptions& options) {
    std::ifstream file(path, std::ios::binary);
    if (!file) return Error{path.string() + ": cannot open the OBJ file"};
    std::stringstream buffer;
    buffer << file.rdbuf();
    std::string text = std::move(buffer).str();
    Reader reader(path.string(), face_lines(text));
    tinyobj::callback_t callbacks;
    callbacks.vertex_cb = &Reader::vertex;
    callbacks.normal_cb = &Reader::normal;
    callbacks.texcoord_cb = &Reader::texcoord;
    callbacks.index_cb = &Reader::face;
    callbacks.usemtl_cb = &Reader::use_material;
    callbacks.mtllib_cb = &Reader::material_library;
    const std::filesystem::path folder = path.parent_path();
    tinyobj::MaterialFileReader material_files(folder.empty() ? std::string() : folder.string() + "/");
    std::istringstream in(std::move(text));  // moved, not copied: a big file is read into memory once
    std::string warnings, errors;
    if (!tinyobj::LoadObjWithCallback(in, callbacks, &reader, &material_files, &warnings, &errors))
        return Error{path.string() + ": " + (errors.empty() ? "not a readable OBJ file" : errors)};
    if (reader.error()) return *reader.error();

    ObjFile result;
    for (const auto& material : reader.materials()) result.materials.push_back(material_of(material, folder));
    const std::vector<PartCorners>& parts = reader.parts();
    for (const PartCorners& part : parts)
        if (auto checked = check_references(reader, part); !checked) return Error{checked.error()};
    // Normals are smoothed across the whole file, whatever material each face has.
    TriangleMesh faces;
    const auto kept = triangles_with_area(reader, parts, faces, result.degenerate_triangles);
    const std::vector<glm::vec3> corner_normals = crease_normals(faces, options.crease_deg);
    std::size_t first = 0;
    std::vector<int> first_variant(reader.positions().size(), -1);
    for (std::size_t p = 0; p < parts.size(); ++p) {
        TriangleMesh mesh = build_mesh(reader, parts[p], kept[p], corner_normals.data() + 3 * first, first_variant);
        first += kept[p].size();
        if (!mesh.triangles.empty()) result.parts.push_back({std::move(mesh), parts[p].material});
    }
    if (result.parts.empty())
        return Error{path.string() + (result.degenerate_triangles > 0 ? ": every face has zero area"
                                                                      : ": the OBJ file has no faces")};
    // What tinyobjloader could not read of the materials (an mtllib file that is missing) leaves
    // those faces with the default material; the scene says whether that is acceptable.
    if (!errors.empty()) result.warnings.push_back(path.string() + ": " + errors);
    for (const std::string& name : reader.unknown_materials())
        result.warnings.push_back(path.string() + ": usemtl '" + name + "' names no material of its mtllib files");
    if (result.degenerate_triangles > 0)
        result.warnings.push_back(path.string() + ": dropped " + std::to_string(result.degenerate_triangles) +
                                  " degenerate triangles (zero area)");
    return result;
}

Expected<TriangleMesh> read_obj(const std::filesystem::path& path, const ObjOptions& options) {
    auto file = read_obj_file(path, options);
    if (!file) return Error{file.error()};
    std::vector<const TriangleMesh*> meshes;
    for (const ObjPart& part : file->parts) meshes.push_back(&part.mesh);
    return merge_meshes(meshes);
}

ObjReadAhead::ObjReadAhead(std::vector<Request> requests) {
    for (Request& request : requests) entries_.push_back({std::move(request), std::nullopt});
    const std::size_t threads = std::min<std::size_t>(entries_.size(), std::max(1u, std::thread::hardware_concurrency()));
    for (std::size_t i = 0; i < threads; ++i)
        threads_.emplace_back([this] {
            for (std::size_t e; (e = next_++) < entries_.size();) {
                Entry& entry = entries_[e];
                try {
                    entry.result = read_obj_file(entry.request.path, entry.request.options);
                } catch (const std::exception& failure) {  // out of memory: said of the file, not the process's end
                    entry.result = Error{entry.request.path.string() + ": " + failure.what()};
                }
            }
        });
}

ObjReadAhead::~ObjReadAhead() { wait(); }

void ObjReadAhead::wait() {
    for (std::thread& thread : threads_) thread.join();
    if (!threads_.empty()) malloc_trim(0);
    threads_.clear();
}

Expected<ObjFile> ObjReadAhead::take(const std::filesystem::path& path, const ObjOptions& options) {
    wait();
    for (Entry& entry : entries_)
        if (entry.result && entry.request.path == path && entry.request.options.crease_deg == options.crease_deg) {
            Expected<ObjFile> result = std::move(*entry.result);
            entry.result.reset();
            return result;
        }
    return read_obj_file(path, options);
}

}  // namespace bolyai
