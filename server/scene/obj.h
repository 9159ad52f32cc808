// Wavefront OBJ files as modelling tools write them: polygons of any size (triangulated: fans
// where convex, ear clipping where not), negative indices, per-corner normals (vn), and the
// materials of mtllib/usemtl (Kd, Ks, Ns, map_Kd) face group by face group. tinyobjloader reads
// the statements; what they mean, and every check with its file:line, is here.
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "util/expected.h"

namespace bolyai {

// What an MTL file says of one material, in its terms.
struct ObjMaterial {
    std::string name;
    glm::vec3 diffuse{0.8f};            // Kd
    glm::vec3 specular{0};              // Ks
    float shininess = 16;               // Ns
    std::filesystem::path diffuse_map;  // map_Kd, resolved against the MTL file's folder; empty: none
};

// The faces that share one material.
struct ObjPart {
    TriangleMesh mesh;
    int material = -1;  // into ObjFile::materials; -1: faces before any usemtl, or naming no known material
};

struct ObjFile {
    std::vector<ObjPart> parts;  // in the order their materials are first used
    std::vector<ObjMaterial> materials;
    std::size_t degenerate_triangles = 0;  // dropped: zero area (as UV spheres' poles have)
    std::vector<std::string> warnings;     // one line each: what was dropped or not found
};

struct ObjOptions {
    // Where a face gives no normals, corners are shaded smooth across edges whose faces meet at
    // less than this angle, as modellers' auto-smooth does; 0 shades every face flat.
    double crease_deg = 60;
};

// Reads the file. Meshes whose normals all agree with their faces' (flat shading, by vn or by
// crease) keep none: the renderer then shades with the geometric normal at no extra cost.
Expected<ObjFile> read_obj_file(const std::filesystem::path& path, const ObjOptions& options = {});
// All of the file's faces as one mesh, for surfaces whose material the scene gives.
Expected<TriangleMesh> read_obj(const std::filesystem::path& path, const ObjOptions& options = {});

// OBJ files read on threads of their own (one per core at most) while the caller goes on with
// the rest of a scene (its sky, say): a big scene's meshes are most of its load, and each file is
// read on one core. take() hands each one over.
class ObjReadAhead {
public:
    struct Request {
        std::filesystem::path path;
        ObjOptions options;
    };
    ObjReadAhead() = default;
    explicit ObjReadAhead(std::vector<Request> requests);
    ~ObjReadAhead();
    ObjReadAhead(const ObjReadAhead&) = delete;
    ObjReadAhead& operator=(const ObjReadAhead&) = delete;

    // read_obj_file(path, options), once they are done: the file read ahead with these options
    // (each once), or else read now.
    Expected<ObjFile> take(const std::filesystem::path& path, const ObjOptions& options);

private:
    void wait();

    struct Entry {
        Request request;
        std::optional<Expected<ObjFile>> result;  // empty: taken, or not read yet
    };
    std::vector<Entry> entries_;
    std::atomic<std::size_t> next_{0};
    std::vector<std::thread> threads_;
};

}  // namespace bolyai
