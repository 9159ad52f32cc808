// Which lights the static solid surfaces see, sampled once at load on a grid laid over each
// triangle, so that most shading points need no shadow rays. Where the four corners of the cell
// around a point agree about a light, that is the answer; where they disagree a shadow edge
// crosses the cell and the caller traces the ray. The answer is therefore exact except for an
// occluder, or a gap between occluders, that falls between the corners of one cell; that error
// is measured (tests/unit/light_cache_test.cpp and the accuracy benchmark). A triangle whose
// edges are at most three cells long, in a smooth part of a mesh, has one cell whose corners
// are its vertices, sampled once for all the triangles around them: a mesh of a million such
// triangles costs half a million samples rather than nine million corners.
//
// Nothing in a scene moves except the viewers' avatars, and avatars cast no shadows, so the
// cache never needs to be invalidated.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "space/ray_scene.h"

namespace bolyai {

class LightVisibilityCache {
public:
    // Light bits are one per light, in scene order: at most this many lights are cached.
    static constexpr std::size_t kMaxLights = 8;
    // About this many corners in all, whatever the scene's size (more where triangles are
    // smaller than cells: four each, at least): 2 MiB a side, built in a fraction of a second on
    // two cores. Lookups miss the processor's caches all the same, and a
    // finer grid is slower for no visible gain (docs/decisions/0002-light-visibility-cache.md).
    static constexpr std::size_t kCornerBudget = std::size_t(1) << 21;

    // An empty cache (every lookup uncertain) when the scene has more than kMaxLights lights.
    LightVisibilityCache(const Scene& scene, const RayScene& rays);

    struct Visibility {
        std::uint8_t visible;    // lights seen by all four corners
        std::uint8_t uncertain;  // lights some corners see and some don't: trace these
    };
    // The corners of the cell around barycentric (u, v) of an object's triangle, on the side its
    // normal faces (back: the other side), found without reading them, and fetched towards the
    // core: a packet locates all its points' cells before it reads any, so that their misses
    // overlap rather than follow one another. Geometries that are not objects, or an empty
    // cache, give no cell.
    struct Cell {
        const std::uint8_t* row = nullptr;  // the cell's first corner; null: no cell
        std::uint32_t columns = 0;          // corners per row: the next row's first is row + columns
    };
    Cell locate(unsigned geometry, unsigned primitive, float u, float v, bool back) const {
        if (geometry >= grids_.size() || grids_[geometry].empty()) return {};
        const Grid& grid = grids_[geometry][primitive];
        if (grid.uniform[back]) return {grid.same[back], 0};
        const Cell cell{&corners_[back][grid.first + grid.cell_at(u, v)], grid.cells_u + 1};
        __builtin_prefetch(cell.row);
        __builtin_prefetch(cell.row + cell.columns);
        return cell;
    }
    // locate() for sixteen points on one triangle of one geometry (back: nonzero for the points
    // seen from behind), the grid read once and the cells found in a vector loop.
    void locate_on_triangle(unsigned geometry, unsigned primitive, const float* u, const float* v, const int* back,
                            Cell* cells) const;
    // Whether every cell the triangle's points can fall in says the same, on each side: then
    // sides[0] (front) and sides[1] (back) are what they say, nothing uncertain, and no cell need
    // be read (a wall that sees its lights unshadowed, the far side of a box that sees none).
    bool uniform(unsigned geometry, unsigned primitive, Visibility sides[2]) const {
        if (geometry >= grids_.size() || grids_[geometry].empty()) return false;
        const Grid& grid = grids_[geometry][primitive];
        if (!grid.uniform[0] || !grid.uniform[1]) return false;
        sides[0] = {grid.same[0][0], 0}, sides[1] = {grid.same[1][0], 0};
        return true;
    }
    // What the cell's corners say; no cell: every light uncertain (bits past the scene's lights
    // are never asked).
    static Visibility read(const Cell& cell) {
        if (!cell.row) return {0, 0xff};
        const std::uint8_t *row = cell.row, *next_row = cell.row + cell.columns;
        auto visible = std::uint8_t(row[0] & row[1] & next_row[0] & next_row[1]);
        auto seen_somewhere = std::uint8_t(row[0] | row[1] | next_row[0] | next_row[1]);
        return {visible, std::uint8_t(seen_somewhere & ~visible)};
    }
    Visibility at(unsigned geometry, unsigned primitive, float u, float v, bool back) const {
        return read(locate(geometry, primitive, u, v, back));
    }

