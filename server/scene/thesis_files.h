// The thesis' own OBJ and MTL files (SPEC 5.1), quirks and all: OBJ files whose extra lines
// give a non-Euclidean element's parameters, what those lines mean depending on the part the file
// plays, and MTL files of one grey material. What scene/thesis_import.h builds scenes from.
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

// Element parameters as the file states them (no normalisation, no unit conversion; an exit
// written with a fourth, homogeneous coordinate w is divided by it).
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
// Needs ka, kd, ks and ns once each (case-insensitive), numbers >= 0: ka, kd and ks one number or
// three equal ones (a grey: Bolyai's material factors are single numbers), ns one; other lines are
// ignored.
Expected<ThesisMaterial> parse_thesis_mtl(std::istream& in, const std::string& source_name);
Expected<ThesisMaterial> read_thesis_mtl(const std::filesystem::path& path);

// Only v, vt, f and a comment naming the source, so that no thesis element line can be read as
// an OBJ statement (its "l" would be a polyline).
void write_clean_obj(std::ostream& out, const ThesisGeometry& geometry, const std::string& source_name);

// The error for a file that cannot be opened: "no such file", or there but unreadable.
Error cannot_open(const std::filesystem::path& path);

}  // namespace bolyai
