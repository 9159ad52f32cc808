// Inputs the fuzzers (tests/fuzz/) found or that were written against their findings, kept in
// tests/data/fuzz-regressions/<target>/: each must now be answered with the error a user can act on.
#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "scene/obj.h"

namespace bolyai {
namespace {

const std::filesystem::path kRegressions = std::filesystem::path(BOLYAI_SOURCE_DIR) / "tests/data/fuzz-regressions";

// tinyobjloader counts a face's corners in an unsigned char: a face of 300 wrapped to 44, and
// the faces after it were read from the wrong corners without a word. Faces now come through its
// callbacks, which count in an int: the polygon is triangulated whole (298 triangles of the
// zigzag's 300 corners, covering its area, those of zero area between its collinear points
// dropped), and the triangle after it has its own corners.
TEST(FuzzRegressions, ObjFaceWithMoreThan255Corners) {
    auto file = read_obj_file(kRegressions / "obj_mtl/face-with-300-corners.obj");
    ASSERT_TRUE(file.ok()) << file.error();
    ASSERT_EQ(file->parts.size(), 1u);
    const TriangleMesh* mesh = &file->parts[0].mesh;
    EXPECT_EQ(mesh->triangles.size() + file->degenerate_triangles, 299u);
    double area = 0;
    for (std::size_t t = 0; t + 1 < mesh->triangles.size(); ++t) {
        const glm::uvec3 tri = mesh->triangles[t];
        const glm::vec3 a = mesh->positions[tri.x], b = mesh->positions[tri.y], c = mesh->positions[tri.z];
        area += 0.5 * glm::cross(b - a, c - a).z;
        EXPECT_EQ(mesh->source_lines[t], 301);
    }
    // The shoelace area of the polygon the file's first face traces.
    double expected = 0;
    std::vector<glm::dvec2> ring;
    for (int x = 0; x < 300; ++x) ring.push_back({x, std::array<int, 7>{0, 1, 4, 2, 2, 4, 1}[x % 7]});
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const glm::dvec2 p = ring[i], q = ring[(i + 1) % ring.size()];
        expected += 0.5 * (p.x * q.y - q.x * p.y);
    }
    EXPECT_NEAR(area, expected, 1e-3);  // signed: any cut into ears and a fan keeps the sum
    const glm::uvec3 last = mesh->triangles.back();
    EXPECT_EQ(mesh->source_lines.back(), 302);
    EXPECT_EQ(mesh->positions[last.x], glm::vec3(0, 0, 0));
    EXPECT_EQ(mesh->positions[last.y], glm::vec3(1, 1, 0));
    EXPECT_EQ(mesh->positions[last.z], glm::vec3(2, 4, 0));
}

}  // namespace
}  // namespace bolyai
