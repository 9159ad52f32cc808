// Import of the thesis' own resource folder (SPEC 5 and 5.1) into Bolyai scene files.
//
// The thesis ships every file of its eight demo scenes in one flat resources/ folder (OBJ meshes,
// two tiny MTL materials, JPEG textures, a 4x3 cross skybox.png) and composes the scenes in code.
// Its non-Euclidean objects add lines to their OBJ whose meaning depends on the object's kind,
// which only the scene knows; a built-in composition table (thesis_scenes(), the table of
// ../shared/thesis-resources/MANIFEST.md) says which file plays which part in which scene, with
// which material and texture.
//
// out_dir receives one scene file per thesis scene (thesis-1-3d-portal.json ...) and, in
// thesis-files/, what they refer to: clean copies of the OBJ files (geometry only, texture rows
// counted from the top as the thesis reads them) and copies of the images.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scene/thesis_files.h"
#include "util/expected.h"

namespace bolyai {

// The thesis works in 0..255 colour units and multiplies point intensities by 2e4 before the
// 1/(4 pi r^2) falloff; ours are linear, with point irradiance I*colour/(4 pi r^2).
double distant_intensity_from_thesis(double thesis_intensity);
double point_intensity_from_thesis(double thesis_intensity);

// The composition table.
struct ThesisPart {
    std::string file;      // in the resources folder, e.g. "tunnelFloor.obj"
    ThesisRole role;
    std::string material;  // Object: its MTL file, e.g. "phongMaterial.mtl"; empty otherwise
    std::string texture;   // Object: its image file, e.g. "tiles.jpg"; empty otherwise
};

struct ThesisLight {
    enum class Kind { Distant, Point } kind;
    ThesisVec3 vector;  // distant: the direction the light travels; point: its position
    double thesis_intensity;
};

struct ThesisScene {
    std::string output_file;  // "thesis-1-3d-portal.json"
    std::string name, description;
    std::string hint;  // what to try, for the page's start card
    double floor_y, eye_height;
    std::vector<ThesisPart> parts;
    std::vector<ThesisLight> lights;
};

// The thesis' sky, shared by every scene; its ambient light, in 0..255 units.
inline constexpr const char* kThesisSky = "skybox.png";
inline constexpr double kThesisAmbient = 0;
// Where the scene files find their meshes and images, relative to out_dir.
inline constexpr const char* kThesisFilesFolder = "thesis-files";

const std::vector<ThesisScene>& thesis_scenes();

// Writes one scene file (2-space JSON, format bolyai-scene/1), the clean OBJ copies and images
// it refers to.
Expected<std::filesystem::path> import_thesis_scene(const ThesisScene& scene, const std::filesystem::path& resources_dir,
                                                    const std::filesystem::path& out_dir);

// Reads the thesis' resources folder as it ships (flat: its OBJ/MTL files with the extra element
// lines of SPEC 5.1, its images and sky) and writes the eight thesis scenes as Bolyai scene files
// into out_dir. Returns the written scene paths, or an error naming the file, the line and what
// was expected.
Expected<std::vector<std::filesystem::path>> import_thesis(const std::filesystem::path& resources_dir,
                                                           const std::filesystem::path& out_dir);

}  // namespace bolyai
