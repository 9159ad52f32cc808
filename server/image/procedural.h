// Procedural stand-ins for the thesis' textures (floor tiles, bricks, tunnel rock, plaster wall)
// and its starry sky cube map, generated from a seed because the originals are not available.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string_view>

#include "image/image.h"
#include "util/expected.h"

namespace bolyai {

enum class ProceduralTexture { Tiles, Bricks, Rock, Wall, Checker };

// Parses "tiles", "bricks", "rock", "wall", "checker"; an unknown name's error lists them.
Expected<ProceduralTexture> parse_procedural_texture(std::string_view name);

// A seamlessly tileable (wraps at the edges) size x size RGB texture; deterministic for
// (kind, size, seed). Every pattern is a whole number of periods across the image, so the
// texture repeats without a visible join at any size. Returns an empty image for size <= 0.
//   Tiles:   4 x 4 ceramic floor tiles with grout lines along the image edges and between tiles.
//   Bricks:  running bond, 12 courses of 4 bricks, bed joints along the top and bottom edges.
//   Rock:    grey-brown fractal noise with darker cracks.
//   Wall:    light beige plaster with low-contrast noise.
//   Checker: 8 x 8 cells, exactly RGB 192 for the top-left cell and every cell of equal
//            parity, RGB 96 for the others; the seed is ignored (for tests).
Image8 generate_texture(ProceduralTexture kind, int size, std::uint32_t seed);

// Cube faces in the 4:3 cross layout, by index: 0 left (-x), 1 front (-z), 2 right (+x),
// 3 back (+z), 4 top (+y), 5 bottom (-y), in cells (column, row) (0,1), (1,1), (2,1), (3,1),
// (1,0), (1,2) of a 4 x 3 grid. u runs right and v down within a face's cell, both in [0,1].
//
// The mapping makes the cross join up like the folded cube seen from inside: the side faces
// meet along their vertical edges (back wraps round to left), top's bottom edge meets front's
// top edge and bottom's top edge meets front's bottom edge. Per face (major axis m = |d_axis|):
//   left   u = (-d.z/m + 1)/2   v = (-d.y/m + 1)/2
//   front  u = ( d.x/m + 1)/2   v = (-d.y/m + 1)/2
//   right  u = ( d.z/m + 1)/2   v = (-d.y/m + 1)/2
//   back   u = (-d.x/m + 1)/2   v = (-d.y/m + 1)/2
//   top    u = ( d.x/m + 1)/2   v = (-d.z/m + 1)/2
//   bottom u = ( d.x/m + 1)/2   v = ( d.z/m + 1)/2
// (OpenGL's +y/-y faces have the opposite v sign; that puts back, not front, against top's
// bottom edge in this cross.)

// The cube's faces as the functions below number them, and each face's cell in the 4x3 cross.
namespace cube_face {
inline constexpr int kLeft = 0, kFront = 1, kRight = 2, kBack = 3, kTop = 4, kBottom = 5, kCount = 6;
}
struct CubeCrossCell {
    int column, row;
};
inline constexpr std::array<CubeCrossCell, cube_face::kCount> kCubeCrossCells = {{{0, 1}, {1, 1}, {2, 1}, {3, 1}, {1, 0}, {1, 2}}};

// The (unnormalised, major component +-1) direction through (u, v) of a face.
void cube_cross_direction(int face_index, float u, float v, float dir[3]);
// The face a direction points into and its (u, v) there; ties between equal components go to
// x, then y. The zero vector (or NaN) maps to the centre of front. Selects, not branches, and
// inline: a loop over many directions compiles to vector instructions (render/sky.h).
inline int cube_cross_face(const float dir[3], float& u, float& v) {
    const float x = dir[0], y = dir[1], z = dir[2];
    const float ax = std::abs(x), ay = std::abs(y), az = std::abs(z);
    // Flags as ints joined by & and |, and the face as a sum of products (exactly one flag
    // holds): the forms GCC 12 turns into vector selects rather than branches.
    const int on_x = (ax >= ay) & (ax >= az) & (ax > 0);
    const int on_y = !on_x & (ay >= az) & (ay > 0);
    const int on_z = !on_x & !on_y & (az > 0);
    const int on_none = !on_x & !on_y & !on_z;
    // The face's coordinates before the divide by the major component.
    const float major = on_x ? ax : on_y ? ay : on_z ? az : 1.0f;
    const float across = on_x ? (x < 0 ? -z : z) : on_y ? x : on_z ? (z < 0 ? x : -x) : 0.0f;
    const float down = on_y ? (y > 0 ? -z : z) : (on_x | on_z) ? -y : 0.0f;
    u = (across / major + 1) / 2;
    v = (down / major + 1) / 2;
    using namespace cube_face;
    return on_x * (x < 0 ? kLeft : kRight) + on_y * (y > 0 ? kTop : kBottom) + on_z * (z < 0 ? kFront : kBack) +
           on_none * kFront;
}

// A starry night sky cube map in the cross layout: an image (4 * face_size) x (3 * face_size),
// unused cells black. Stars are placed by direction, so faces join seamlessly at the cube's
// edges; a faint blue-violet glow and nebula lie along the horizon. Deterministic for
// (face_size, seed); returns an empty image for face_size <= 0.
Image8 generate_star_sky(int face_size, std::uint32_t seed);

// generate_star_sky's image, generated once for the process and shared: scenes of one starry
// sky (the project's all have the default) do not generate it again when they load. The skies
// of the last few (face_size, seed) asked for are kept.
std::shared_ptr<const Image8> shared_star_sky(int face_size, std::uint32_t seed);

}  // namespace bolyai
