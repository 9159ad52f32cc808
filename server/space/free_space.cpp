#include "space/free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "space/sweep.h"

namespace bolyai {
namespace {

const double kInfinity = std::numeric_limits<double>::infinity();

// The squared distance to the nearest zero along one line of the grid, in place (Felzenszwalb and
// Huttenlocher's lower envelope of parabolas): three passes, one per axis, give the exact squared
// Euclidean distance from each cell to the nearest occupied one.
void distance_along(double* f, int n, int stride, std::vector<double>& line, std::vector<int>& hull,
                    std::vector<double>& bounds) {
    line.resize(n), hull.resize(n), bounds.resize(n + 1);
    for (int i = 0; i < n; ++i) line[i] = f[i * stride];
    int k = -1;
    for (int q = 0; q < n; ++q) {
        if (line[q] == kInfinity) continue;
        for (;;) {
            if (k < 0) {
                hull[++k] = q, bounds[k] = -kInfinity;
                break;
            }
            const int p = hull[k];
            const double meet = ((line[q] + double(q) * q) - (line[p] + double(p) * p)) / (2.0 * (q - p));
            if (meet > bounds[k]) {
                hull[++k] = q, bounds[k] = meet;
                break;
            }
            --k;
        }
    }
    if (k < 0) return;  // nothing occupied on this line
    bounds[k + 1] = kInfinity;
    for (int i = 0, j = 0; i < n; ++i) {
        while (bounds[j + 1] < i) ++j;
        const double d = i - hull[j];
        f[i * stride] = d * d + line[hull[j]];
    }
}

}  // namespace

Bounds rotating_region_bounds(const Scene& scene) {
    Bounds rotating;
    for (const Region& region : scene.regions) {
        if (!region.turns_light()) continue;
        const Bounds bounds = mesh_bounds(region.mesh);
        rotating.extend(bounds.min), rotating.extend(bounds.max);
    }
    return rotating;
}

FreeSpace::FreeSpace(std::span<const TriangleMesh* const> meshes, const Bounds& over) {
    const glm::dvec3 extent = glm::dvec3(over.max) - glm::dvec3(over.min);
    const double longest = std::max({extent.x, extent.y, extent.z});
    if (!(longest > 0)) return;
    cell_ = longest / (kCellsAlongLongestSide - 2);
    // A cell of margin all round, so that the regions' boundaries lie inside the grid.
    min_ = glm::dvec3(over.min) - cell_;
    size_ = glm::max(glm::ivec3(glm::ceil(extent / cell_)) + 2, glm::ivec3(1));
    const std::size_t cells = std::size_t(size_.x) * size_.y * size_.z;
    std::vector<double> squared(cells, kInfinity);
    auto at = [&](int x, int y, int z) { return (std::size_t(z) * size_.y + y) * size_.x + x; };

    // A cell is occupied where a triangle passes within its half diagonal of the cell's centre:
    // conservative, and a wall along an axis fills one layer (the plane's distance first, cheaper).
    const double half_diagonal = cell_ * std::sqrt(3.0) / 2;
    for (const TriangleMesh* mesh : meshes) {
        for (const glm::uvec3& t : mesh->triangles) {
            const glm::dvec3 a(mesh->positions[t.x]), b(mesh->positions[t.y]), c(mesh->positions[t.z]);
            const glm::ivec3 low = glm::max(glm::ivec3(glm::floor((glm::min(a, glm::min(b, c)) - min_) / cell_)), glm::ivec3(0));
            const glm::ivec3 high = glm::min(glm::ivec3(glm::floor((glm::max(a, glm::max(b, c)) - min_) / cell_)), size_ - 1);
            const glm::dvec3 normal = glm::cross(b - a, c - a);
            const double area2 = glm::length(normal);
            for (int z = low.z; z <= high.z; ++z)
                for (int y = low.y; y <= high.y; ++y)
                    for (int x = low.x; x <= high.x; ++x) {
                        const glm::dvec3 centre = min_ + (glm::dvec3(x, y, z) + 0.5) * cell_;
                        // Degenerate triangles (no plane) occupy their whole bounds.
                        if (area2 > 0 && std::abs(glm::dot(normal, centre - a)) > half_diagonal * area2) continue;
                        if (area2 > 0 && glm::distance(centre, closest_point_on_triangle(centre, {a, b, c})) > half_diagonal)
                            continue;
                        squared[at(x, y, z)] = 0;
                    }
        }
    }

    std::vector<double> line, bounds;
    std::vector<int> hull;
    for (int z = 0; z < size_.z; ++z)
        for (int y = 0; y < size_.y; ++y) distance_along(&squared[at(0, y, z)], size_.x, 1, line, hull, bounds);
    for (int z = 0; z < size_.z; ++z)
        for (int x = 0; x < size_.x; ++x) distance_along(&squared[at(x, 0, z)], size_.y, size_.x, line, hull, bounds);
    for (int y = 0; y < size_.y; ++y)
        for (int x = 0; x < size_.x; ++x)
            distance_along(&squared[at(x, y, 0)], size_.z, size_.x * size_.y, line, hull, bounds);

    // From any point of one cell to any of another whose centre is n cells away is at least
    // n - sqrt(3) cells; rounded down into float, so that the bound stays a bound.
    clearance_.resize(cells);
    const double grid_diagonal = glm::length(glm::dvec3(size_)) * cell_;
    for (std::size_t i = 0; i < cells; ++i) {
        const double cells_away = std::sqrt(squared[i]) - std::sqrt(3.0);
        const double distance = std::min(std::max(cells_away, 0.0) * cell_, grid_diagonal);
        clearance_[i] = std::nextafter(float(distance), 0.0f);
    }
}

double FreeSpace::clearance(const glm::dvec3& point) const {
    if (clearance_.empty()) return 0;
    const glm::dvec3 cell = glm::floor((point - min_) / cell_);
    if (glm::any(glm::lessThan(cell, glm::dvec3(0))) || glm::any(glm::greaterThanEqual(cell, glm::dvec3(size_)))) return 0;
    const glm::ivec3 i(cell);
    return clearance_[(std::size_t(i.z) * size_.y + i.y) * size_.x + i.x];
}

}  // namespace bolyai