    float cell_size() const { return cell_size_; }
    std::size_t corner_count() const { return corners_[0].size(); }
    // The points whose shadow rays were traced to build it: the grids' own corners and the
    // shared vertices.
    std::size_t sample_count() const { return sample_count_; }

private:
    struct Grid {
        std::size_t first;  // its corners in corners_, (cells_u + 1) per row, cells_v + 1 rows
        unsigned cells_u, cells_v;
        // Per side: whether every cell the triangle's points can fall in has all its corners
        // equal (triangle_cells_agree), and that value twice, a cell of no columns whose four
        // corners read as it (hot in the core's cache, where corners_ is not).
        bool uniform[2] = {false, false};
        std::uint8_t same[2][2] = {};
        // Whether every cell the triangle's points fall in has all its corners (this side's,
        // from corner) equal to corner[0].
        bool triangle_cells_agree(const std::uint8_t* corner) const;
        // The first corner of the cell around barycentric (u, v), from first; the edges' points
        // belong to the cells inside.
        std::uint32_t cell_at(float u, float v) const {
            const int i = std::clamp(int(u * float(cells_u)), 0, int(cells_u) - 1);
            const int j = std::clamp(int(v * float(cells_v)), 0, int(cells_v) - 1);
            return std::uint32_t(j) * (cells_u + 1) + std::uint32_t(i);
        }
    };

    // A run of one geometry's triangles whose grids' corners are to be sampled together: small
    // triangles have a few corners each, and sixteen of them fill a packet of shadow rays where
    // one triangle's would leave most of its lanes empty.
    struct Corners {
        unsigned geometry, first_primitive, end_primitive;
    };
    // A vertex whose lights are sampled for the small triangles around it.
    struct VertexSample {
        glm::vec3 position, normal;
    };
    // What is to be sampled: the runs of triangles with corners of their own, and the vertices
    // that the others' corners are copied from.
    struct Layout {
        std::vector<Corners> runs;
        std::size_t grid_corners = 0;  // in the runs
        std::vector<VertexSample> vertex_samples;
        // Per Embree geometry, per triangle: nonzero where its corners are its vertices'
        // samples (empty: none are); per vertex, its sample (-1: none).
        std::vector<std::vector<std::uint8_t>> shared;
        std::vector<std::vector<std::int32_t>> vertex_sample;
    };
    // Sizes the cells, lays out every object triangle's grid (corners all unseen) and says what
    // to sample.
    Layout lay_out_grids(const RayScene& rays);
    // Gives the geometry's triangles whose edges are at most three cells long, where its mesh is
    // smooth, one cell whose corners are their vertices' samples.
    void share_vertex_samples(const Surface& surface, Layout& layout, unsigned geometry);
    // Sets the bits of the lights each grid corner of the run's triangles sees, on each side.
    void see_lights(const Scene& scene, const RayScene& rays, const Layout& layout, const Corners& run);

    std::vector<std::vector<Grid>> grids_;  // per Embree geometry, per triangle; empty: not an object
    // Per side (front, back), per corner: bit l set when light l is seen from that side. The
    // sides apart, a lookup reads a byte per corner from half the memory: a surface is mostly
    // seen from one side.
    std::array<std::vector<std::uint8_t>, 2> corners_;
    float cell_size_ = 0;
    std::size_t sample_count_ = 0;
};

}  // namespace bolyai
