// Import of the thesis' own scene data (SPEC 5 and 5.1) into Bolyai scene files.
//
// The thesis keeps each object in an OBJ file plus a tiny MTL (lines "ka v", "kd v", "ks v",
// "ns v"); its non-Euclidean objects add lines to the OBJ whose meaning depends on the object's
// kind, which only the scene knows. The thesis' file names are unknown, so a built-in
// composition table (thesis_scenes()) says which file plays which part in which scene.
//
// Layout expected under resources_dir: one folder per thesis scene, named 1 to 8, each holding
// the files its table entry names, for example
//   resources/1/floor.obj  resources/1/floor.mtl  resources/1/cube.obj  resources/1/cube.mtl
//   resources/1/portal.obj
// Every visible object has an MTL of the same name; portals and regions have none.
// out_dir receives one scene file per thesis scene (1-3d-portal.json ...) and, under 1/ to 8/,
// clean copies of the OBJ files that the scene files refer to. scenes/thesis/README.md lists
// the whole table.
#pragma once

#include <array>
#include <filesystem>
#include <istream>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "util/expected.h"

namespace bolyai {

using ThesisVec3 = std::array<double, 3>;

// The part a file plays in its scene; it decides what the file's extra lines mean.
enum class ThesisRole { Object, Portal, Warped, Scaling, Rotating };

// One corner of a face: 0-based indices; texcoord is -1 where the face gives none.
struct ThesisCorner {
    int position = 0;
    int texcoord = -1;
};

// What a clean OBJ keeps: positions, texture coordinates and faces (normals are dropped).
struct ThesisGeometry {
    std::vector<ThesisVec3> positions;
    std::vector<std::array<double, 2>> texcoords;
    std::vector<std::vector<ThesisCorner>> faces;
};

// Element parameters exactly as the file states them (no normalisation, no unit conversion).
struct ThesisPortal {
    ThesisVec3 centre, exit;  // c, e
};
struct ThesisWarped {
    bool compressed;  // c
    ThesisVec3 axis;  // d
    double intensity;  // i
};
struct ThesisScaling {
    ThesisVec3 axis;  // d
    double final_size, length, ceiling;  // i, l, c
};
struct ThesisRotating {
    ThesisVec3 axis;       // d
    double angle_deg;      // i
    ThesisVec3 body_axis;  // a: 0/1 flags; normalised, the body-frame axis
    double length;         // l
};
// std::monostate for a plain object.
using ThesisElement = std::variant<std::monostate, ThesisPortal, ThesisWarped, ThesisScaling, ThesisRotating>;

struct ThesisObj {
    ThesisGeometry geometry;
    ThesisElement element;
};

struct ThesisMaterial {
    double ka = 0, kd = 0, ks = 0, ns = 0;
};

// Reads v, vt, f (a, a/b, a//n, a/b/n; polygons; negative indices) and the element lines of
// role; other OBJ statements (vn, o, g, s, usemtl, mtllib, and l outside the tunnels that use
// it for their length) are dropped. source_name starts every message: "name:line: ...".
Expected<ThesisObj> parse_thesis_obj(std::istream& in, const std::string& source_name, ThesisRole role);
Expected<ThesisObj> read_thesis_obj(const std::filesystem::path& path, ThesisRole role);
// Needs ka, kd, ks and ns once each (case-insensitive), one number >= 0 each; other lines are
// ignored.
Expected<ThesisMaterial> parse_thesis_mtl(std::istream& in, const std::string& source_name);
Expected<ThesisMaterial> read_thesis_mtl(const std::filesystem::path& path);

// Only v, vt, f and a comment naming the source, so that no thesis element line can be read as
// an OBJ statement (its "l" would be a polyline).
void write_clean_obj(std::ostream& out, const ThesisGeometry& geometry, const std::string& source_name);

// The thesis works in 0..255 colour units and multiplies point intensities by 2e4 before the
// 1/(4 pi r^2) falloff; ours are linear, with point irradiance I*colour/(4 pi r^2).
double distant_intensity_from_thesis(double thesis_intensity);
double point_intensity_from_thesis(double thesis_intensity);

// The composition table.
struct ThesisPart {
    std::string file;     // in the scene's folder, e.g. "floor.obj"
    ThesisRole role;
    std::string texture;  // Object: the procedural look-alike of its thesis texture; empty otherwise
};

struct ThesisLight {
    enum class Kind { Distant, Point } kind;
    ThesisVec3 vector;  // distant: the direction the light travels; point: its position
    double thesis_intensity;
};

struct ThesisScene {
    std::string folder;       // under resources_dir and out_dir: "1" .. "8"
    std::string output_file;  // "1-3d-portal.json", as in scenes/thesis/
    std::string name, description;
    double floor_y, eye_height;
    std::vector<ThesisPart> parts;
    std::vector<ThesisLight> lights;
};

const std::vector<ThesisScene>& thesis_scenes();

// Writes one scene file (2-space JSON, format bolyai-scene/1) and its clean OBJ copies.
Expected<std::filesystem::path> import_thesis_scene(const ThesisScene& scene, const std::filesystem::path& resources_dir,
                                                    const std::filesystem::path& out_dir);

// Reads the thesis' own OBJ/MTL files (with the extra element lines of SPEC 5.1) from
// resources_dir and writes the eight thesis scenes as Bolyai scene files (plus clean OBJ
// copies) into out_dir. Returns the written scene paths, or an error naming the file, the
// line and what was expected.
Expected<std::vector<std::filesystem::path>> import_thesis(const std::filesystem::path& resources_dir,
                                                           const std::filesystem::path& out_dir);

}  // namespace bolyai
